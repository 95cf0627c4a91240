#!/usr/bin/env bash
# Browser test of the HTML report: flies a scenario with `deconflict run` (once per strategy given, into one
# directory each), writes one report of those runs with `deconflict report`, then opens it in headless chromium
# (check_report.mjs) and saves a screenshot.
# Skips (exit 77) only when node_modules is absent, i.e. scripts/install-deps.sh has not run npm ci.
# Usage: run_browser_test.sh CLI SOURCE_DIR WORK_DIR SCREENSHOT NAME MAX_REPORT_BYTES SCENARIO STRATEGIES
#                            [REPORT_OPTION...] [-- CHECK_OPTION...]
#   SCENARIO: a file under SOURCE_DIR; STRATEGIES: comma-separated, or '-' for the scenario's own, or
#   compare:LIST for the page of `deconflict compare --no-cpu --scenario SCENARIO --strategy LIST`;
#   MAX_REPORT_BYTES: 0 for no bound. REPORT_OPTIONs go to `deconflict report` (a value starting with @ is a file
#   under SOURCE_DIR), CHECK_OPTIONs to check_report.mjs.
set -euo pipefail
cli=$1 src=$2 work=$3 screenshot=$4 name=$5 max_bytes=$6 scenario=$7 strategies=$8
shift 8
report_args=() check_args=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do
  case $1 in @*) report_args+=("$src/${1#@}") ;; *) report_args+=("$1") ;; esac
  shift
done
[ $# -gt 0 ] && shift
check_args=("$@")

. "$src/tests/browser/node_env.sh"  # skips without node_modules; $node_bin

[ -f "$src/$scenario" ] || { echo "FAIL: $src/$scenario not found"; exit 1; }

out="$work/$name"
rm -rf "$out"
mkdir -p "$out"
run_dirs=()
if [ "${strategies#compare:}" != "$strategies" ]; then
  # `deconflict compare` of SCENARIO with these strategies; the page is the one it writes beside compare.json.
  "$cli" compare --no-cpu --scenario "$src/$scenario" --strategy "${strategies#compare:}" --out "$out/compare" >/dev/null
  cp "$out/compare/compare.html" "$out/report.html"
elif [ "$strategies" = "-" ]; then
  run_dirs+=("$out/run")
  # RUN_OPTIONS (the environment): more options for `deconflict run`, e.g. --bands.
  # shellcheck disable=SC2086
  "$cli" run "$src/$scenario" --out "$out/run" ${RUN_OPTIONS:-} >/dev/null
else
  IFS=, read -r -a list <<<"$strategies"
  for s in "${list[@]}"; do
    run_dirs+=("$out/$s")
    "$cli" run "$src/$scenario" --strategy "$s" --out "$out/$s" >/dev/null
  done
fi
[ ${#run_dirs[@]} -eq 0 ] || "$cli" report "${run_dirs[@]}" -o "$out/report.html" "${report_args[@]}"
bytes=$(stat -c %s "$out/report.html")
echo "report: $out/report.html, $bytes bytes"
if [ "$max_bytes" -gt 0 ] && [ "$bytes" -ge "$max_bytes" ]; then
  echo "FAIL: the report of $name is $bytes bytes, the bound is $max_bytes"
  exit 1
fi
exec "$node_bin" "$src/tests/browser/check_report.mjs" "$out/report.html" "$screenshot" --node-modules "$src/node_modules" \
  "${check_args[@]}"
