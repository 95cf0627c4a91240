#!/usr/bin/env python3
# Usage: scripts/alert-first-times.py BUILD/bin/deconflict OUT_DIR (docs/interop.md, "Measured: alert levels").
# Alert-level first times on encounters of our own making: deconflict's (run --strategy none, DO-365B levels) against
# the DO-365 definitions evaluated here independently (a 1 ms scan of the violation test, M of N 2 of 4 at 1 s).
import json, math, subprocess, sys
FT, NMI = 0.3048, 1852.0
D = 0.66 * NMI
LEVELS = [(700 * FT, 55.0), (450 * FT, 55.0), (450 * FT, 25.0)]  # (ZTHR, alerting time); DMOD = HMD = 0.66 nmi, TTHR 35 s
def violated(s, v, zthr):
    r = math.hypot(s[0], s[1]); sv = s[0] * v[0] + s[1] * v[1]; vv = v[0] ** 2 + v[1] ** 2
    h = r <= D
    if not h and sv < 0:
        tc = -sv / vv; hmd = math.hypot(s[0] + tc * v[0], s[1] + tc * v[1])
        h = hmd <= D and (D * D - r * r) / sv <= 35.0
    return h and abs(s[2]) <= zthr
def entry(s, v, zthr, horizon):
    t = 0.0
    while t <= horizon:
        if violated([s[i] + v[i] * t for i in range(3)], v, zthr): return t
        t += 0.001
    return None
def hand(own, intr, duration):
    firsts = [None, None, None]; window = None
    for k in range(int(duration) + 1):
        t = float(k); s = [intr[0][i] + intr[1][i] * t - own[0][i] - own[1][i] * t for i in range(3)]
        v = [intr[1][i] - own[1][i] for i in range(3)]
        raw = 0
        for L, (z, at) in enumerate(LEVELS, 1):
            if entry(s, v, z, at) is not None: raw = L
        window = [raw, raw] if window is None else (window + [raw])[-4:]
        for L in (1, 2, 3):
            if firsts[L - 1] is None and sum(1 for x in window if x >= L) >= 2: firsts[L - 1] = t
    return firsts
CASES = {
  "head-on": ([0, 0, 1000], [50, 0, 0], [10000, 0, 1000], [-50, 0, 0]),
  "crossing": ([-6000, 0, 1000], [50, 0, 0], [0, -7200, 1000], [0, 60, 0]),
  "overtaking": ([0, 0, 1000], [60, 0, 0], [5000, 100, 1000], [30, 0, 0]),
  "vertical": ([0, 0, 1000], [50, 0, 0], [0, 0, 1000 + 1000 * FT], [50, 0, -2]),
  "near-miss-1300m": ([0, 0, 1000], [50, 0, 0], [8000, 1300, 1000], [-50, 0, 0]),
  "climbing-head-on": ([0, 0, 1000], [50, 0, 0], [9000, 200, 700], [-50, 0, 3]),
}
binary, out = sys.argv[1], sys.argv[2]
print("| encounter | ours 1 / 2 / 3 s | by hand 1 / 2 / 3 s |\n|---|---|---|")
for name, (op, ov, ip, iv) in CASES.items():
    y = f"""name: {name}\nduration_s: 150\ndt_s: 0.01\nt_sam_s: 1\navoidance: {{r_safe_m: 556, c_r: 0.0}}
ownship: {{id: own, position_m: {op}, velocity_mps: {ov}}}
intruders:\n  - {{id: b, position_m: {ip}, velocity_mps: {iv}}}\nwell_clear: {{volume: do365}}\n"""
    f = f"{out}/{name}.yaml"; open(f, "w").write(y)
    subprocess.run([binary, "run", f, "--strategy", "none", "--out", f"{out}/{name}", "--force"], check=True, capture_output=True)
    j = json.load(open(f"{out}/{name}/summary.json"))
    ours = [j["first_alert_level_s"][k] for k in ("1", "2", "3")]
    fmt = lambda xs: " / ".join("-" if x is None else f"{x:g}" for x in xs)
    print(f"| {name} | {fmt(ours)} | {fmt(hand([op, ov], [ip, iv], 150))} |")
