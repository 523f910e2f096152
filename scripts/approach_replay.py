#!/usr/bin/python3
"""The rigid model driven along MuJoCo's approach: MuJoCo's achieved axle acceleration replayed as the profile.

Issue 26 (docs/physics-crosscheck.md, "The climb-margin difference and the approach"). For each
design of an agreement benchmark file whose rigid front wheel lands on the corner: MuJoCo's
run (`stepsynth.crosscheck`), its rear axle's horizontal speed (the 200 Hz trajectory)
differentiated into an acceleration profile up to the rigid landing's time plus --cut ms,
then the scenario's own profile (the rigid run's `accel` column at 1 kHz), and the rigid
model run again on that profile (`robot.traction` as the design has it: the axle's
acceleration is prescribed). If the engines differ only by the drive's achieved motion
(MuJoCo's speed servo lags the profile), the replayed rigid run lands the front where
MuJoCo's does. A measurement, not a model: the replay copies MuJoCo's drive.

  scripts/approach_replay.py --designs BENCH.json [--cut MS] [--jobs N] [--json OUT] [--limit N]

Prints, by drive, the front clearance difference against MuJoCo (the rigid run as it is and
replayed), the outcome agreement of both with MuJoCo and the median |climb margin
difference| where each and MuJoCo climb. Uses the Python module (build/python); about
0.5 s per design.
"""
import argparse
import json
import multiprocessing
import os
import statistics
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "build", "python"))
import stepsynth  # noqa: E402
import border_rows  # noqa: E402  (scripts/, beside this file)


def judge(task):
    i, row, cut_s = task
    sc = json.loads(json.dumps(row["scenario"]))
    r0 = stepsynth.simulate(sc, no_mujoco=True, rate=1000)
    landing = [e for e in r0.events if e["kind"] == "front_landing_corner"]
    if not landing:
        return None
    c = stepsynth.crosscheck(sc).json
    tm, tr = c["mujoco"]["trajectory"], r0.trajectory
    t_cut = landing[0]["t"] + cut_s
    knots = []
    for k in range(len(tm["t"]) - 1):
        mid = 0.5 * (tm["t"][k] + tm["t"][k + 1])
        if mid > t_cut:
            break
        knots.append([mid, (tm["speed"][k + 1] - tm["speed"][k]) / (tm["t"][k + 1] - tm["t"][k])])
    knots[0][0] = 0.0
    last = knots[-1][0]
    knots += [[t, a] for t, a in zip(tr["t"], tr["accel"]) if t > last + 1e-4]
    sc["profile"] = {"knots": knots, "start_speed": tm["speed"][0]}
    r1 = stepsynth.simulate(sc, no_mujoco=True, rate=0).json
    out = {"i": i, "robot": row["robot"], "drive": row["drive"], "replay_outcome": r1["outcome"],
           "replay_front": r1["margins"]["front_clearance"], "replay_margin": r1["margins"]["climb_margin"]}
    for e in ("rigid", "mujoco"):
        out[e + "_outcome"] = c[e]["outcome"]
        out[e + "_front"] = c[e]["margins"]["front_clearance"]
        out[e + "_margin"] = c[e]["margins"]["climb_margin"]
    return out


def med(values, spec="+.2f"):
    return border_rows.median_range(values, spec)


def report(rows):
    climbed = lambda o: o == "climbed"  # noqa: E731
    print("| designs | n | front clearance diff vs MuJoCo, mm: rigid / replayed | climbed-or-not agree: rigid / replayed "
          "| median abs climb margin diff, both climbed, mm: rigid (n) / replayed (n) |")
    print("|---|---|---|---|---|")
    keys = sorted({(r["robot"], r["drive"]) for r in rows})
    for key in [None] + sorted({("", d) for _, d in keys}) + keys:
        rs = [r for r in rows if key is None or (key[0] in ("", r["robot"]) and key[1] == r["drive"])]
        if not rs:
            continue
        name = "all" if key is None else (f"{key[1]}-wheel drive" if not key[0] else f"{key[0]}, {key[1]}")
        f0 = [1e3 * (r["rigid_front"] - r["mujoco_front"]) for r in rs]
        f1 = [1e3 * (r["replay_front"] - r["mujoco_front"]) for r in rs]
        a0 = sum(climbed(r["rigid_outcome"]) == climbed(r["mujoco_outcome"]) for r in rs)
        a1 = sum(climbed(r["replay_outcome"]) == climbed(r["mujoco_outcome"]) for r in rs)
        m0 = [abs(1e3 * (r["rigid_margin"] - r["mujoco_margin"])) for r in rs
              if climbed(r["rigid_outcome"]) and climbed(r["mujoco_outcome"])]
        m1 = [abs(1e3 * (r["replay_margin"] - r["mujoco_margin"])) for r in rs
              if climbed(r["replay_outcome"]) and climbed(r["mujoco_outcome"])]
        fm = lambda v: f"{statistics.median(v):.2f} ({len(v)})" if v else "- (0)"  # noqa: E731
        print(f"| {name} | {len(rs)} | {med(f0)} / {med(f1)} | {a0} / {a1} | {fm(m0)} / {fm(m1)} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--designs", required=True, help="the agreement benchmark's --json file")
    ap.add_argument("--cut", type=float, default=0.0, help="ms after the rigid front landing to replay MuJoCo to")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--limit", type=int, default=0)
    ap.add_argument("--json", help="write every row here")
    args = ap.parse_args()
    designs = border_rows.load_designs(args.designs, args.limit)
    tasks = [(i, row, 1e-3 * args.cut) for i, row in enumerate(designs)]
    with multiprocessing.Pool(args.jobs) as pool:
        rows = [r for r in pool.map(judge, tasks, chunksize=2) if r]
    report(rows)
    if args.json:
        border_rows.write_json(args.json, rows)


if __name__ == "__main__":
    main()
