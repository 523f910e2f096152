#!/usr/bin/python3
"""The rigid model's compliant corner landing, read as scripts/corner_landing.py reads MuJoCo's.

Issue 26 (docs/physics-crosscheck.md, "A compliant corner landing in the rigid model"). For
each border design, the rigid run with simulation.corner_landing = "compliant"
(`stepsynth.simulate(..., no_mujoco=True)` at `--rate` samples/s; more edits with
--overrides): the front wheel's first `front_landing_corner` event and what ended its
tyre's contact (the next front `corner_release`, `landing_top`, `landing_face` or
`blocked` event), its duration, the deepest sinkage (the least front clearance sampled in
between, negated), how long its force acted (the sampled front load, which is the tyre's
force in a compliant contact, above 0), psi at the touch and where the force ended (0: the centre above the corner), the
share of the force's samples with the rear wheel on the ground, and the pitch rate and
speed change `--after` ms after the touch. With --mujoco-json (a scripts/corner_landing.py
--json file of the same designs) MuJoCo's figures for the same designs are printed beside.

  scripts/compliant_landing.py --designs BENCH.json [--overrides K=V,...] [--jobs N]
                               [--mujoco-json LANDING.json] [--limit N]

Uses the Python module (build/python). About 0.2 s per design on one core.
"""
import argparse
import json
import math
import multiprocessing
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "build", "python"))
import stepsynth  # noqa: E402
import border_rows  # noqa: E402  (scripts/, beside this file)
from corner_landing import Geometry  # noqa: E402

ENDS = {"front_corner_release": "left the corner", "front_landing_top": "rolled onto the top",
        "front_landing_face": "dropped to the face", "front_blocked": "dropped to the face, blocked"}


def judge(task):
    index, row, rate, after_s, overrides = task
    sc = border_rows.edited(row["scenario"], {"simulation.corner_landing": "compliant", **overrides})
    out = {"index": index, "robot": row["robot"], "drive": row["drive"]}
    try:
        r = stepsynth.simulate(sc, no_mujoco=True, rate=rate)
    except (stepsynth.InputError, stepsynth.Error) as e:
        out["error"] = str(e)
        return out
    out["outcome"] = r.outcome
    landing = next((e for e in r.events if e["kind"] == "front_landing_corner"), None)
    if landing is None:
        return out
    end = next((e for e in r.events if e["t"] > landing["t"] and e["kind"] in ENDS), None)
    g = Geometry(r.scenario)
    tr = r.trajectory
    t = tr["t"]
    t_end = end["t"] if end else t[-1]
    inside = [i for i in range(len(t)) if landing["t"] <= t[i] <= t_end]

    def psi(i):
        px, pz = g.front(tr["x"][i], tr["z"][i], tr["theta"][i])
        return math.degrees(math.atan2(g.xs - px, pz - g.H))

    def ground(phase):  # the rear wheel on the ground
        return phase.startswith(("REAR_PIVOT", "BOTH_DOWN", "STRADDLE", "REAR_GROUND"))

    k0 = inside[0] if inside else None
    # MuJoCo's episode is read while its force is not 0 (corner_landing.py): so are these.
    pressed = [i for i in inside if tr["front_load"][i] > 0.0] or inside[:1]
    k = next((i for i in range(len(t)) if t[i] >= landing["t"] + after_s), len(t) - 1)
    out.update({"t": landing["t"], "to": landing["to"], "end": ENDS[end["kind"]] if end else "not ended",
                "duration_ms": 1e3 * (t_end - landing["t"]),
                # the force's own duration, as MuJoCo's episode is read (its force not 0): the
                # tyre's load sampled (the rigid sample's front load is the tyre's force)
                "force_ms": 1e3 * (t[pressed[-1]] - landing["t"]) if inside else None,
                "sinkage_mm": -1e3 * min(tr["front_clearance"][i] for i in inside) if inside else None,
                "psi_deg": psi(k0) if inside else None, "psi_end_deg": psi(pressed[-1]) if inside else None,
                "rear_on_ground_share": sum(ground(tr["phase"][i]) for i in pressed) / len(pressed) if inside else None,
                "thetadot_at_after": tr["thetadot"][k],
                "speed_change_at_after": tr["speed"][k] - tr["speed"][k0] if inside else None})
    return out


def report(rows, mujoco):
    med = border_rows.median_range
    for drive in (None, "all", "rear"):
        sel = [r for r in rows if "t" in r and (drive is None or r["drive"] == drive)]
        mj = [mujoco[r["index"]] for r in sel if r["index"] in mujoco and "duration_ms" in mujoco[r["index"]]]
        print(f"\n{'every drive' if drive is None else drive + '-wheel drive' if drive == 'all' else 'rear drive'}: "
              f"{len(sel)} compliant front landings on the corner (MuJoCo's contact on {len(mj)} of them)")
        ends = {}
        for r in sel:
            ends[r["end"]] = ends.get(r["end"], 0) + 1
        print("  ended: " + ", ".join(f"{k} {v}" for k, v in sorted(ends.items(), key=lambda kv: -kv[1])))
        for label, key, mkey in (("contact duration, ms (rigid: until the gap is back to 0)", "duration_ms",
                                  "duration_ms"),
                                 ("the force's duration, ms (both: until it is 0)", "force_ms", "duration_ms"),
                                 ("deepest sinkage, mm", "sinkage_mm", "penetration_max_mm"),
                                 ("psi at the touch, deg", "psi_deg", "psi_deg"),
                                 ("psi where it ended, deg", "psi_end_deg", "psi_end_deg"),
                                 ("share of the contact with the rear on the ground", "rear_on_ground_share",
                                  "rear_on_floor_share"),
                                 ("pitch rate after, rad/s", "thetadot_at_after", "thetadot_at_after")):
            line = f"  {label}: rigid {med([r[key] for r in sel])}"
            if mj:
                line += f" / MuJoCo {med([m.get(mkey) for m in mj])}"
            print(line)
        speed = [r["speed_change_at_after"] for r in sel]
        line = f"  speed change after, m/s: rigid {med(speed)}"
        if mj:
            line += " / MuJoCo " + med([m["speed_at_after"] - m["speed_before"] for m in mj
                                        if m.get("speed_at_after") is not None])
        print(line)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--designs", required=True, help="the agreement benchmark's --json file")
    ap.add_argument("--overrides", default="", help="SECTION.KEY=VALUE,... more scenario edits")
    ap.add_argument("--mujoco-json", help="scripts/corner_landing.py --json rows of the same designs")
    ap.add_argument("--rate", type=float, default=5000.0, help="rigid trajectory samples per second")
    ap.add_argument("--after", type=float, default=20.0, help="ms after the first touch")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--limit", type=int, default=0)
    args = ap.parse_args()
    designs = border_rows.load_designs(args.designs, args.limit)
    overrides = border_rows.parse_overrides(args.overrides)
    tasks = [(i, row, args.rate, args.after * 1e-3, overrides) for i, row in enumerate(designs)]
    with multiprocessing.Pool(args.jobs) as pool:
        rows = list(pool.imap(judge, tasks, chunksize=4))
    errors = [r for r in rows if "error" in r]
    if errors:
        print(f"{len(errors)} designs failed: {errors[0]['error']}")
    mujoco = {}
    if args.mujoco_json:
        with open(args.mujoco_json) as f:
            mujoco = {r["index"]: r["mujoco"] for r in json.load(f)["rows"] if "mujoco" in r}
    print(f"overrides: simulation.corner_landing=compliant {args.overrides}")
    report(rows, mujoco)


if __name__ == "__main__":
    main()
