#!/usr/bin/python3
"""How often the rigid model and MuJoCo agree on designs at the climbing boundary.

Border designs are where the engines' differences decide outcomes, so that is where
they are drawn (docs/physics-crosscheck.md, "The agreement benchmark"):

1. For each robot (the thesis base robot of examples/climbing.toml, the second robot of
   examples/my_robot.toml) and each drive ("all", "rear"), a random design around the
   robot's own: slider mass, stiffness, rest and height, and the profile's accelerate /
   brake / after levels and durations, each scaled by a uniform factor (RANGES below).
2. Its start gap is scanned over the robot's gap +/- 60 mm in 6 mm steps in the rigid
   model; at each change between climbed and not climbed the gap is bisected to 0.25 mm
   (the rigid border), and the designs 1, 4 and 10 mm either side of it are kept.
3. Every kept design runs in both engines (`stepsynth crosscheck`).

Reported per robot and drive and per distance from the rigid border: the designs, the
outcome agreement (climbed or not in both; and the same outcome name), the agreement when
a rigid climb counts only as the design questions count sampled climbs (front clearance
>= -2 mm, robust/climb_counting.hpp), and on the designs both engines call climbed the
median and 90th percentile of |rigid - MuJoCo climb margin|. At 1 mm the rigid verdicts
of a pair differ by construction, so a MuJoCo border more than 1 mm away from the rigid
one disagrees on exactly one of the two. Each disagreement is listed (--rows) with the
rigid model's step touches (how each wheel crossed).

  scripts/agreement_benchmark.py [--pairs N] [--seed S] [--json FILE] [--rows]

Uses the Python module (build/python; PYTHONPATH is set from the repository when
unset). N border pairs per robot and drive (default 15: 120 designs); a robot and drive
with no climbing design within --attempts draws is reported as such. About 2 s per
design on one core, mostly MuJoCo's.
"""
import argparse
import json
import os
import random
import statistics
import sys
import tomllib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "build", "python"))
import stepsynth  # noqa: E402
import border_rows  # noqa: E402  (scripts/, beside this file)

# The robots: their scenario files, and a thesis-base profile in the accelerate /
# brake / after form (climbing.toml's knots: 0.7 g for 0.274 s, -0.7 g for 0.2075 s,
# 5 m/s^2 for 0.2 s).
ROBOTS = {
    "thesis base": ("examples/climbing.toml",
                    {"accel": 6.864655, "accel_time": 0.274, "brake": 6.864655, "brake_time": 0.2085,
                     "after": 5.0, "after_time": 0.2}),
    "second robot": ("examples/my_robot.toml", None),
}
DRIVES = ("all", "rear")
# Uniform factor ranges of the random designs.
RANGES = {
    ("slider", "mass"): (0.8, 1.2),
    ("slider", "stiffness"): (0.8, 1.2),
    ("slider", "rest"): (0.9, 1.1),
    ("slider", "height"): (0.8, 1.2),
    ("profile", "accel"): (0.85, 1.15),
    ("profile", "accel_time"): (0.85, 1.15),
    ("profile", "brake"): (0.85, 1.15),
    ("profile", "brake_time"): (0.8, 1.2),
    ("profile", "after"): (0.7, 1.3),
    ("profile", "after_time"): (0.8, 1.2),
}
GAP_SPAN_M, GAP_STEP_M, BISECT_TO_M = 0.060, 0.006, 0.00025
BORDER_OFFSETS_M = (0.001, 0.004, 0.010)  # the judged designs' distances from the rigid border
COUNTED_FRONT_CLEARANCE_M = -0.002  # robust::kDefaultSampleFrontClearance


def scaled(value, factor):
    """A scenario value times factor: a number, or a string "<number> <unit>" kept in its unit."""
    if isinstance(value, (int, float)):
        return value * factor
    number, _, unit = value.strip().partition(" ")
    return f"{float(number) * factor!r} {unit}"


def base_scenario(name):
    path, profile = ROBOTS[name]
    with open(os.path.join(ROOT, path), "rb") as f:
        sc = tomllib.load(f)
    if profile is not None:
        sc["profile"] = {"start_speed": sc["profile"].get("start_speed", 0.0), **profile}
    sc["simulation"] = {**sc.get("simulation", {}), "sample_rate": 0}
    sc.pop("uncertainty", None)
    return sc


def gap_m(sc):
    """The SI start gap, read back through stepsynth's echo of the scenario."""
    return stepsynth.simulate(sc, no_mujoco=True, duration=0.001).json["scenario"]["step"]["gap"]


def random_design(base, rng):
    sc = json.loads(json.dumps(base))
    for (section, key), (lo, hi) in RANGES.items():
        if key not in sc[section]:
            continue
        sc[section][key] = scaled(base[section][key], rng.uniform(lo, hi))
    return sc


def climbs(sc, gap):
    sc["step"]["gap"] = gap
    try:
        return stepsynth.simulate(sc, no_mujoco=True).outcome == "climbed"
    except stepsynth.InputError:
        return None  # outside the valid ranges (e.g. a gap the robot starts past)


