#!/usr/bin/env python3
"""Compares a `make bench` run with the figures recorded in the repository (`make bench-check`).

    bench/check_baseline.py BENCH_JSON BASELINE_JSON          warn of every benchmark > 15 % slower than recorded
    bench/check_baseline.py --write BENCH_JSON BASELINE_JSON  record BENCH_JSON's medians as the baseline

BENCH_JSON is Google Benchmark's JSON output (`make bench` writes build/bench.json). Each benchmark's figure is the
median CPU time per iteration over its repetitions. Timings are not tests: a slower benchmark is a warning on
stdout and the exit status is 0; only an unreadable file is an error (status 2). The baseline is refreshed on
purpose, after a change meant to move it, with --write on a run of an otherwise idle machine.

Where the run and the baseline both state their processors' clock (Google Benchmark's mhz_per_cpu) and the two
differ, the baseline is scaled by baseline MHz / run MHz before the comparison, and a note says so: a virtual
machine given another clock moves every benchmark by that ratio, untouched code too (2,596 MHz against 2,096 MHz
made BM_ClosestApproach 23 % slower), which would otherwise hide a change under, or fake one over, the threshold.
"""
import json
import statistics
import sys

THRESHOLD = 0.15  # a benchmark this much slower than its baseline is reported
SCALE = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}


def fail(message):
    print(f"check_baseline.py: {message}", file=sys.stderr)
    sys.exit(2)


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except OSError as e:
        fail(f"{path}: {e.strerror}" + (" (run `make bench` first)" if path.endswith("bench.json") else ""))
    except json.JSONDecodeError as e:
        fail(f"{path}: line {e.lineno}: {e.msg}")


def medians(run, path):
    """Benchmark name -> median CPU ns per iteration over the run's repetitions (aggregates ignored)."""
    times = {}
    for k, b in enumerate(run.get("benchmarks", [])):
        if b.get("run_type") == "aggregate":
            continue
        try:
            name = b.get("run_name", b["name"])
            times.setdefault(name, []).append(float(b["cpu_time"]) * SCALE[b.get("time_unit", "ns")])
        except (KeyError, TypeError, ValueError):
            fail(f"{path}: benchmarks[{k}]: needs name, cpu_time and a time_unit of ns, us, ms or s")
    return {name: statistics.median(v) for name, v in times.items()}


def show(ns):
    for unit, f in (("s", 1e9), ("ms", 1e6), ("us", 1e3)):
        if ns >= f:
            return f"{ns / f:.4g} {unit}"
    return f"{ns:.4g} ns"


def main(argv):
    write = argv[:1] == ["--write"]
    args = argv[1:] if write else argv
    if len(args) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    bench_path, baseline_path = args
    bench = read_json(bench_path)
    now = medians(bench, bench_path)
    if not now:
        fail(f"{bench_path}: no benchmark runs")
    if write:
        context = bench.get("context", {})
        record = {
            "what": "median CPU time per iteration of each benchmark (bench/check_baseline.py --write)",
            "date": context.get("date"),
            "host_name": context.get("host_name"),
            "num_cpus": context.get("num_cpus"),
            "mhz_per_cpu": context.get("mhz_per_cpu"),
            "cpu_time_ns": {name: round(ns, 3) for name, ns in sorted(now.items())},
        }
        with open(baseline_path, "w") as f:
            json.dump(record, f, indent=1)
            f.write("\n")
        print(f"check_baseline.py: {len(now)} benchmarks recorded in {baseline_path}")
        return 0
    recorded = read_json(baseline_path)
    baseline = recorded.get("cpu_time_ns")
    if not isinstance(baseline, dict):
        fail(f"{baseline_path}: no cpu_time_ns object (write it with --write)")
    clock = 1.0
    base_mhz, now_mhz = recorded.get("mhz_per_cpu"), bench.get("context", {}).get("mhz_per_cpu")
    if isinstance(base_mhz, (int, float)) and isinstance(now_mhz, (int, float)) and base_mhz > 0 and now_mhz > 0 \
            and base_mhz != now_mhz:
        clock = base_mhz / now_mhz
        print(f"note: the baseline ran at {base_mhz:g} MHz, this run at {now_mhz:g} MHz: the baseline's times are "
              f"scaled by {clock:.4f}")
    slower, compared = [], 0
    for name, ns in now.items():
        base = baseline.get(name)
        if not isinstance(base, (int, float)) or base <= 0:
            continue
        base *= clock
        compared += 1
        if ns > (1.0 + THRESHOLD) * base:
            slower.append((ns / base, name, base, ns))
    for ratio, name, base, ns in sorted(slower, reverse=True):
        print(f"warning: {name} is {100 * (ratio - 1):.0f} % slower than {baseline_path}: "
              f"{show(ns)} against {show(base)}" + (f" (recorded {show(base / clock)})" if clock != 1.0 else ""))
    missing = sorted(set(now) - set(baseline))
    if missing:
        print(f"note: {len(missing)} benchmarks have no baseline: {', '.join(missing)}")
    print(f"bench-check: {compared} benchmarks compared with {baseline_path}, {len(slower)} more than "
          f"{100 * THRESHOLD:.0f} % slower (timings vary with the machine's load: rerun before believing one)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
