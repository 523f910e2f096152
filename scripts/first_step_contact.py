#!/usr/bin/python3
"""Both engines across their first contact with the step: where the rear-drive runs part.

Issue 26 (docs/physics-crosscheck.md, "The rear-drive disagreements, measured"). For each
border design (--drive: one drive only), the rigid run with simulation.corner_landing =
"compliant" and the 5 ms speed servo (`stepsynth.simulate(..., no_mujoco=True)` at --rate
samples/s; more edits with --overrides) and MuJoCo's run of the same scenario
(`stepsynth.crosscheck(..., mujoco_options={"contact_log": 1})`, its contact log of
mujoco/mujoco_run.hpp). The first contact with the step in each engine:

- rigid: the first event that puts a wheel on the step (`front_landing_corner`,
  `rear_landing_face`, ...): its kind;
- MuJoCo: the first step of its contact log with a tyre-step force, and which tyre.

Across it, from the last sample before the contact to `--after` ms after it, in both
engines: the change of the system's linear momentum plus gravity's impulse (so the step's
and the floor's impulse on the robot, N s, horizontal and vertical; scripts/corner_landing.py's
Geometry.momentum), the change of the pitch rate (rad/s), and the rear axle's speed
(m/s) at the end. MuJoCo's log starts at its first contact step, so its "before" is that
step's state (the first 0.1 ms of force already acting). Before it, the approach: MuJoCo's
pitch minus the rigid run's (deg, MuJoCo's 5 ms trajectory interpolated) at the rigid run's
`front_liftoff` and 2 ms before its first step contact, and, for a front wheel landing on the
corner in both, psi at the touch (deg, 0: the centre above the corner; as
scripts/compliant_landing.py). --mujoco-option passes MuJoCo options (e.g. tyre_stiffness, to
see what scales with its tyres). Prints per design and, by the first contact's kind and
whether the climbed-or-not verdicts agree, the medians.

  scripts/first_step_contact.py --designs BENCH.json [--drive rear|all] [--after MS]
                                [--rate HZ] [--overrides K=V,...] [--mujoco-option K=V,...]
                                [--jobs N] [--json OUT]

Uses the Python module (build/python). About 1 s per design on one core.
"""
import argparse
import bisect
import math
import multiprocessing
import os
import statistics
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "build", "python"))
import stepsynth  # noqa: E402
import border_rows  # noqa: E402  (scripts/, beside this file)
from corner_landing import G, Geometry  # noqa: E402

STEP_EVENTS = ("front_landing_corner", "rear_landing_corner", "front_landing_face", "rear_landing_face",
               "front_landing_top", "rear_landing_top", "front_blocked", "rear_blocked")


