#!/usr/bin/python3
"""Rigid outcomes under robot.traction = "rolling" and "slip" against MuJoCo's, design by design.

For each design it runs `stepsynth crosscheck` on the design with `traction = "rolling"`
(the rigid model's default drive, and MuJoCo's run, which does not read robot.traction)
and `stepsynth simulate` on the same design with `traction = "slip"`, then counts how
often each rigid drive gives MuJoCo's outcome (exactly, and as climbed / not climbed).
The designs (docs/physics-crosscheck.md, "Which drive agrees with MuJoCo"):

  examples    every examples/*.toml
  band        the seven designs of the first climbing design's band (docs/climbing-search.md,
              "The first search", step 2; gap 0.3855 m)
  corner      the corner-clipping climber at T_b = 0.19 and 0.20 s (docs/physics-crosscheck.md)
  grid        step 4 of docs/climbing-search.md: gap 0.375-0.395 m (9) x braking 0.19-0.225 s (15),
              third level 5 m/s^2 for 0.2 s (135 designs)

  scripts/traction_agreement.py --cli build/stepsynth [--sets examples,band,corner,grid] [--rows]

Scratch files go to --work (default /tmp/traction-agreement). About 1 s per design.
"""
import argparse
import glob
import json
import os
import re
import subprocess
import sys

ACCEL = 6.864655   # 0.7 g, the climbing designs' first level, m/s^2
ACCEL_TIME = 0.274  # s


def knots(brake_time, third, third_time, ramp=0.001):
    """The four-level profile of docs/climbing-search.md (1 ms ramps)."""
    t1 = ACCEL_TIME
    t2 = t1 + ramp + brake_time
    t3 = t2 + ramp + third_time
    pts = [(0.0, ACCEL), (t1, ACCEL), (t1 + ramp, -ACCEL), (t2, -ACCEL), (t2 + ramp, third), (t3, third),
           (t3 + ramp, 0.0)]
    return "[" + ", ".join(f"[{t:.6f}, {a:.6f}]" for t, a in pts) + "]"


def climbing_variant(base_text, gap_m, brake_time, third, third_time):
    text = re.sub(r'(?m)^gap = .*$', f'gap = "{gap_m:.5f} m"', base_text)
    return re.sub(r'(?ms)^knots = \[.*?\]\]\s*$', f'knots = {knots(brake_time, third, third_time)}\n', text)


def with_traction(text, traction):
    """The scenario text with robot.traction set (any existing setting replaced)."""
    head, sep, rest = text.partition("[robot]\n")
    if not sep:
        raise ValueError("no [robot] table")
    body, nxt, tail = rest.partition("\n[")
    body = re.sub(r'(?m)^traction\s*=.*$\n?', "", body)
    return head + sep + f'traction = "{traction}"\n' + body + nxt + tail


def designs(sets, root):
    out = []
    if "examples" in sets:
        for path in sorted(glob.glob(os.path.join(root, "examples", "*.toml"))):
            with open(path) as f:
                out.append(("examples", os.path.basename(path)[:-5], f.read()))
    with open(os.path.join(root, "examples", "climbing.toml")) as f:
        climbing = f.read()
    if "band" in sets:
        for tb, a3, t3 in [(0.2075, 5.8, 0.5), (0.23, 5.8, 0.5), (0.25, 5.8, 0.5), (0.23, 4.5, 0.5),
                           (0.23, 6.2, 0.5), (0.23, 5.8, 0.4), (0.23, 5.8, 0.6)]:
            out.append(("band", f"T_b {tb} a_3 {a3} T_3 {t3}", climbing_variant(climbing, 0.3855, tb, a3, t3)))
    if "corner" in sets:
        for tb in (0.19, 0.20):
            out.append(("corner", f"T_b {tb}", climbing_variant(climbing, 0.3825, tb, 5.0, 0.2)))
    if "grid" in sets:
        for i in range(9):
            gap = 0.375 + 0.0025 * i
            for j in range(15):
                tb = 0.19 + 0.0025 * j
                out.append(("grid", f"gap {gap:.4f} T_b {tb:.4f}", climbing_variant(climbing, gap, tb, 5.0, 0.2)))
    return out


def run_json(cmd, out):
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)}: exit {proc.returncode}: {proc.stderr.strip()}")
    with open(out) as f:
        return json.load(f)


def measure(cli, work, index, text):
    rolling = os.path.join(work, f"d{index:04d}_rolling.toml")
    slip = os.path.join(work, f"d{index:04d}_slip.toml")
    with open(rolling, "w") as f:
        f.write(with_traction(text, "rolling"))
    with open(slip, "w") as f:
        f.write(with_traction(text, "slip"))
    c = run_json([cli, "crosscheck", rolling, "--json", rolling[:-5] + ".json"], rolling[:-5] + ".json")
    s = run_json([cli, "simulate", slip, "--json", slip[:-5] + ".json", "--rate", "0"], slip[:-5] + ".json")
    return c["rigid"]["outcome"], s["outcome"], c["mujoco"]["outcome"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cli", default="build/stepsynth")
    ap.add_argument("--root", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    ap.add_argument("--sets", default="examples,band,corner,grid")
    ap.add_argument("--work", default="/tmp/traction-agreement")
    ap.add_argument("--rows", action="store_true", help="print one line per design")
    args = ap.parse_args()
    os.makedirs(args.work, exist_ok=True)
    sets = args.sets.split(",")
    counts = {}
    for i, (group, name, text) in enumerate(designs(sets, args.root)):
        rolling, slip, mj = measure(args.cli, args.work, i, text)
        if args.rows:
            print(f"{group:8s} {name:32s} rolling {rolling:16s} slip {slip:16s} MuJoCo {mj}", flush=True)
        c = counts.setdefault(group, {"n": 0, "roll_same": 0, "slip_same": 0, "roll_verdict": 0, "slip_verdict": 0,
                                      "roll_false_climb": 0, "slip_false_climb": 0, "roll_missed": 0,
                                      "slip_missed": 0, "mujoco_climbed": 0})
        c["n"] += 1
        c["mujoco_climbed"] += mj == "climbed"
        for key, rigid in (("roll", rolling), ("slip", slip)):
            c[key + "_same"] += rigid == mj
            c[key + "_verdict"] += (rigid == "climbed") == (mj == "climbed")
            c[key + "_false_climb"] += rigid == "climbed" and mj != "climbed"
            c[key + "_missed"] += rigid != "climbed" and mj == "climbed"
    total = {k: sum(c[k] for c in counts.values()) for k in next(iter(counts.values()))} if counts else {}
    print("| designs | n | MuJoCo climbed | same outcome: rolling / slip | same climbed verdict: rolling / slip "
          "| rigid climbed, MuJoCo not: rolling / slip | MuJoCo climbed, rigid not: rolling / slip |")
    print("|---|---|---|---|---|---|---|")
    for group, c in list(counts.items()) + [("all", total)]:
        print(f"| {group} | {c['n']} | {c['mujoco_climbed']} | {c['roll_same']} / {c['slip_same']} | "
              f"{c['roll_verdict']} / {c['slip_verdict']} | {c['roll_false_climb']} / {c['slip_false_climb']} | "
              f"{c['roll_missed']} / {c['slip_missed']} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
