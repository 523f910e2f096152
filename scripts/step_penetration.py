#!/usr/bin/env python3
"""Does any run put a wheel inside the step? A check of the rigid model's contact guards.

For every border design of the agreement benchmark (scripts/agreement_benchmark.py --json
FILE) and, with --examples, every examples/*.toml, the rigid model's run is sampled at
--rate Hz and each wheel centre's distance to the step block {x >= riser, z <= H} is
taken (StepGeometry::GapToStep: negative inside the block, less the radius). A run whose
deepest sample is more than --tolerance inside is listed with the wheel, the time and the
phase, and the count is printed: 0 is what a rigid model must give (docs/model.md,
section 4, "Zeno": the guards' 1 nm slack and the released wheel's placement).

    /usr/bin/python3 scripts/step_penetration.py --designs bench.json [--traction slip] [--examples]
                                                 [--overrides SECTION.KEY=VALUE,...]

A wheel whose tyre is on the corner under simulation.corner_landing = "compliant" (its
phase's mark `<WHEEL>_TYRE_ON_CORNER`) is pressed into it by design: those samples are not
counted, and their deepest sinkage is printed apart.

Needs the Python module (build/python, built by the default build).
"""
import argparse
import glob
import json
import math
import multiprocessing
import os
import sys
import tomllib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "build", "python"))
import stepsynth  # noqa: E402
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import border_rows  # noqa: E402  (scripts/, beside this file)


def deepest_inside(task):
    """(label, outcome, depth m, (wheel, t, phase)) of one run: the deepest sample inside the step."""
    label, scenario, traction, rate, overrides = task
    sc = border_rows.edited(scenario, {**({"robot.traction": traction} if traction else {}), **overrides,
                                       "simulation.sample_rate": rate})
    try:
        r = stepsynth.simulate(sc, no_mujoco=True).json
    except stepsynth.InputError as e:  # e.g. a motor torque limit with --traction slip
        return label, f"not run: {e}", 0.0, None, 0.0
    s = r["scenario"]  # SI, as the run used it
    length, radius = s["robot"]["wheelbase"], s["robot"]["wheel_radius"]
    height = s["step"]["height"]
    riser = length + radius + s["step"]["gap"]
    tr = r["trajectory"]
    deepest, where = 0.0, None
    if not height > 0.0:
        return label, r["outcome"], 0.0, None, 0.0
    tyre = 0.0  # the deepest sinkage of a compliant tyre on the corner
    for k in range(len(tr["t"])):
        x, z, th = tr["x"][k], tr["z"][k], tr["theta"][k]
        for wheel, cx, cz in (("rear", x, z), ("front", x + length * math.cos(th), z + length * math.sin(th))):
            if cx >= riser and cz <= height:
                distance = -min(cx - riser, height - cz)
            else:
                distance = math.hypot(max(riser - cx, 0.0), max(cz - height, 0.0))
            depth = radius - distance
            if wheel.upper() + "_TYRE_ON_CORNER" in tr["phase"][k]:
                tyre = max(tyre, depth)
                continue
            if depth > deepest:
                deepest, where = depth, (wheel, tr["t"][k], tr["phase"][k])
    return label, r["outcome"], deepest, where, tyre


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--designs", help="the agreement benchmark's --json file")
    ap.add_argument("--examples", action="store_true", help="also every examples/*.toml")
    ap.add_argument("--traction", choices=["rolling", "slip"], help="robot.traction for every run (default: each file's)")
    ap.add_argument("--rate", type=float, default=500.0, help="samples per second (default 500)")
    ap.add_argument("--tolerance", type=float, default=1e-3, help="m inside the step that count (default 1 mm)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--overrides", default="", help="SECTION.KEY=VALUE,... scenario edits for every run")
    args = ap.parse_args()
    overrides = border_rows.parse_overrides(args.overrides)
    tasks = []
    if args.designs:
        with open(args.designs) as f:
            for i, row in enumerate(json.load(f)):
                tasks.append((f"{row['robot']}, {row['drive']}, #{i}", row["scenario"], args.traction, args.rate,
                              overrides))
    if args.examples:
        for path in sorted(glob.glob(os.path.join(ROOT, "examples", "*.toml"))):
            with open(path, "rb") as f:
                sc = tomllib.load(f)
            tasks.append((os.path.basename(path)[:-5], sc, args.traction, args.rate, overrides))
    if not tasks:
        ap.error("nothing to run: give --designs and/or --examples")
    inside = not_run = 0
    tyre_deepest, tyre_label = 0.0, None
    with multiprocessing.Pool(args.jobs) as pool:
        for label, outcome, depth, where, tyre in pool.imap(deepest_inside, tasks):
            if tyre > tyre_deepest:
                tyre_deepest, tyre_label = tyre, label
            if outcome.startswith("not run"):
                not_run += 1
                print(f"{label}: {outcome}")
            if depth > args.tolerance:
                inside += 1
                wheel, t, phase = where
                print(f"{label}: {outcome}, the {wheel} wheel {1e3 * depth:.1f} mm inside the step at {t:.3f} s ({phase})")
    if tyre_label:
        print(f"deepest sinkage of a compliant tyre on the corner: {1e3 * tyre_deepest:.2f} mm ({tyre_label})")
    print(f"runs with a wheel more than {1e3 * args.tolerance:g} mm inside the step: {inside} of "
          f"{len(tasks) - not_run} ({not_run} not run: the scenario is invalid with these options)")
    return 1 if inside else 0


if __name__ == "__main__":
    sys.exit(main())
