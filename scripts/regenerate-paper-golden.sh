#!/usr/bin/env bash
# Regenerates the golden values of tests/eval/test_paper_regression.cpp from `deconflict paper`.
#
#   scripts/regenerate-paper-golden.sh [--build DIR] [--write]
#
# Flies the paper's seven cases and Table 8 with the built CLI (DIR/bin/deconflict, DIR = build by default) and
# prints the two golden blocks of the test, in the test's format. With --write it replaces the blocks between the
# "BEGIN GOLDEN" and "END GOLDEN" marker comments of the test file instead; `git diff` then shows what moved.
# The values are ours, not the paper's: regenerate only after a change that moves the simulation on purpose, and
# say in the commit why the figures moved.
set -euo pipefail

here=$(cd "$(dirname "$0")/.." && pwd)
build="$here/build"
write=0
while (($#)); do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --write) write=1; shift ;;
    -h | --help) sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "regenerate-paper-golden: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done

cli="$build/bin/deconflict"
if [ ! -x "$cli" ]; then
  echo "regenerate-paper-golden: $cli not found; build first (make build), or pass --build DIR" >&2
  exit 1
fi

out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$cli" paper --scenarios "$here/scenarios/paper" --out "$out" >/dev/null

python3 - "$out/paper.json" "$here/tests/eval/test_paper_regression.cpp" "$write" <<'PY'
import json
import re
import sys

paper_json, test_file, write = sys.argv[1], sys.argv[2], sys.argv[3] == "1"
with open(paper_json) as f:
    paper = json.load(f)


def fmt(x, what):
    """paper.json holds doubles rounded to 6 decimals; print them so, without trailing zeros."""
    if not isinstance(x, (int, float)) or isinstance(x, bool):
        sys.exit(f"regenerate-paper-golden: {what} is {x!r}, not a number")
    s = f"{x:.6f}".rstrip("0").rstrip(".")
    return "0" if s == "-0" else s


MARK = "written by scripts/regenerate-paper-golden.sh --write; do not edit by hand"
lines = [f"  // BEGIN GOLDEN CASES: {MARK}.", "  const Golden golden[] = {"]
for c in paper["cases"]:
    m, n = c["measured"], c["case"]
    values = [fmt(m[k], f"case {n} {k}") for k in
              ("d_min_minus_r_safe_m", "t_d_min_s", "avoidance_duration_s", "recovery_duration_s")]
    lines.append(f"      {{{n}, {', '.join(values)}}},")
lines += ["  };", "  // END GOLDEN CASES"]
cases_block = "\n".join(lines)

lines = [f"  // BEGIN GOLDEN TABLE 8: {MARK}.", "  const double golden[] = {"]
for i, r in enumerate(paper["table8"]):
    value = fmt(r["measured_m"], f"table 8 row {i} measured_m")
    lines.append(f"      {value},  // r_safe {fmt(r['r_safe_m'], 'r_safe_m')} m, c_r {fmt(r['c_r'], 'c_r')}")
lines += ["  };", "  // END GOLDEN TABLE 8"]
table8_block = "\n".join(lines)

if not write:
    print(cases_block)
    print()
    print(table8_block)
    sys.exit(0)

with open(test_file) as f:
    text = f.read()
for name, block in (("CASES", cases_block), ("TABLE 8", table8_block)):
    pattern = re.compile(r"^  // BEGIN GOLDEN " + re.escape(name) + r":.*?^  // END GOLDEN " + re.escape(name) + r"$",
                         re.S | re.M)
    text, count = pattern.subn(lambda _: block, text)
    if count != 1:
        sys.exit(f"regenerate-paper-golden: {test_file}: expected one BEGIN/END GOLDEN {name} block, found {count}")
with open(test_file, "w") as f:
    f.write(text)
print(f"regenerate-paper-golden: rewrote the golden blocks of {test_file}")
PY
