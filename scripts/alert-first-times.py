#!/usr/bin/env python3
# Usage: scripts/alert-first-times.py BUILD/bin/deconflict OUT_DIR              (docs/interop.md, "Measured: alert levels")
#        scripts/alert-first-times.py --write-daa scenarios/daa                 (writes the recorded encounters below)
# Alert-level first times on encounters of our own making: deconflict's (run --strategy none, DO-365B levels) against
# the DO-365 definitions evaluated here independently of deconflict's code: at every 1 s sample, each intruder's
# straight-line projection from its state then (its recorded state, for the .daa files: sampled from the file, turns
# and late appearances as recorded) is scanned for the entry time of each level's volume (10 ms steps, the first hit
# refined to 1 ms); raw level = the highest level entered within its alerting time; per intruder 2 of 4, its window
# started, with the first value taken as it is, when the aircraft is first reported (DAIDALUS's per-aircraft
# hysteresis); an aircraft not reported at a sample is not traffic then; overall = the highest per intruder.
import json, math, os, subprocess, sys
FT, NMI = 0.3048, 1852.0
D = 0.66 * NMI
LEVELS = [(700 * FT, 55.0), (450 * FT, 55.0), (450 * FT, 25.0)]  # (ZTHR, alerting time); DMOD = HMD = 0.66 nmi, TTHR 35 s
M, N = 2, 4
def violated(s, v, zthr):
    r = math.hypot(s[0], s[1]); sv = s[0] * v[0] + s[1] * v[1]; vv = v[0] ** 2 + v[1] ** 2
    h = r <= D
    if not h and sv < 0:
        tc = -sv / vv; hmd = math.hypot(s[0] + tc * v[0], s[1] + tc * v[1])
        h = hmd <= D and (D * D - r * r) / sv <= 35.0
    return h and abs(s[2]) <= zthr
def entry(s, v, zthr, horizon):
    at = lambda t: violated([s[i] + v[i] * t for i in range(3)], v, zthr)
    for k in range(int(round(horizon / 0.01)) + 1):
        if at(k * 0.01):
            for j in range(max(0, 10 * k - 9), 10 * k + 1):
                if at(j * 0.001): return j * 0.001
    return None
def raw_level(s, v):
    firsts = {}
    raw = 0
    for L, (z, at) in enumerate(LEVELS, 1):
        if z not in firsts: firsts[z] = entry(s, v, z, max(a for zz, a in LEVELS if zz == z))
        if firsts[z] is not None and firsts[z] <= at: raw = L
    return raw
class Filter:  # M of N over one intruder's raw levels, the first sample taken as it is
    def __init__(self): self.window = None
    def update(self, raw):
        self.window = [raw] * M if self.window is None else (self.window + [raw])[-N:]
        return max([L for L in (1, 2, 3) if sum(1 for x in self.window if x >= L) >= M], default=0)
def first_times(states, times):
    # states(t) -> (own (p, v), {intruder: (p, v)} reported at t). DAIDALUS's rule: an aircraft's M of N starts
    # when it is first reported; one not reported at a sample is not traffic then (no alert, its window waits).
    filters, firsts = {}, [None, None, None]
    for t in times:
        (op, ov), intruders = states(t)
        overall = 0
        for name, (ip, iv) in sorted(intruders.items()):
            raw = raw_level([ip[i] - op[i] for i in range(3)], [iv[i] - ov[i] for i in range(3)])
            overall = max(overall, filters.setdefault(name, Filter()).update(raw))
        for L in (1, 2, 3):
            if firsts[L - 1] is None and overall >= L: firsts[L - 1] = t
    return firsts
def straight_hand(own, intr, duration):
    line = lambda p, v, t: ([p[i] + v[i] * t for i in range(3)], v)
    return first_times(lambda t: (line(own[0], own[1], t), {"b": line(intr[0], intr[1], t)}), range(int(duration) + 1))
fmt = lambda xs: " / ".join("-" if x is None else f"{x:g}" for x in xs)

# ---- recorded encounters (.daa, Euclidean, 1 s records over 150 s): their motion as functions of time ----
def straight(p, v): return lambda t: ([p[i] + v[i] * t for i in range(3)], list(v))
W = math.radians(1.5)  # the turning intruder's rate, left (counter-clockwise seen from above)
R = 50.0 / W
def turning(t):  # north at 50 m/s from (9000 + R, 150 - R), turning left for 60 s onto west along y = 150
    c = (9000.0, 150.0 - R)
    if t <= 60.0:
        a = W * t
        return [c[0] + R * math.cos(a), c[1] + R * math.sin(a), 1000.0], [-50.0 * math.sin(a), 50.0 * math.cos(a), 0.0]
    return [9000.0 - 50.0 * (t - 60.0), 150.0, 1000.0], [-50.0, 0.0, 0.0]