def borders(sc, gap0):
    """The gaps of the climbed / not-climbed changes along the gap, to BISECT_TO_M."""
    n = int(round(GAP_SPAN_M / GAP_STEP_M))
    gaps = [gap0 + GAP_STEP_M * i for i in range(-n, n + 1)]
    verdicts = [climbs(sc, g) for g in gaps]
    pairs = []
    for (ga, va), (gb, vb) in zip(zip(gaps, verdicts), zip(gaps[1:], verdicts[1:])):
        if va is None or vb is None or va == vb:
            continue
        lo, hi = ga, gb  # verdict va at lo, vb at hi
        while hi - lo > BISECT_TO_M:
            mid = 0.5 * (lo + hi)
            vm = climbs(sc, mid)
            if vm is None:
                break
            lo, hi = (mid, hi) if vm == va else (lo, mid)
        pairs.append(0.5 * (lo + hi))
    return pairs


def nan_if_none(x):
    return float("nan") if x is None else x


def judge(sc, gap):
    sc = json.loads(json.dumps(sc))
    sc["step"]["gap"] = gap
    rigid = stepsynth.simulate(sc, no_mujoco=True).json
    cross = stepsynth.crosscheck(sc).json
    return {"gap": gap, "rigid": rigid["outcome"], "mujoco": cross["mujoco"]["outcome"],
            "rigid_front_clearance": nan_if_none(rigid["margins"]["front_clearance"]),
            "rigid_margin": nan_if_none(rigid["margins"]["climb_margin"]),
            "mujoco_margin": nan_if_none(cross["mujoco"]["margins"]["climb_margin"]),
            "touches": rigid.get("step_touches"), "scenario": sc}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--pairs", type=int, default=8, help="borders per robot and drive (default 8: 6 designs each)")
    ap.add_argument("--attempts", type=int, default=80, help="random designs tried per robot and drive (default 80)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--json", help="write every judged design here")
    ap.add_argument("--rows", action="store_true", help="print every disagreement")
    args = ap.parse_args()
    rng = random.Random(args.seed)
    judged = []
    for robot in ROBOTS:
        base = base_scenario(robot)
        for drive in DRIVES:
            base["robot"]["drive"] = drive
            gap0 = gap_m(base)
            found, attempts = 0, 0
            while found < args.pairs and attempts < args.attempts:
                attempts += 1
                sc = random_design(base, rng)
                for border in borders(sc, gap0)[: args.pairs - found]:
                    for offset in BORDER_OFFSETS_M:
                        for gap in (border - offset, border + offset):
                            judged.append({"robot": robot, "drive": drive, "offset": offset, **judge(sc, gap)})
                    found += 1
                print(f"{robot}, {drive} drive: {found} borders after {attempts} designs", file=sys.stderr)
    report(judged, args.rows)
    if args.json:
        border_rows.write_json(args.json, judged)


def summary_row(label, rows):
    n = len(rows)
    agree = sum((r["rigid"] == "climbed") == (r["mujoco"] == "climbed") for r in rows)
    counted = sum((r["rigid"] == "climbed" and r["rigid_front_clearance"] >= COUNTED_FRONT_CLEARANCE_M)
                  == (r["mujoco"] == "climbed") for r in rows)
    same = sum(r["rigid"] == r["mujoco"] for r in rows)
    both = [abs(r["rigid_margin"] - r["mujoco_margin"]) * 1e3 for r in rows
            if r["rigid"] == "climbed" and r["mujoco"] == "climbed"]
    med = f"{statistics.median(both):.2f}" if both else "-"
    p90 = f"{sorted(both)[int(0.9 * (len(both) - 1))]:.2f}" if both else "-"
    return (f"| {label} | {n} | {sum(r['rigid'] == 'climbed' for r in rows)} | {sum(r['mujoco'] == 'climbed' for r in rows)} "
            f"| {agree} ({100.0 * agree / n:.1f} %) | {same} | {counted} ({100.0 * counted / n:.1f} %) | {len(both)} | {med} | {p90} |"
            if n else f"| {label} | 0 | | | | | | | | |")


def report(judged, rows):
    print("| robot, drive | designs | rigid climbs | MuJoCo climbs | climbed-or-not agree | same outcome "
          "| agree, rigid climbs counted | both climbed | median abs margin diff mm | 90 % mm |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for robot in ROBOTS:
        for drive in DRIVES:
            print(summary_row(f"{robot}, {drive}", [r for r in judged if r["robot"] == robot and r["drive"] == drive]))
    for offset in BORDER_OFFSETS_M:
        print(summary_row(f"all, {1e3 * offset:.0f} mm from the rigid border", [r for r in judged if r["offset"] == offset]))
    print(summary_row("all", judged))
    if rows:
        for r in judged:
            if (r["rigid"] == "climbed") != (r["mujoco"] == "climbed"):
                t = r["touches"] or {}
                print(f"  {r['robot']}, {r['drive']}: gap {r['gap']:.4f} m rigid {r['rigid']} ({1e3 * r['rigid_margin']:+.2f} mm, "
                      f"front {t.get('front')}, rear {t.get('rear')}) MuJoCo {r['mujoco']} ({1e3 * r['mujoco_margin']:+.2f} mm)")


if __name__ == "__main__":
    main()
