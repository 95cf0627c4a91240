#!/usr/bin/env python3
"""A study in a few lines: ES against a strategy of your own on the same random encounters, d_min plotted.

The strategy below is deliberately naive (turn right, away from any intruder within 2 km, then fly the plan again);
replace its decide() with your idea. Run from the repository, after `make python`:

    PYTHONPATH=build/python /usr/bin/python3 examples/python/study.py --encounters 10000 --out study.png
"""
import argparse
import math

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import deconflict  # noqa: E402


class TurnAway:
    """Right 45 degrees off the plan while an intruder is within 2 km and closing; the plan otherwise."""

    name = "turn-away"

    def __init__(self, context):
        self.context = context  # the plan, t_sam_s, r_safe_m, c_r, limits (deconflict.FlightContext)

    def decide(self, state):
        ahead = self.context.plan_at(state.t_s + self.context.t_sam_s)
        for b in state.intruders:
            offset = b.position_m - state.position_m
            closing = np.dot(offset, b.velocity_mps - state.velocity_mps) < 0.0
            if closing and np.linalg.norm(offset) < 2000.0:
                return ahead.heading_rad - math.radians(45.0), 0.0, state.speed_mps, "avoiding"
        return ahead.heading_rad, ahead.elevation_rad, state.speed_mps


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--encounters", type=int, default=2000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--out", default="study.png")
    args = parser.parse_args()

    strategies = ["es", TurnAway, "none"]
    records, summary, _ = deconflict.sweep(encounters=args.encounters, seed=args.seed, strategies=strategies,
                                           threads=args.threads)

    fig, ax = plt.subplots(figsize=(8, 4.5))
    bins = np.linspace(0.0, 3.0, 61)
    for per in summary["per_strategy"]:
        name = per["strategy"]
        mine = records[records["strategy"] == name]
        los = per["loss_of_separation"]
        low, high = los["wilson95"]
        label = f"{name}: loss of separation {los['rate']:.2%} (95 % {low:.2%} to {high:.2%})"
        ax.hist(np.clip(mine["d_min_m"] / mine["r_safe_m"], 0.0, 3.0), bins=bins, histtype="step", label=label)
        print(label)
    ax.axvline(1.0, color="black", linewidth=0.8)
    ax.set_xlabel("d_min / r_safe (clipped at 3)")
    ax.set_ylabel("encounters")
    ax.set_title(f"{args.encounters} encounters of the default model, seed {args.seed}")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