OWN = straight([0, 0, 1000], [50, 0, 0])
DAA_CASES = {
  "two_intruders": ("two intruders: A head-on from 12 km, co-altitude; B crossing from 5 km south-east, 600 ft above, "
                    "northbound at 50 m/s", {"A": (straight([12000, 0, 1000], [-50, 0, 0]), 0),
                                              "B": (straight([4000, -3000, 1000 + 600 * FT], [0, 50, 0]), 0)}),
  "turning_intruder": ("a turning intruder: northbound, turning left at 1.5 deg/s for 60 s onto a head-on course "
                       "150 m aside, co-altitude", {"Turner": (turning, 0)}),
  "late_traffic": ("late traffic: a head-on intruder 100 m aside, co-altitude, first reported at 40 s, 6 km away",
                   {"Late": (straight([10000, 100, 1000], [-50, 0, 0]), 40)}),
}
def write_daa(directory):
    for name, (what, intruders) in DAA_CASES.items():
        rows = [f"# {what}.", "# Of our own making (scripts/alert-first-times.py --write-daa): the ownship east at 50 m/s "
                "from (0, 0, 1000 m); 1 s records.", "NAME sx sy sz vx vy vz time",
                "[none] [m] [m] [m] [m/s] [m/s] [m/s] [s]"]
        for t in range(151):
            for ac, (motion, first) in [("Ownship", (OWN, 0))] + list(intruders.items()):
                if t < first: continue
                p, v = motion(float(t))
                rows.append(f"{ac}, {p[0]:.3f}, {p[1]:.3f}, {p[2]:.3f}, {v[0]:.4f}, {v[1]:.4f}, {v[2]:.4f}, {t}")
        open(os.path.join(directory, name + ".daa"), "w").write("\n".join(rows) + "\n")
def read_daa(path):  # the file's records, as the file says them: {time: {name: (p, v)}}, the first aircraft
    lines = [l.split("#")[0].strip() for l in open(path)]
    lines = [l for l in lines if l]
    assert lines[0].split() == "NAME sx sy sz vx vy vz time".split() and lines[1].split() == \
        "[none] [m] [m] [m] [m/s] [m/s] [m/s] [s]".split(), path
    records, first = {}, None
    for l in lines[2:]:
        f = [x.strip() for x in l.split(",")]
        first = first or f[0]
        records.setdefault(float(f[7]), {})[f[0]] = ([float(x) for x in f[1:4]], [float(x) for x in f[4:7]])
    return records, first
def daa_hand(path):
    records, own = read_daa(path)
    return first_times(lambda t: (records[t][own], {k: x for k, x in records[t].items() if k != own}), sorted(records))
def ours(binary, args, out):
    subprocess.run([binary, "run"] + args + ["--strategy", "none", "--out", out, "--force"], check=True, capture_output=True)
    j = json.load(open(f"{out}/summary.json"))
    return [j["first_alert_level_s"][k] for k in ("1", "2", "3")]

CASES = {
  "head-on": ([0, 0, 1000], [50, 0, 0], [10000, 0, 1000], [-50, 0, 0]),
  "crossing": ([-6000, 0, 1000], [50, 0, 0], [0, -7200, 1000], [0, 60, 0]),
  "overtaking": ([0, 0, 1000], [60, 0, 0], [5000, 100, 1000], [30, 0, 0]),
  "vertical": ([0, 0, 1000], [50, 0, 0], [0, 0, 1000 + 1000 * FT], [50, 0, -2]),
  "near-miss-1300m": ([0, 0, 1000], [50, 0, 0], [8000, 1300, 1000], [-50, 0, 0]),
  "climbing-head-on": ([0, 0, 1000], [50, 0, 0], [9000, 200, 700], [-50, 0, 3]),
}
if sys.argv[1] == "--write-daa":
    write_daa(sys.argv[2]); sys.exit(0)
binary, out = sys.argv[1:]
scenarios = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenarios", "daa")
print("| encounter | ours 1 / 2 / 3 s | by hand 1 / 2 / 3 s |\n|---|---|---|")
for name, (op, ov, ip, iv) in CASES.items():
    y = f"""name: {name}\nduration_s: 150\ndt_s: 0.01\nt_sam_s: 1\navoidance: {{r_safe_m: 556, c_r: 0.0}}
ownship: {{id: own, position_m: {op}, velocity_mps: {ov}}}
intruders:\n  - {{id: b, position_m: {ip}, velocity_mps: {iv}}}\nwell_clear: {{volume: do365}}\n"""
    f = f"{out}/{name}.yaml"; open(f, "w").write(y)
    print(f"| {name} | {fmt(ours(binary, [f], f'{out}/{name}'))} | {fmt(straight_hand([op, ov], [ip, iv], 150))} |")
for name in DAA_CASES:
    f = os.path.normpath(os.path.join(scenarios, name + ".daa"))
    print(f"| {name} | {fmt(ours(binary, [f, '--replay-ownship'], f'{out}/{name}'))} | {fmt(daa_hand(f))} |")
