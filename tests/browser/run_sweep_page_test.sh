#!/usr/bin/env bash
# Browser test of the sweep and degrade pages: a small sweep (none flown beside es, mvp and clairvoyant), its worst es
# encounter replayed with --report, `deconflict report SWEEP_DIR`; a small degrade and `deconflict report DEGRADE_DIR`;
# then each page opened in headless chromium (check_sweep_page.mjs), with a screenshot.
# Skips (exit 77) only when node_modules is absent, i.e. scripts/install-deps.sh has not run npm ci.
# Usage: run_sweep_page_test.sh CLI SOURCE_DIR WORK_DIR KIND SCREENSHOT     (KIND: sweep or degrade)
set -euo pipefail
cli=$1 src=$2 work=$3 kind=$4 screenshot=$5

. "$src/tests/browser/node_env.sh"  # skips without node_modules; $node_bin
model="$src/scenarios/encounters/default.yaml"
dir="$work/$kind-page"
rm -rf "$dir"
mkdir -p "$work"
check=("$node_bin" "$src/tests/browser/check_sweep_page.mjs")
if [ "$kind" = sweep ]; then
  "$cli" sweep --model "$model" --encounters 300 --seed 7 --strategy es,mvp,clairvoyant --out "$dir" >/dev/null
  worst=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['per_strategy'][0]['worst'][0]['index'])" "$dir/summary.json")
  "$cli" replay "$dir" --encounter "$worst" --strategy es --report >/dev/null
  "$cli" report "$dir"
  exec "${check[@]}" "$dir/report.html" "$screenshot" --kind sweep --summary "$dir/summary.json" --replayed "$worst-es" \
    --node-modules "$src/node_modules"
else
  "$cli" degrade --model "$model" --encounters 150 --seed 1 --strategy es,mvp,clairvoyant \
    --levels perfect,adsb-good,adsb-poor,radar --threads 2 --out "$dir" >/dev/null
  "$cli" report "$dir"
  # The page degrade writes itself and the one report writes of its directory are the same bytes.
  cmp "$dir/degrade.html" "$dir/report.html" || { echo "FAIL: degrade.html and report.html differ"; exit 1; }
  exec "${check[@]}" "$dir/report.html" "$screenshot" --kind degrade --node-modules "$src/node_modules"
fi
