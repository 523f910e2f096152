#!/usr/bin/python3
"""The climb-margin difference between the rigid model and MuJoCo, and where the approaches part.

Issue 26 (docs/physics-crosscheck.md, "The climb-margin difference and the approach"). For
each design of an agreement benchmark file (scripts/agreement_benchmark.py --json):

- both engines' outcome and front / rear clearance (`stepsynth.crosscheck`), so that on the
  designs both call climbed the difference rigid - MuJoCo can be split by robot and drive,
  by its sign and by which wheel sets each engine's margin (the front's touch margin or the
  rear's);
- where the rigid front wheel lands on the corner (`front_landing_corner`), the state of
  MuJoCo's run at that time against the rigid run's just before it: how far MuJoCo's rear
  axle is behind (dx, mm), its pitch below (deg), how much later its front lifted off (ms),
  and the front clearance difference (mm);
- MuJoCo's deepest sinkage of the front tyre into the step box (its contact log), and its
  correlation with the front clearance difference where the margin is the front's in both.

  scripts/margin_difference.py --designs BENCH.json [--traction rolling|slip]
                               [--servo-time-constant TAU] [--mujoco-option NAME=VALUE ...]
                               [--jobs N] [--json OUT]

--servo-time-constant TAU declares the drive a speed servo of TAU seconds in the scenario
(drivetrain.servo_time_constant): both engines then model it (docs/model.md section 10).
  scripts/margin_difference.py --from-json OUT

Medians with [10 %, 90 %]. Uses the Python module (build/python); about 1 s per design.
"""
import argparse
import json
import math
import multiprocessing
import os
import statistics
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "build", "python"))
import stepsynth  # noqa: E402
import border_rows  # noqa: E402  (scripts/, beside this file)


def judge(task):
    i, row, traction, servo, mj = task
    sc = json.loads(json.dumps(row["scenario"]))
    if traction:
        sc.setdefault("robot", {})["traction"] = traction
    if servo:
        sc.setdefault("drivetrain", {})["servo_time_constant"] = servo
    c = stepsynth.crosscheck(sc, mujoco_options=dict(mj, contact_log=1)).json
    log = c["mujoco"].get("contact_log", {})
    out = {"i": i, "front_sinkage": max(log.get("front_step_penetration") or [0.0]), "robot": row["robot"], "drive": row["drive"], "offset": row["offset"]}
    for e in ("rigid", "mujoco"):
        m = c[e]["margins"]
        out[e] = c[e]["outcome"]
        out[e + "_front"] = m.get("front_clearance")
        out[e + "_rear"] = m.get("rear_clearance")
        out[e + "_margin"] = m.get("climb_margin")
    r = stepsynth.simulate(sc, no_mujoco=True, rate=1000)
    landing = [e for e in r.events if e["kind"] == "front_landing_corner"]
    lift_r = next((e["t"] for e in r.events if e["kind"] == "front_liftoff"), None)
    lift_m = c["mujoco"]["events"].get("front_liftoff")
    if landing:
        t = landing[0]["t"]
        tr, tm = r.trajectory, c["mujoco"]["trajectory"]
        j = max(q for q in range(len(tr["t"])) if tr["t"][q] < t)
        k = min(range(len(tm["t"])), key=lambda q: abs(tm["t"][q] - t))
        out.update({"landing_t": t, "dx_mm": 1e3 * (tr["x"][j] - tm["x"][k]),
                    "dtheta_deg": math.degrees(tr["theta"][j] - tm["theta"][k])})
    if lift_r is not None and lift_m is not None:
        out["liftoff_delay_ms"] = 1e3 * (lift_m - lift_r)
    return out


q = border_rows.median_range


def mm(x):
    return 1e3 * x


