#!/usr/bin/python3
"""The front wheel's landing on the step's corner: the rigid model's impact against MuJoCo's soft contact.

Issue 26 (docs/physics-crosscheck.md, "The front wheel's landing on the corner"). For each
design, both engines' first landing of the front wheel on the corner (its centre above the
corner's height and before the riser line):

- rigid (`stepsynth.simulate(..., no_mujoco=True)` at `--rate` samples/s): the first
  `front_landing_corner` event, the phase it goes to, the state just before it (the last
  sample before the event) and right after it (the event's own sample), and the contacts'
  net impulse, the change of the system's linear momentum (an instant: gravity adds
  nothing), split along the corner's normal n = (P - C) / |P - C| (P the wheel centre, C
  the corner) and tangent t = (n_z, -n_x) (forward over the corner);
- MuJoCo (`stepsynth.crosscheck(..., mujoco_options={"contact_log": 1})`, the contact log
  of mujoco/mujoco_run.hpp): the first contact episode of the front tyre with the step
  box while its centre is before the riser line: from the first step of contact until
  contact has been lost for 3 ms (the reader's lift-off hold), the front rolls past the
  riser line onto the top, or its centre drops below the corner's height (the face). Its
  duration, how it ended, the corner's impulse on the front tyre (integral of the force,
  along n and t), the rear tyre's share of the episode on the floor, and the state at its
  end and at `--after` ms after the first touch, with the rigid run's state at the same
  time after its own landing.

Velocities: `speed` the rear axle's horizontal speed (m/s), `thetadot` the pitch rate
(rad/s), `vn` the front centre's velocity along the corner's normal at the first touch
(m/s, < 0 approaching).

  scripts/corner_landing.py --designs BENCH.json [--traction rolling|slip] [--jobs N]
                            [--json OUT] [--limit N] [--after MS] [--overrides K=V,...]
  scripts/corner_landing.py --from-json OUT

Uses the Python module (build/python). About 1-2 s per design on one core.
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

G = 9.80665
HOLD_S = 0.003  # contact lost this long ends an episode (mujoco_run.hpp's liftoff_hold_s)


class Geometry:
    """The robot's numbers (SI) from a run's echoed scenario."""

    def __init__(self, sc):
        ro, sl, st = sc["robot"], sc["slider"], sc["step"]
        self.L, self.r = ro["wheelbase"], ro["wheel_radius"]
        self.M, self.m = ro["mass"], sl["mass"]
        self.ax, self.ay = ro["cog"]
        self.bx0, self.by = sl["rest"], sl["height"]
        self.H = st["height"]
        self.xs = self.L + self.r + st["gap"]
        self.locked = sl["locked"]

    def front(self, x, z, th):
        return x + self.L * math.cos(th), z + self.L * math.sin(th)

    def front_velocity(self, th, xd, zd, thd):
        return xd - self.L * math.sin(th) * thd, zd + self.L * math.cos(th) * thd

    def frame(self, px, pz):
        dx, dz = px - self.xs, pz - self.H
        d = math.hypot(dx, dz)
        n = (dx / d, dz / d)
        return n, (n[1], -n[0])

    def momentum(self, th, xd, zd, thd, delta, deltad):
        """The system's linear momentum (base at its COG, slider on its rail)."""
        c, s = math.cos(th), math.sin(th)

        def point_velocity(px, py):
            return xd - thd * (px * s + py * c), zd + thd * (px * c - py * s)

        vb = point_velocity(self.ax, self.ay)
        vs = point_velocity(self.bx0 - delta, self.by)
        if not self.locked:
            vs = (vs[0] - deltad * c, vs[1] - deltad * s)
        return self.M * vb[0] + self.m * vs[0], self.M * vb[1] + self.m * vs[1]


