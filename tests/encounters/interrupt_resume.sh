#!/usr/bin/env bash
# A sweep stopped by SIGINT mid-run leaves complete JSON lines and a summary marked incomplete and exits 130;
# `sweep --resume DIR`, stopped again by SIGTERM (exit 143) and resumed once more, then finishes it with the bytes
# of an uninterrupted sweep of the same arguments (docs/encounters.md, "Interruption and resume"). Usage: interrupt_resume.sh CLI MODEL WORK
set -euo pipefail
# Job control: the background sweeps get SIGINT's default disposition, as under a terminal (a shell without it starts
# them with SIGINT ignored, and deconflict keeps an ignored signal ignored).
set -m
cli=$1
model=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
# Long enough that the interruption falls well inside it, even on a fast machine (a block is 1024 encounters).
args=(sweep --model "$model" --encounters 12000 --seed 11 --strategy es,none --threads 2)

"$cli" "${args[@]}" --out "$work/whole" >/dev/null

"$cli" "${args[@]}" --out "$work/cut" >"$work/cut.log" 2>&1 &
pid=$!
# Interrupt once the first block is on disk.
for _ in $(seq 600); do
  [ -s "$work/cut/encounters.jsonl" ] && break
  sleep 0.05
done
kill -INT "$pid"
status=0
wait "$pid" || status=$?
cat "$work/cut.log"
[ "$status" -eq 130 ] || { echo "FAIL: interrupted sweep exited $status, not 130"; exit 1; }

python3 - "$work/cut" <<'PY'
import json, sys
d = sys.argv[1]
data = open(f"{d}/encounters.jsonl", "rb").read()
assert data.endswith(b"\n"), "the last line is incomplete"
lines = data.decode().splitlines()
for k, line in enumerate(lines):
    json.loads(line)  # every line is complete JSON
indices = [json.loads(l)["index"] for l in lines]
assert indices == sorted(indices), "lines out of index order"
s = json.load(open(f"{d}/summary.json"))
assert s["complete"] is False, "summary not marked incomplete"
done = s["encounters_done"]
assert 0 < done < 12000, f"encounters_done = {done}: the interruption did not fall inside the sweep"
assert len(lines) == 2 * done and indices[-1] == done - 1, "the lines are not those of the encounters done"
assert "Incomplete" in open(f"{d}/summary.md").read()
print(f"interrupted after {done} encounters, {len(lines)} complete lines")
PY

# The resumed sweep stopped again, by SIGTERM this time (exit 143), then resumed to the end.
before=$(stat -c %s "$work/cut/encounters.jsonl")
"$cli" sweep --resume "$work/cut" --threads 2 >"$work/cut2.log" 2>&1 &
pid=$!
for _ in $(seq 600); do
  [ "$(stat -c %s "$work/cut/encounters.jsonl")" -gt "$before" ] && break
  sleep 0.05
done
kill -TERM "$pid"
status=0
wait "$pid" || status=$?
cat "$work/cut2.log"
if [ "$status" -eq 143 ]; then
  python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); assert s["complete"] is False' "$work/cut/summary.json"
  "$cli" sweep --resume "$work/cut" --threads 2 >/dev/null
elif [ "$status" -ne 0 ]; then
  echo "FAIL: the resumed sweep stopped by SIGTERM exited $status, not 143"
  exit 1
fi  # 0: it finished before the signal came; the comparison below still holds
for f in encounters.jsonl summary.json summary.md encounter_model.yaml; do
  cmp "$work/whole/$f" "$work/cut/$f" || { echo "FAIL: $f differs from the uninterrupted sweep's"; exit 1; }
done
[ ! -e "$work/cut/checkpoint" ] || { echo "FAIL: the checkpoint is left behind"; exit 1; }
# Resuming a complete sweep, or with an option that disagrees with the directory, is refused.
if "$cli" sweep --resume "$work/cut" 2>/dev/null; then echo "FAIL: resumed a complete sweep"; exit 1; fi
echo "resumed: the same bytes as the uninterrupted sweep"
