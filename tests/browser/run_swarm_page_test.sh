#!/usr/bin/env bash
# Browser test of the swarm page (docs/swarm.md section 7). KIND study: four small `swarm flows` runs (es and none, at
# two densities) in one directory and `deconflict report STUDY` (the animation of the first, losses per flight hour
# against density per strategy); KIND single: one `swarm circle` and `deconflict report DIR`. Then the page opened in
# headless chromium (check_swarm_page.mjs), with a screenshot. Skips (exit 77) only when node_modules is absent.
# Usage: run_swarm_page_test.sh CLI SOURCE_DIR WORK_DIR KIND SCREENSHOT
set -euo pipefail
cli=$1 src=$2 work=$3 kind=$4 screenshot=$5

. "$src/tests/browser/node_env.sh"  # skips without node_modules; $node_bin
dir="$work/swarm-$kind"
rm -rf "$dir"
mkdir -p "$dir"
if [ "$kind" = study ]; then
  for run in es:30 es:8 none:30 none:8; do
    strategy=${run%:*} density=${run#*:}
    "$cli" swarm flows --agents 60 --density-per-km3 "$density" --duration-s 120 --strategy "$strategy" \
      --out "$dir/$strategy-$density" >/dev/null
  done
  "$cli" report "$dir"
  page="$dir/report.html"
  check=(--expect-runs 4 --expect-density 2)
else
  "$cli" swarm circle --agents 8 --strategy orca --out "$dir/circle" >/dev/null
  "$cli" report "$dir/circle"
  page="$dir/circle/report.html"
  check=(--expect-runs 1 --expect-density 0)
fi
echo "page: $page, $(stat -c %s "$page") bytes"
exec "$node_bin" "$src/tests/browser/check_swarm_page.mjs" "$page" "$screenshot" --node-modules "$src/node_modules" "${check[@]}"