def rigid_landing(sc, rate, after_s):
    r = stepsynth.simulate(sc, no_mujoco=True, rate=rate)
    g = Geometry(r.scenario)
    out = {"outcome": r.outcome}
    ev = [e for e in r.events if e["kind"] == "front_landing_corner"]
    if not ev:
        return out, g
    e = ev[0]
    tr = r.trajectory
    t = tr["t"]
    # the event's own sample (after the reset) and the last one before it
    post = next(i for i in range(len(t)) if t[i] >= e["t"] and tr["phase"][i] == e["to"])
    pre = max(i for i in range(post) if t[i] < e["t"])

    def state(i):
        return (tr["theta"][i], tr["speed"][i], tr["thetadot"][i], tr["delta"][i], tr["deltadot"][i])

    def zdot(i):  # the rear axle's vertical speed from the neighbouring samples
        j = i + 1 if i + 1 < len(t) and t[i + 1] > t[i] else i - 1
        return (tr["z"][j] - tr["z"][i]) / (t[j] - t[i])

    th0, xd0, thd0, d0, dd0 = state(pre)
    th1, xd1, thd1, d1, dd1 = state(post)
    zd0 = zdot(pre - 1) if pre > 0 else 0.0
    zd1 = zdot(post)
    px, pz = g.front(tr["x"][post], tr["z"][post], th1)
    n, tg = g.frame(px, pz)
    vf = g.front_velocity(th0, xd0, zd0, thd0)
    p0 = g.momentum(th0, xd0, zd0, thd0, d0, dd0)
    p1 = g.momentum(th1, xd1, zd1, thd1, d1, dd1)
    dp = (p1[0] - p0[0], p1[1] - p0[1])
    vf1 = g.front_velocity(th1, xd1, zd1, thd1)
    k = next((i for i in range(post, len(t)) if t[i] >= e["t"] + after_s), len(t) - 1)
    out.update({"t": e["t"], "from": e["from"], "to": e["to"], "energy_loss": e["energy_loss"],
                "next": [x["kind"] + " -> " + x["to"] for x in r.events if x["t"] > e["t"]][:3],
                "psi_deg": math.degrees(math.atan2(g.xs - px, pz - g.H)),
                "vn": vf[0] * n[0] + vf[1] * n[1], "vt": vf[0] * tg[0] + vf[1] * tg[1],
                "vn_after": vf1[0] * n[0] + vf1[1] * n[1], "vt_after": vf1[0] * tg[0] + vf1[1] * tg[1],
                "thetadot_before": thd0, "speed_before": xd0, "thetadot_after": thd1, "speed_after": xd1,
                "impulse_n": dp[0] * n[0] + dp[1] * n[1], "impulse_t": dp[0] * tg[0] + dp[1] * tg[1],
                "thetadot_at_after": tr["thetadot"][k], "speed_at_after": tr["speed"][k],
                "phase_at_after": tr["phase"][k]})
    return out, g


def mujoco_landing(sc, g, after_s, mujoco_options):
    c = stepsynth.crosscheck(sc, mujoco_options=dict(mujoco_options, contact_log=1)).json
    out = {"outcome": c["mujoco"]["outcome"], "rigid_outcome_crosscheck": c["rigid"]["outcome"]}
    log = c["mujoco"]["contact_log"]
    t = log["t"]
    rows = []
    for i in range(len(t)):
        px, pz = g.front(log["x"][i], log["z"][i], log["theta"][i])
        f = (log["front_step_fx"][i], log["front_step_fz"][i])
        rows.append((px, pz, f))
    first = next((i for i, (px, pz, f) in enumerate(rows)
                  if (f[0] != 0.0 or f[1] != 0.0) and px < g.xs and pz > g.H), None)
    if first is None:
        return out
    weight = (g.M + g.m) * G
    jn = jt = 0.0
    end, how = None, "still on the corner at the log's end"
    last_touch = first
    rear_on = steps = 0
    fn_peak = 0.0
    n0, t0 = g.frame(rows[first][0], rows[first][1])
    for i in range(first, len(t)):
        px, pz, f = rows[i]
        touching = f[0] != 0.0 or f[1] != 0.0
        if i > first and t[i] - t[i - 1] > 2e-4:  # a gap in the log: nothing touched for > the tail
            end, how = last_touch, "left the corner"
            break
        if touching:
            if px >= g.xs:
                end, how = i, "rolled onto the top"
                break
            if pz < g.H:
                end, how = i, "dropped to the face"
                break
            n, tg = g.frame(px, pz)
            dt = t[i] - t[i - 1] if i > first else t[i + 1] - t[i]
            fn = f[0] * n[0] + f[1] * n[1]
            jn += fn * dt
            jt += (f[0] * tg[0] + f[1] * tg[1]) * dt
            fn_peak = max(fn_peak, fn)
            steps += 1
            rear_on += log["rear_floor_n"][i] > 0.01 * weight
            last_touch = i
        elif t[i] - t[last_touch] >= HOLD_S:
            end, how = last_touch, "left the corner"
            break
    if end is None:
        end = last_touch
    th, xd, zd, thd = (log[k][first] for k in ("theta", "xdot", "zdot", "thetadot"))
    vf = g.front_velocity(th, xd, zd, thd)
    # the normal velocity where the contact force ended, along the normal there
    n1, t1 = g.frame(rows[end][0], rows[end][1])
    vf1 = g.front_velocity(*(log[k][end] for k in ("theta", "xdot", "zdot", "thetadot")))
    pen_max = max(log["front_step_penetration"][first:end + 1])
    k = next((i for i in range(first, len(t)) if t[i] >= t[first] + after_s), None)
    out.update({"t": t[first], "duration_ms": 1e3 * (t[end] - t[first]), "end": how,
                "psi_deg": math.degrees(math.atan2(g.xs - rows[first][0], rows[first][1] - g.H)),
                "vn": vf[0] * n0[0] + vf[1] * n0[1], "vt": vf[0] * t0[0] + vf[1] * t0[1],
                "vn_after": vf1[0] * n1[0] + vf1[1] * n1[1], "vt_after": vf1[0] * t1[0] + vf1[1] * t1[1],
                "psi_end_deg": math.degrees(math.atan2(g.xs - rows[end][0], rows[end][1] - g.H)),
                "penetration_max_mm": 1e3 * pen_max, "impulse_n": jn, "impulse_t": jt, "peak_normal_force": fn_peak,
                "rear_on_floor_share": rear_on / steps if steps else None,
                "thetadot_before": thd, "speed_before": xd,
                "thetadot_end": log["thetadot"][end], "speed_end": log["xdot"][end],
                "thetadot_at_after": log["thetadot"][k] if k is not None else None,
                "speed_at_after": log["xdot"][k] if k is not None else None})
    return out