def judge(task):
    index, row, rate, after_s, overrides, mujoco_options = task
    sc = border_rows.edited(row["scenario"], {"simulation.corner_landing": "compliant",
                                              "drivetrain.servo_time_constant": 0.005, **overrides})
    out = {"index": index, "robot": row["robot"], "drive": row["drive"]}
    try:
        r = stepsynth.simulate(sc, no_mujoco=True, rate=rate)
        c = stepsynth.crosscheck(sc, mujoco_options=dict(mujoco_options, contact_log=1)).json
    except (stepsynth.InputError, stepsynth.Error) as e:
        out["error"] = str(e)
        return out
    g = Geometry(r.scenario)
    weight = (g.M + g.m) * G
    out["rigid_outcome"], out["mujoco_outcome"] = r.outcome, c["mujoco"]["outcome"]
    ev = next((e for e in r.events if e["kind"] in STEP_EVENTS), None)
    tr = r.trajectory
    t = tr["t"]
    if ev is not None:
        k0 = max(bisect.bisect_left(t, ev["t"]) - 1, 1)
        k1 = min(bisect.bisect_left(t, ev["t"] + after_s), len(t) - 2)

        def p(k):
            zd = (tr["z"][k + 1] - tr["z"][k - 1]) / (t[k + 1] - t[k - 1])
            return g.momentum(tr["theta"][k], tr["speed"][k], zd, tr["thetadot"][k], tr["delta"][k], tr["deltadot"][k])

        p0, p1 = p(k0), p(k1)
        px, pz = g.front(tr["x"][k0 + 1], tr["z"][k0 + 1], tr["theta"][k0 + 1])
        out["rigid"] = {"kind": ev["kind"], "t": ev["t"], "jx": p1[0] - p0[0],
                        "psi_deg": math.degrees(math.atan2(g.xs - px, pz - g.H)),
                        "jz": p1[1] - p0[1] + weight * (t[k1] - t[k0]),
                        "dthetadot": tr["thetadot"][k1] - tr["thetadot"][k0], "speed_after": tr["speed"][k1]}
    log = c["mujoco"].get("contact_log") or {}
    lt = log.get("t", [])
    first = next((j for j in range(len(lt)) if any(log[f"{w}_step_{a}"][j] != 0.0 for w in ("front", "rear")
                                                    for a in ("fx", "fz"))), None)
    if first is not None:
        wheel = "front" if log["front_step_fx"][first] != 0.0 or log["front_step_fz"][first] != 0.0 else "rear"
        mt = c["mujoco"]["trajectory"]

        def delta(time):  # the slider's offset from the 5 ms trajectory (the log has its rate only)
            k = min(bisect.bisect_left(mt["t"], time), len(mt["t"]) - 1)
            return mt["delta"][k]

        j1 = min(bisect.bisect_left(lt, lt[first] + after_s), len(lt) - 1)

        def q(j):
            return g.momentum(log["theta"][j], log["xdot"][j], log["zdot"][j], log["thetadot"][j], delta(lt[j]),
                              log["deltadot"][j])

        q0, q1 = q(first), q(j1)
        px, pz = g.front(log["x"][first], log["z"][first], log["theta"][first])
        out["mujoco"] = {"wheel": wheel, "t": lt[first], "jx": q1[0] - q0[0],
                         "psi_deg": math.degrees(math.atan2(g.xs - px, pz - g.H)),
                         "jz": q1[1] - q0[1] + weight * (lt[j1] - lt[first]),
                         "dthetadot": log["thetadot"][j1] - log["thetadot"][first], "speed_after": log["xdot"][j1],
                         "log_covers_ms": 1e3 * (lt[j1] - lt[first])}
    mt = c["mujoco"]["trajectory"]

    def pitch_gap(time):  # MuJoCo's pitch minus the rigid run's, deg
        j = min(max(bisect.bisect_left(mt["t"], time), 1), len(mt["t"]) - 1)
        w = (time - mt["t"][j - 1]) / (mt["t"][j] - mt["t"][j - 1])
        th_mj = mt["theta"][j - 1] + w * (mt["theta"][j] - mt["theta"][j - 1])
        k = min(max(bisect.bisect_left(t, time), 1), len(t) - 1)
        w = (time - t[k - 1]) / (t[k] - t[k - 1])
        th_r = tr["theta"][k - 1] + w * (tr["theta"][k] - tr["theta"][k - 1])
        return math.degrees(th_mj - th_r)

    lift = next((e["t"] for e in r.events if e["kind"] == "front_liftoff"), None)
    out["dtheta_liftoff_deg"] = pitch_gap(lift) if lift is not None else None
    out["dtheta_before_contact_deg"] = pitch_gap(ev["t"] - 0.002) if ev is not None else None
    return out


def median(rows, side, key):
    v = [(r[side] if side else r)[key] for r in rows if (side in r if side else r.get(key) is not None)]
    return f"{statistics.median(v):.3f}" if v else "-"


