#!/usr/bin/env python3
# Usage: scripts/sweep-nuisance.py SWEEP_DIR (a sweep of es, es-robust and none; docs/safety.md, "Well-clear volumes").
# Per strategy: do365 loss rate; among encounters whose `none` flight stays well clear of do365, the share in which
# the strategy alerted (first_alert_s not null: a decision with a conflict or off the nominal phase).
import json, sys, collections
rows = collections.defaultdict(dict)
for line in open(sys.argv[1] + "/encounters.jsonl"):
    j = json.loads(line); rows[j["index"]][j["strategy"]] = j
n = len(rows); clear = [i for i, r in rows.items() if not r["none"]["loss_of_separation"]]
for s in ("es", "es-robust", "none"):
    loss = sum(r[s]["loss_of_separation"] for r in rows.values())
    nmac = sum(r[s]["nmac"] for r in rows.values())
    alert = sum(rows[i][s]["first_alert_s"] is not None for i in clear)
    print(f"| {s} | {loss} / {n} ({100*loss/n:.2f} %) | {nmac} | {alert} / {len(clear)} ({100*alert/len(clear):.1f} %) |")