def judge(task):
    index, row, rate, after_s, overrides, mujoco_options = task
    sc = json.loads(json.dumps(row["scenario"]))
    for key, value in overrides.items():
        section, name = key.split(".", 1)
        sc.setdefault(section, {})[name] = value
    try:
        rigid, g = rigid_landing(sc, rate, after_s)
        mj = mujoco_landing(sc, g, after_s, mujoco_options)
    except (stepsynth.InputError, stepsynth.Error) as e:
        return {"index": index, "error": str(e)}
    return {"index": index, "robot": row["robot"], "drive": row["drive"], "rigid": rigid, "mujoco": mj}


def climbed(o):
    return o == "climbed"


def pct(values, q):
    v = sorted(x for x in values if x is not None)
    if not v:
        return None
    i = (len(v) - 1) * q
    lo, hi = math.floor(i), math.ceil(i)
    return v[lo] + (v[hi] - v[lo]) * (i - lo)


def dist(values, spec=".2f"):
    v = [x for x in values if x is not None]
    if not v:
        return "-"
    return f"{format(pct(v, 0.5), spec)} [{format(pct(v, 0.1), spec)}, {format(pct(v, 0.9), spec)}]"


def report(rows, after_ms):
    ok = [r for r in rows if "error" not in r]
    print(f"{len(ok)} designs ({len(rows) - len(ok)} errors)")
    both = [r for r in ok if "t" in r["rigid"] and "t" in r["mujoco"]]
    print(f"front lands on the corner: rigid {sum('t' in r['rigid'] for r in ok)}, MuJoCo "
          f"{sum('t' in r['mujoco'] for r in ok)}, both {len(both)}")

    def cls(r):
        a, b = climbed(r["rigid"]["outcome"]), climbed(r["mujoco"]["outcome"])
        return {(True, True): "both climb", (True, False): "rigid only", (False, True): "MuJoCo only",
                (False, False): "neither"}[(a, b)]

    groups = [("all", both)]
    for drive in ("all", "rear"):
        groups.append((f"{drive}-wheel drive", [r for r in both if r["drive"] == drive]))
    for c in ("both climb", "rigid only", "MuJoCo only", "neither"):
        groups.append((c, [r for r in both if cls(r) == c]))
        for drive in ("all", "rear"):
            groups.append((f"{c}, {drive} drive", [r for r in both if cls(r) == c and r["drive"] == drive]))
    print("\nMedian [10 %, 90 %] over the designs whose front wheel lands on the corner in both engines. "
          "Restitution e = -(normal velocity after) / (normal velocity at the touch): the rigid model's right "
          "after its impact, MuJoCo's where the corner's force ended.\n")
    print("| designs | n | psi at touch deg rigid / MuJoCo | vn at touch m/s rigid / MuJoCo | MuJoCo contact ms "
          "| MuJoCo: left / onto top / to face | MuJoCo psi where it ended deg | MuJoCo deepest sinkage mm "
          "| e rigid / MuJoCo | rear on floor during it (share of MuJoCo steps) |")
    print("|---|---|---|---|---|---|---|---|---|---|")

    def e_of(x):
        return -x["vn_after"] / x["vn"] if x.get("vn") else None

    for name, g in groups:
        if not g:
            continue
        R = [r["rigid"] for r in g]
        J = [r["mujoco"] for r in g]
        ends = [j["end"] for j in J]
        print(f"| {name} | {len(g)} | {dist([x['psi_deg'] for x in R], '.1f')} / {dist([x['psi_deg'] for x in J], '.1f')} "
              f"| {dist([x['vn'] for x in R])} / {dist([x['vn'] for x in J])} "
              f"| {dist([x['duration_ms'] for x in J], '.1f')} "
              f"| {ends.count('left the corner')} / {ends.count('rolled onto the top')} / {ends.count('dropped to the face')} "
              f"| {dist([x['psi_end_deg'] for x in J], '.1f')} | {dist([x['penetration_max_mm'] for x in J])} "
              f"| {dist([e_of(x) for x in R])} / {dist([e_of(x) for x in J])} "
              f"| {dist([x['rear_on_floor_share'] for x in J])} |")
    print("\n| designs | n | normal impulse N s rigid (net, all contacts) / MuJoCo (corner) "
          "| tangential / normal impulse rigid / MuJoCo | thetadot before -> after rigid rad/s "
          f"| thetadot before -> at the end MuJoCo | thetadot {after_ms:.0f} ms after touch rigid / MuJoCo "
          f"| speed change {after_ms:.0f} ms after touch m/s rigid / MuJoCo |")
    print("|---|---|---|---|---|---|---|---|")
    for name, g in groups:
        if not g:
            continue
        R = [r["rigid"] for r in g]
        J = [r["mujoco"] for r in g]
        print(f"| {name} | {len(g)} | {dist([x['impulse_n'] for x in R], '.3f')} / {dist([x['impulse_n'] for x in J], '.3f')} "
              f"| {dist([x['impulse_t'] / x['impulse_n'] for x in R], '.3f')} / "
              f"{dist([x['impulse_t'] / x['impulse_n'] for x in J], '.3f')} "
              f"| {dist([x['thetadot_before'] for x in R])} -> {dist([x['thetadot_after'] for x in R])} "
              f"| {dist([x['thetadot_before'] for x in J])} -> {dist([x['thetadot_end'] for x in J])} "
              f"| {dist([x['thetadot_at_after'] for x in R])} / {dist([x['thetadot_at_after'] for x in J])} "
              f"| {dist([x['speed_at_after'] - x['speed_before'] for x in R])} / "
              f"{dist([x['speed_at_after'] - x['speed_before'] if x['speed_at_after'] is not None else None for x in J])} |")
    print("\nrigid phase right after the landing (designs whose front lands on the corner in the rigid run):")
    tos = {}
    for r in ok:
        if "t" in r["rigid"]:
            tos[r["rigid"]["to"]] = tos.get(r["rigid"]["to"], 0) + 1
    print("  " + ", ".join(f"{k} {v}" for k, v in sorted(tos.items(), key=lambda kv: -kv[1])))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    border_rows.add_arguments(ap)
    ap.add_argument("--overrides", default="", help="SECTION.KEY=VALUE,... scenario edits (strings as given)")
    ap.add_argument("--rate", type=float, default=5000.0, help="rigid trajectory samples per second")
    ap.add_argument("--after", type=float, default=20.0, help="ms after the first touch to compare states")
    args = ap.parse_args()
    if args.from_json:
        with open(args.from_json) as f:
            saved = json.load(f)
        report(saved["rows"], saved["after_ms"])
        return
    if not args.designs:
        sys.exit("give --designs FILE (or --from-json FILE)")
    designs = border_rows.load_designs(args.designs, args.limit)
    overrides = {}
    if args.traction:
        overrides["robot.traction"] = args.traction
    border_rows.parse_overrides(args.overrides, overrides)
    mj = border_rows.mujoco_options(args)
    tasks = [(i, row, args.rate, args.after * 1e-3, overrides, mj) for i, row in enumerate(designs)]
    rows = []
    with multiprocessing.Pool(args.jobs) as pool:
        for i, r in enumerate(pool.imap(judge, tasks, chunksize=2), 1):
            rows.append(r)
            if i % 20 == 0 or i == len(tasks):
                print(f"{i} of {len(tasks)} designs", file=sys.stderr)
    rows.sort(key=lambda r: r["index"])
    report(rows, args.after)
    if args.json:
        border_rows.write_json(args.json, {"after_ms": args.after, "overrides": overrides, "mujoco_options": mj,
                                           "rows": rows})


if __name__ == "__main__":
    main()