def report(rows, after_ms):
    ok = [r for r in rows if "error" not in r]
    print(f"{len(ok)} designs ({len(rows) - len(ok)} errors); across {after_ms:g} ms from each engine's first "
          "step contact\n")
    print("| # | robot, drive | rigid first step contact | MuJoCo's tyre | rigid / MuJoCo outcome | J_x N s rigid / MuJoCo "
          "| J_z N s rigid / MuJoCo | d thetadot rad/s rigid / MuJoCo | speed after m/s rigid / MuJoCo "
          "| pitch MuJoCo - rigid deg: at the front's liftoff, 2 ms before the contact | psi at touch deg rigid / MuJoCo |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")

    def f(r, side, key):
        return f"{r[side][key]:.3f}" if side in r else "-"

    def g(r, key):
        return f"{r[key]:.3f}" if r.get(key) is not None else "-"

    def psi(r):
        if r["rigid"]["kind"] != "front_landing_corner" or r["mujoco"]["wheel"] != "front":
            return "-"
        return f"{r['rigid']['psi_deg']:.2f} / {r['mujoco']['psi_deg']:.2f}"

    for r in ok:
        if "rigid" not in r or "mujoco" not in r:
            continue
        print(f"| {r['index']} | {r['robot']}, {r['drive']} | {r['rigid']['kind']} | {r['mujoco']['wheel']} | "
              f"{r['rigid_outcome']} / {r['mujoco_outcome']} | {f(r, 'rigid', 'jx')} / {f(r, 'mujoco', 'jx')} | "
              f"{f(r, 'rigid', 'jz')} / {f(r, 'mujoco', 'jz')} | {f(r, 'rigid', 'dthetadot')} / "
              f"{f(r, 'mujoco', 'dthetadot')} | {f(r, 'rigid', 'speed_after')} / {f(r, 'mujoco', 'speed_after')} | "
              f"{g(r, 'dtheta_liftoff_deg')}, {g(r, 'dtheta_before_contact_deg')} | {psi(r)} |")
    print("\nMedians by the rigid run's first step contact and whether the climbed-or-not verdicts agree:\n")
    print("| first contact | verdicts | n | J_x N s rigid / MuJoCo | J_z N s rigid / MuJoCo "
          "| d thetadot rad/s rigid / MuJoCo | speed after m/s rigid / MuJoCo "
          "| pitch MuJoCo - rigid deg: at the front's liftoff, 2 ms before the contact | psi at touch deg rigid / MuJoCo |")
    print("|---|---|---|---|---|---|---|---|---|")
    both = [r for r in ok if "rigid" in r and "mujoco" in r]
    for kind in sorted({r["rigid"]["kind"] for r in both}):
        for agree in (True, False):
            sel = [r for r in both if r["rigid"]["kind"] == kind and
                   ((r["rigid_outcome"] == "climbed") == (r["mujoco_outcome"] == "climbed")) == agree]
            if not sel:
                continue
            cells = " | ".join(f"{median(sel, 'rigid', k)} / {median(sel, 'mujoco', k)}"
                               for k in ("jx", "jz", "dthetadot", "speed_after"))
            front = [r for r in sel if kind == "front_landing_corner" and r["mujoco"]["wheel"] == "front"]
            psis = f"{median(front, 'rigid', 'psi_deg')} / {median(front, 'mujoco', 'psi_deg')}" if front else "-"
            print(f"| {kind} | {'agree' if agree else 'differ'} | {len(sel)} | {cells} | "
                  f"{median(sel, None, 'dtheta_liftoff_deg')}, {median(sel, None, 'dtheta_before_contact_deg')} | {psis} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--designs", required=True, help="the agreement benchmark's --json file")
    ap.add_argument("--drive", choices=("rear", "all"), help="only this drive")
    ap.add_argument("--after", type=float, default=12.0, help="ms after the first contact (default 12)")
    ap.add_argument("--rate", type=float, default=20000.0)
    ap.add_argument("--overrides", default="", help="more scenario edits, section.key=value,...")
    ap.add_argument("--mujoco-option", default="", help="MuJoCo options, name=value,...")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--json", help="write the rows here")
    args = ap.parse_args()
    designs = border_rows.load_designs(args.designs)
    overrides = border_rows.parse_overrides(args.overrides)
    mujoco_options = border_rows.parse_overrides(args.mujoco_option)
    tasks = [(i, row, args.rate, args.after * 1e-3, overrides, mujoco_options) for i, row in enumerate(designs)
             if args.drive is None or row["drive"] == args.drive]
    if args.jobs > 1:
        with multiprocessing.Pool(args.jobs) as pool:
            rows = pool.map(judge, tasks)
    else:
        rows = [judge(t) for t in tasks]
    if args.json:
        border_rows.write_json(args.json, rows)
    report(rows, args.after)


if __name__ == "__main__":
    main()
