#!/usr/bin/env bash
# make fuzz: runs every fuzz target of a DECONFLICT_FUZZ build for SECONDS each, from the committed seed corpus
# fuzz/corpus/<target>/ (read only) into BUILD/fuzz-corpus/<target>/ (what the run adds), with the target's
# dictionary. Stops at the first target that finds a crash, a hang or a broken property; the input is in
# BUILD/fuzz-artifacts/. Usage: fuzz/run.sh BUILD SECONDS [TARGET...]
set -euo pipefail
build=$1
seconds=$2
shift 2
here=$(cd "$(dirname "$0")" && pwd)
targets=("$@")
((${#targets[@]})) || targets=(decide_line decide_session scenario_yaml encounter_model_yaml core_decide)
mkdir -p "$build/fuzz-artifacts"
total=0
for t in "${targets[@]}"; do
  case $t in
    decide_line | decide_session) dict=(-dict="$here/dict/decide.dict") ;;
    scenario_yaml | encounter_model_yaml) dict=(-dict="$here/dict/$t.dict") ;;
    *) dict=() ;;
  esac
  mkdir -p "$build/fuzz-corpus/$t"
  log="$build/fuzz-$t.log"
  # -timeout: an input that runs this long is a hang; -rss_limit_mb: one that needs this much memory is a leak or
  # a runaway allocation; -max_len: the targets ignore longer inputs anyway (fuzz_support.hpp, kMaxInput).
  if ! "$build/bin/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=16384 \
    -print_final_stats=1 -artifact_prefix="$build/fuzz-artifacts/$t-" "${dict[@]}" \
    "$build/fuzz-corpus/$t" "$here/corpus/$t" >"$log" 2>&1; then
    tail -n 40 "$log"
    echo "fuzz: $t failed; the input is in $build/fuzz-artifacts/ (log: $log)" >&2
    exit 1
  fi
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  echo "fuzz: $t: ${runs:-0} inputs in ${seconds} s, no failure (log: $log)"
  total=$((total + ${runs:-0}))
done
echo "fuzz: $total inputs in all"
