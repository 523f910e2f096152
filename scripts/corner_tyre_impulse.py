#!/usr/bin/python3
"""The corner's impulse on the front tyre, normal and tangential: the rigid compliant landing against MuJoCo.

Issue 26 (docs/physics-crosscheck.md, "The all-wheel-drive corner landing with the servo").
For each border design with the driven front wheel landing on the corner (all-wheel drive),
the rigid run with simulation.corner_landing = "compliant" and the 5 ms speed servo
(`stepsynth.simulate(..., no_mujoco=True)` at `--rate` samples/s) from its first
`front_landing_corner` event while the phase carries the front tyre: the normal impulse,
the integral of the sampled front load (the tyre's force in a compliant contact), and the
tangential one, the integral of the tyre's friction evaluated on the samples by the law
named by --law:

- `servo` (the model's law since 2026-12-25, 13:45 UTC): the front axle's own servo force,
  clamp(g (v_ref - v_t), -mu N, mu N), g = (M + m) / (2 tau), v_ref the start speed plus
  the profile's velocity change (no brake in these designs), v_t the front centre's speed
  along the corner's tangent;
- `rims` (the model's law before it; use it with a build from before, e.g. main at bd47179):
  -mu N tanh((v_t - v_rear) / 0.01) while the rear wheel is on the ground (the rims at the
  ground wheel's speed), 0 once it has left.

The rate is the integration's (20 kHz: a 5 ms contact in 100 samples). MuJoCo's impulses
are a scripts/corner_landing.py --json file's (`impulse_n`, `impulse_t`: the same designs,
its contact log). Prints median [10 %, 90 %] of each and of their ratio.

  scripts/corner_tyre_impulse.py --designs BENCH.json --mujoco-json LANDING.json
                                 [--law servo|rims] [--rate HZ] [--limit N]

Uses the Python module (build/python). About 0.5 s per design on one core.
"""
import argparse
import json
import math
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "build", "python"))
import stepsynth  # noqa: E402
import border_rows  # noqa: E402  (scripts/, beside this file)
from corner_landing import Geometry  # noqa: E402

TAU = 0.005


def rigid_impulses(sc, law, rate):
    sc = border_rows.edited(sc, {"simulation.corner_landing": "compliant", "drivetrain.servo_time_constant": TAU})
    r = stepsynth.simulate(sc, no_mujoco=True, rate=rate).json
    ev = [e for e in r["events"] if e.get("kind") == "front_landing_corner"]
    if not ev:
        return None
    g, tr = Geometry(r["scenario"]), r["trajectory"]
    T = tr["t"]
    ro = r["scenario"]["robot"]
    mu = ro["tire_friction"]
    gain = (ro["mass"] + r["scenario"]["slider"]["mass"]) / (2 * TAU)
    v_ref = [r["scenario"]["profile"]["start_speed"]]
    for k in range(1, len(T)):
        v_ref.append(v_ref[-1] + 0.5 * (tr["accel"][k] + tr["accel"][k - 1]) * (T[k] - T[k - 1]))
    k = next(k for k in range(len(T)) if T[k] >= ev[0]["t"])
    jn = jt = 0.0
    while 0 < k < len(T) - 1 and "FRONT_TYRE_ON_CORNER" in tr["phase"][k]:
        N = tr["front_load"][k]
        if N > 0.0:
            th, xd, thd = tr["theta"][k], tr["speed"][k], tr["thetadot"][k]
            zd = (tr["z"][k + 1] - tr["z"][k - 1]) / (T[k + 1] - T[k - 1])
            n, t = g.frame(*g.front(tr["x"][k], tr["z"][k], th))
            vf = g.front_velocity(th, xd, zd, thd)
            vt = vf[0] * t[0] + vf[1] * t[1]
            if law == "servo":
                ft = max(-mu * N, min(mu * N, gain * (v_ref[k] - vt)))
            else:  # the rear pivot's X speed is the rear axle's
                ft = -mu * N * math.tanh((vt - xd) / 0.01) if tr["phase"][k].startswith("REAR_") else 0.0
            dt = T[k + 1] - T[k]
            jn += N * dt
            jt += ft * dt
        k += 1
    return jn, jt


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--designs", required=True, help="the agreement benchmark's --json file")
    ap.add_argument("--mujoco-json", required=True, help="scripts/corner_landing.py --json rows of the same designs")
    ap.add_argument("--law", choices=("servo", "rims"), default="servo")
    ap.add_argument("--rate", type=float, default=20000.0)
    ap.add_argument("--limit", type=int, default=0)
    args = ap.parse_args()
    designs = border_rows.load_designs(args.designs, args.limit)
    with open(args.mujoco_json) as f:
        mujoco = {row["index"]: row.get("mujoco", {}) for row in json.load(f)["rows"]}
    rows = []
    for i, d in enumerate(designs):
        mj = mujoco.get(i, {})
        if d["drive"] != "all" or "impulse_t" not in mj:
            continue
        rig = rigid_impulses(d["scenario"], args.law, args.rate)
        if rig is not None:
            rows.append((rig[0], rig[1], mj["impulse_n"], mj["impulse_t"]))
    print(f"all-wheel drive, rigid law {args.law}: {len(rows)} front landings on the corner in both engines")
    m = border_rows.median_range
    print(f"  normal impulse, N s: rigid {m([r[0] for r in rows], '.3f')} / MuJoCo {m([r[2] for r in rows], '.3f')}")
    print(f"  tangential impulse, N s: rigid {m([r[1] for r in rows], '.3f')} / MuJoCo {m([r[3] for r in rows], '.3f')}")
    print(f"  tangential / normal: rigid {m([r[1] / r[0] for r in rows if r[0] > 0], '.3f')} / "
          f"MuJoCo {m([r[3] / r[2] for r in rows if r[2] > 0], '.3f')}")


if __name__ == "__main__":
    main()
