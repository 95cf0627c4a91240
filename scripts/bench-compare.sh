#!/usr/bin/env bash
# bench-compare.sh REV [FILTER]: the working tree's deconflict_bench against REV's, run in turn on the same machine.
#
# REV's benchmark program is built in a scratch `git worktree` under a temporary directory (Release, ccache when it
# is installed) and kept with its source tree, by commit, in $BENCH_COMPARE_CACHE for the next call; the working tree's is built in
# $BUILD (default build; configured as REV's if it is not, and a warning where it is configured otherwise, as make's
# build/ is). Then the two programs take turns for
# $ROUNDS rounds (default 3), each run $REPS repetitions (default 3) of every benchmark FILTER selects (a Google
# Benchmark regex, default all). The order flips every round (REV, new; new, REV; ...) so that a slow spell of
# the machine falls on both. It prints, per benchmark, the median CPU time per iteration over all repetitions of
# each build (and items/s where the benchmark counts items), the range of the per-run medians, and new / REV.
#
# Environment: ROUNDS, REPS, BUILD, JOBS (default 2), BENCH_COMPARE_CACHE (default ${TMPDIR:-/tmp}/deconflict-
# bench-compare), BENCH_COMPARE_OUT (keep the runs' JSON there; default a temporary directory that is removed).
# Timings are noisy on a shared machine: read the ratio, and run it again before believing a few per cent.
set -euo pipefail

