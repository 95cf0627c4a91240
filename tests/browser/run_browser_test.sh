#!/usr/bin/env bash
# Browser test of the HTML report: flies a paper case with `deconflict run`, writes its report with
# `deconflict report`, then opens it in headless chromium (check_report.mjs) and saves a screenshot.
# Skips (exit 77) only when node_modules is absent, i.e. scripts/install-deps.sh has not run npm ci.
# Usage: run_browser_test.sh CLI SOURCE_DIR WORK_DIR SCREENSHOT CASE [MAX_REPORT_BYTES] [EXPECTED_PHASES]
set -euo pipefail
cli=$1 src=$2 work=$3 screenshot=$4 case_name=$5 max_bytes=${6:-0} phases=${7:-}

if [ ! -d "$src/node_modules/playwright-core" ] || [ ! -f "$src/node_modules/plotly.js-dist-min/plotly.min.js" ]; then
  echo "SKIP: $src/node_modules is absent (playwright-core, plotly.js-dist-min); run scripts/install-deps.sh, or npm ci, and reconfigure"
  exit 77
fi
node_bin=${NODE:-node}
command -v "$node_bin" >/dev/null || { echo "FAIL: node not found (scripts/install-deps.sh installs nodejs)"; exit 1; }

scenario="$src/scenarios/paper/$case_name.yaml"
[ -f "$scenario" ] || { echo "FAIL: $scenario not found"; exit 1; }

run_dir="$work/$case_name"
rm -rf "$run_dir"
"$cli" run "$scenario" --out "$run_dir" >/dev/null
"$cli" report "$run_dir" -o "$run_dir/report.html"
bytes=$(stat -c %s "$run_dir/report.html")
echo "report: $run_dir/report.html, $bytes bytes"
if [ "$max_bytes" -gt 0 ] && [ "$bytes" -ge "$max_bytes" ]; then
  echo "FAIL: the report of $case_name is $bytes bytes, the bound is $max_bytes"
  exit 1
fi
exec "$node_bin" "$src/tests/browser/check_report.mjs" "$run_dir/report.html" "$screenshot" --node-modules "$src/node_modules" \
  --expect-phases "$phases"