def report(rows):
    climbed = lambda o: o == "climbed"  # noqa: E731
    agree = sum(climbed(r["rigid"]) == climbed(r["mujoco"]) for r in rows)
    both = [r for r in rows if climbed(r["rigid"]) and climbed(r["mujoco"])]
    print(f"{len(rows)} designs, climbed-or-not agree {agree} ({100.0 * agree / len(rows):.1f} %), "
          f"both climbed {len(both)}\n")
    groups = sorted({(r["robot"], r["drive"]) for r in rows})
    print("Designs both engines call climbed:\n")
    print("| robot, drive | both climbed | rigid - MuJoCo climb margin, mm | abs, median | rigid > MuJoCo "
          "| front clearance diff, mm | margin is the front's in both / the rear's in MuJoCo |")
    print("|---|---|---|---|---|---|---|")
    for g in groups + [None]:
        rs = [r for r in both if g is None or (r["robot"], r["drive"]) == g]
        if not rs:
            continue
        d = [mm(r["rigid_margin"] - r["mujoco_margin"]) for r in rs]
        fd = [mm(r["rigid_front"] - r["mujoco_front"]) for r in rs]
        front = sum(r["rigid_front"] <= r["rigid_rear"] and r["mujoco_front"] <= r["mujoco_rear"] for r in rs)
        rear = sum(r["mujoco_rear"] < r["mujoco_front"] for r in rs)
        name = "all" if g is None else f"{g[0]}, {g[1]}"
        print(f"| {name} | {len(rs)} | {q(d, '+.2f')} | {statistics.median(abs(x) for x in d):.2f} "
              f"| {sum(x > 0 for x in d)} | {q(fd, '+.2f')} | {front} / {rear} |")
    print("\nFront clearance difference against MuJoCo's deepest front sinkage into the step, designs both "
          "climb whose margin is the front's in both:\n")
    print("| drive | n | sinkage, mm | front clearance diff, mm | correlation |")
    print("|---|---|---|---|---|")
    for drive in sorted({r["drive"] for r in rows}) + [None]:
        rs = [r for r in both if (drive is None or r["drive"] == drive) and r["rigid_front"] <= r["rigid_rear"]
              and r["mujoco_front"] <= r["mujoco_rear"]]
        if len(rs) < 3:
            continue
        x = [mm(r["front_sinkage"]) for r in rs]
        y = [mm(r["rigid_front"] - r["mujoco_front"]) for r in rs]
        mx, my = statistics.fmean(x), statistics.fmean(y)
        sxy = sum((a - mx) * (b - my) for a, b in zip(x, y))
        sxx, syy = sum((a - mx) ** 2 for a in x), sum((b - my) ** 2 for b in y)
        corr = sxy / math.sqrt(sxx * syy) if sxx > 0 and syy > 0 else float("nan")
        print(f"| {drive or 'every drive'} | {len(rs)} | {q(x)} | {q(y, '+.2f')} | {corr:+.2f} |")
    print("\nThe approach, every design whose rigid front wheel lands on the corner (MuJoCo's state at the "
          "rigid landing's time; rigid minus MuJoCo):\n")
    print("| drive | n | MuJoCo's rear axle behind, mm | pitch below, deg | front lift-off later, ms "
          "| front clearance diff, mm |")
    print("|---|---|---|---|---|---|")
    for drive in sorted({r["drive"] for r in rows}):
        rs = [r for r in rows if r["drive"] == drive and "dx_mm" in r]
        print(f"| {drive} | {len(rs)} | {q([r['dx_mm'] for r in rs], '.1f')} | {q([r['dtheta_deg'] for r in rs])} "
              f"| {q([r.get('liftoff_delay_ms') for r in rs], '.1f')} "
              f"| {q([mm(r['rigid_front'] - r['mujoco_front']) for r in rs])} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    border_rows.add_arguments(ap)
    ap.add_argument("--servo-time-constant", type=float,
                    help="drivetrain.servo_time_constant (s) in both engines' scenario")
    args = ap.parse_args()
    if args.from_json:
        with open(args.from_json) as f:
            report(json.load(f))
        return
    if not args.designs:
        sys.exit("give --designs FILE (or --from-json FILE)")
    designs = border_rows.load_designs(args.designs, args.limit)
    mj = border_rows.mujoco_options(args)
    tasks = [(i, row, args.traction, args.servo_time_constant, mj) for i, row in enumerate(designs)]
    with multiprocessing.Pool(args.jobs) as pool:
        rows = pool.map(judge, tasks, chunksize=4)
    report(rows)
    if args.json:
        border_rows.write_json(args.json, rows)


if __name__ == "__main__":
    main()