if [[ $# -lt 1 || $# -gt 2 || "$1" == -h || "$1" == --help ]]; then
  sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
rev_arg=$1
filter=${2:-.}
rounds=${ROUNDS:-3}
reps=${REPS:-3}
jobs=${JOBS:-2}
build=${BUILD:-build}

root=$(git rev-parse --show-toplevel)
cd "$root"
rev=$(git rev-parse --verify "$rev_arg^{commit}") || { echo "bench-compare.sh: REV '$rev_arg' is not a commit" >&2; exit 2; }
for n in rounds reps jobs; do
  [[ ${!n} =~ ^[1-9][0-9]*$ ]] || { echo "bench-compare.sh: ${n^^}=${!n} must be a positive integer" >&2; exit 2; }
done

launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
flags=(-DCMAKE_BUILD_TYPE=Release -DDECONFLICT_BENCHMARKS=ON -DDECONFLICT_TESTS=OFF -DDECONFLICT_PYTHON=OFF
       -DDECONFLICT_MPI=OFF -DDECONFLICT_TBB=ON "${launcher[@]}")

# ---- REV's program: built once per commit --------------------------------------------------------------------------
# The benchmarks read scenario files from their own source tree (DECONFLICT_SOURCE_DIR), so REV's checkout stays
# beside its build in the cache; once built it is detached from git (its .git file removed, `git worktree prune`),
# so no worktree stays registered.
cache=${BENCH_COMPARE_CACHE:-${TMPDIR:-/tmp}/deconflict-bench-compare}
tree=$cache/$rev/src
old_bin=$tree/build/bin/deconflict_bench
# Two calls for the same REV at once (two worktrees of one machine) would remove each other's scratch tree: the
# second waits here until the first has built it.
mkdir -p "$cache"
exec 9>"$cache/${rev}.lock"
flock 9
if [[ ! -x $old_bin || -e $tree/.git ]]; then
  if [[ -e $tree/.git ]]; then git worktree remove --force "$tree" 2>/dev/null || true; fi
  rm -rf "$cache/$rev"
  mkdir -p "$cache/$rev"
  cleanup_scratch() { git -C "$root" worktree remove --force "$tree" 2>/dev/null || true; rm -rf "$cache/$rev"; }
  trap cleanup_scratch EXIT
  echo "bench-compare.sh: building ${rev:0:7}'s deconflict_bench in a scratch worktree, $tree" >&2
  git worktree add --detach --quiet "$tree" "$rev"
  # The build tree inside the source tree, as in a worktree's own build/, so that ccache (paths relative to the
  # base directory) finds what other builds of the same sources compiled.
  (cd "$tree" && CCACHE_BASEDIR="$tree" cmake -S . -B build "${flags[@]}" >"$cache/$rev/configure.log" 2>&1 &&
     CCACHE_BASEDIR="$tree" nice -n 5 cmake --build build -j "$jobs" --target deconflict_bench \
       >"$cache/$rev/build.log" 2>&1) || { echo "bench-compare.sh: building ${rev:0:7} failed:" >&2;
                                           tail -20 "$cache/$rev"/*.log >&2; exit 1; }
  rm -f "$tree/.git"
  git worktree prune
  trap - EXIT
fi
flock -u 9

# ---- the working tree's program ------------------------------------------------------------------------------------
if [[ ! -f $build/CMakeCache.txt ]]; then
  cmake -S . -B "$build" "${flags[@]}" >/dev/null
fi
# The two programs should differ in code only: a $BUILD configured otherwise than REV's (make's build/ has Python,
# so position-independent code, and MPI) moves the timings by itself, by a per cent or two here.
for f in "${flags[@]}"; do
  [[ $f =~ ^-D(CMAKE_BUILD_TYPE|DECONFLICT_PYTHON|DECONFLICT_MPI|DECONFLICT_TBB)=(.*)$ ]] || continue
  have=$(grep -m1 "^${BASH_REMATCH[1]}:" "$build/CMakeCache.txt" | cut -d= -f2- || true)
  if [[ ${have^^} != "${BASH_REMATCH[2]^^}" ]]; then
    echo "bench-compare.sh: warning: $build has ${BASH_REMATCH[1]}=${have:-unset}, REV's build ${BASH_REMATCH[2]}:" \
      "the programs differ in build as well as code (configure a BUILD with ${flags[*]:0:6})" >&2
  fi
done
echo "bench-compare.sh: building the working tree's deconflict_bench in $build" >&2
nice -n 5 cmake --build "$build" -j "$jobs" --target deconflict_bench >/dev/null
new_bin=$build/bin/deconflict_bench

# ---- alternate runs ------------------------------------------------------------------------------------------------
if [[ -n ${BENCH_COMPARE_OUT:-} ]]; then
  out=$BENCH_COMPARE_OUT
  mkdir -p "$out"
else
  out=$(mktemp -d "${TMPDIR:-/tmp}/bench-compare-runs.XXXXXX")
  trap 'rm -rf "$out"' EXIT
fi
run() {  # run TAG ROUND BINARY
  "$3" --benchmark_filter="$filter" --benchmark_repetitions="$reps" --benchmark_format=json \
    >"$out/$1.$2.json" 2>/dev/null || { echo "bench-compare.sh: $3 failed" >&2; exit 1; }
}
for ((r = 1; r <= rounds; ++r)); do
  echo "bench-compare.sh: round $r of $rounds" >&2
  if ((r % 2)); then run old "$r" "$old_bin"; run new "$r" "$new_bin"
  else run new "$r" "$new_bin"; run old "$r" "$old_bin"; fi
done

new_desc=$(git describe --always --dirty)
python3 - "$out" "${rev:0:7}" "$new_desc" "$rounds" "$reps" "$root/bench" <<'PY'
import glob, json, os, statistics, sys

out, old_name, new_name, rounds, reps, bench_dir = sys.argv[1:]
sys.path.insert(0, bench_dir)
from check_baseline import SCALE as scale, show as time  # one reading of Google Benchmark's units, one format

def load(tag):
    """Per benchmark: every repetition's CPU ns/iteration and items/s, and each run's median."""
    per = {}
    for path in sorted(glob.glob(os.path.join(out, tag + ".*.json"))):
        runs = {}
        with open(path) as f:
            for b in json.load(f)["benchmarks"]:
                if b.get("run_type") == "aggregate":
                    continue
                name = b.get("run_name", b["name"])
                r = runs.setdefault(name, {"ns": [], "items": []})
                r["ns"].append(b["cpu_time"] * scale[b.get("time_unit", "ns")])
                if "items_per_second" in b:
                    r["items"].append(b["items_per_second"])
        for name, r in runs.items():
            p = per.setdefault(name, {"ns": [], "items": [], "run_medians": []})
            p["ns"] += r["ns"]
            p["items"] += r["items"]
            p["run_medians"].append(statistics.median(r["ns"]))
    return per

def cell(p):
    if p is None:
        return "-"
    s = time(statistics.median(p["ns"]))
    if p["items"]:
        s += f" ({statistics.median(p['items']):,.0f}/s)"
    lo, hi = min(p["run_medians"]), max(p["run_medians"])
    return s + f" [{time(lo)}-{time(hi)}]"

old, new = load("old"), load("new")
names = list(new) + [n for n in old if n not in new]
print(f"CPU time per iteration, median of {rounds} runs x {reps} repetitions each (range of the runs' medians);")
print(f"old = {old_name}, new = {new_name}; ratio = new / old (below 1: faster)")
rows = [("benchmark", old_name, new_name, "ratio")]
for n in names:
    o, w = old.get(n), new.get(n)
    ratio = f"{statistics.median(w['ns']) / statistics.median(o['ns']):.3f}" if o and w else "-"
    rows.append((n, cell(o), cell(w), ratio))
widths = [max(len(r[i]) for r in rows) for i in range(4)]
for k, r in enumerate(rows):
    print(f"{r[0]:<{widths[0]}}  {r[1]:>{widths[1]}}  {r[2]:>{widths[2]}}  {r[3]:>{widths[3]}}")
    if k == 0:
        print("  ".join("-" * w for w in widths))
PY
