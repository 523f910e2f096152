#!/usr/bin/env python3
"""Sweeps one scenario key and plots the outcome and the climb margin.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/sweep_slider.py \
        --key slider.height --from "8 in" --to "11 in" --points 13 --out out/sweep_slider.png

Each point is `stepsynth.simulate(scenario, **{key: value})` (the rigid model;
MuJoCo is not asked). Writes a PNG (matplotlib's Agg backend: no display needed)
and prints one line per point.
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import stepsynth  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001, "in": 0.0254}


def metres(text):
    """'9 in' -> 0.2286 (lengths only; a plain number is metres)."""
    parts = text.split()
    return float(parts[0]) * (UNITS[parts[1]] if len(parts) > 1 else 1.0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default=os.path.join(HERE, "..", "climbing.toml"))
    ap.add_argument("--key", default="slider.height", help="a length key of the scenario")
    ap.add_argument("--from", dest="lo", default="8.5 in")
    ap.add_argument("--to", dest="hi", default="10.5 in")
    ap.add_argument("--points", type=int, default=9)
    ap.add_argument("--out", default="sweep_slider.png")
    args = ap.parse_args()

    values = np.linspace(metres(args.lo), metres(args.hi), args.points)
    margins, outcomes = [], []
    for v in values:
        r = stepsynth.simulate(args.scenario, no_mujoco=True, rate=0, **{args.key: float(v)})
        m = r.margins["climb_margin"]
        margins.append(np.nan if m is None else m)
        outcomes.append(r.outcome)
        print(f"{args.key} = {v * 1000:7.1f} mm: {r.outcome:<16} climb_margin {m if m is None else m * 1000:.2f} mm")

    fig, ax = plt.subplots(figsize=(7, 4))
    x = values * 1000
    y = np.array(margins) * 1000
    ax.plot(x, y, color="0.6", zorder=1)
    for outcome in sorted(set(outcomes)):
        sel = [o == outcome for o in outcomes]
        ax.scatter(x[sel], y[sel], label=outcome, zorder=2)
    ax.axhline(0, color="k", linewidth=0.8)
    ax.set_xlabel(f"{args.key} [mm]")
    ax.set_ylabel("climb_margin [mm]")
    ax.set_title(f"{os.path.basename(args.scenario)}: climb margin against {args.key}")
    ax.legend(title="outcome")
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
