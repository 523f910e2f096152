#!/usr/bin/python3
"""Grid search for a design that climbs the thesis's step and comes to rest on the top.

Varies the start gap and the braking time (optionally the third level and its duration) of a
base scenario's four-level profile (accelerate, brake, accelerate again, coast), runs
`stepsynth simulate --json` on each variant and prints one line per run plus the best ones.
Used to find examples/climbing.toml under the frictional impact law and the at-rest rule
(docs/climbing-search.md). Scratch files go to --work (default /tmp/climbing-search).

  scripts/climbing_search.py --cli build/stepsynth --base examples/climbing.toml \
      --gap 0.30:0.45:16 --brake 0.18:0.28:21
"""
import argparse
import json
import os
import re
import subprocess
import sys


def grid(spec):
    lo, hi, n = spec.split(":")
    lo, hi, n = float(lo), float(hi), int(n)
    return [lo + (hi - lo) * i / (n - 1) for i in range(n)] if n > 1 else [lo]


def knots(accel, accel_time, brake_time, third, third_time, ramp=0.001):
    t1 = accel_time
    t2 = t1 + ramp + brake_time
    t3 = t2 + ramp + third_time
    pts = [(0.0, accel), (t1, accel), (t1 + ramp, -accel), (t2, -accel), (t2 + ramp, third), (t3, third),
           (t3 + ramp, 0.0)]
    return "[" + ", ".join(f"[{t:.6f}, {a:.6f}]" for t, a in pts) + "]"


def variant(base_text, gap, profile_knots, extra):
    text = re.sub(r'(?m)^gap = .*$', f'gap = "{gap:.5f} m"', base_text)
    text = re.sub(r'(?ms)^knots = \[.*?\]\]\s*$', f'knots = {profile_knots}\n', text)
    return text + "\n" + extra


def run(cli, path):
    out = path[:-5] + ".json"
    proc = subprocess.run([cli, "simulate", path, "--json", out, "--rate", "0"], capture_output=True, text=True)
    if proc.returncode != 0:
        return {"outcome": "error", "message": proc.stderr.strip(), "margins": {}}
    with open(out) as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cli", default="build/stepsynth")
    ap.add_argument("--base", default="examples/climbing.toml")
    ap.add_argument("--gap", default="0.3855:0.3855:1", help="lo:hi:n, m")
    ap.add_argument("--brake", default="0.23:0.23:1", help="lo:hi:n, s")
    ap.add_argument("--accel", type=float, default=6.864655, help="m/s^2 (first level; brake = -accel)")
    ap.add_argument("--accel-time", type=float, default=0.274, help="s")
    ap.add_argument("--third", default="5.8:5.8:1", help="lo:hi:n, m/s^2")
    ap.add_argument("--third-time", default="0.5:0.5:1", help="lo:hi:n, s")
    ap.add_argument("--extra", default="", help="TOML lines appended to [simulation] (e.g. impact = \"simple\")")
    ap.add_argument("--work", default="/tmp/climbing-search")
    args = ap.parse_args()
    os.makedirs(args.work, exist_ok=True)
    with open(args.base) as f:
        base = f.read()
    if "[simulation]" not in base:
        base += "\n[simulation]\n"
    extra = args.extra.replace("\\n", "\n")
    for line in extra.splitlines():  # a key given in --extra replaces the base's
        key = line.split("=")[0].strip()
        if key:
            base = re.sub(rf"(?m)^{re.escape(key)}\s*=.*$\n?", "", base)
    rows = []
    i = 0
    for gap in grid(args.gap):
        for brake in grid(args.brake):
            for third in grid(args.third):
                for third_time in grid(args.third_time):
                    text = variant(base, gap, knots(args.accel, args.accel_time, brake, third, third_time), "")
                    text = text.replace("[simulation]\n", "[simulation]\n" + extra + "\n", 1)
                    path = os.path.join(args.work, f"v{i:05d}.toml")
                    i += 1
                    with open(path, "w") as f:
                        f.write(text)
                    r = run(args.cli, path)
                    m = r.get("margins", {})
                    row = (gap, brake, third, third_time, r["outcome"], m.get("climb_margin", float("nan")),
                           r.get("rest_time"), r.get("message", ""))
                    rows.append(row)
                    print(f"gap {gap:.4f} brake {brake:.4f} third {third:.3f} for {third_time:.3f}: {row[4]:16s} "
                          f"climb_margin {1000 * row[5]:+.2f} mm rest {row[6]}  {row[7]}", flush=True)
    climbed = [r for r in rows if r[4] == "climbed"]
    print(f"\n{len(climbed)} of {len(rows)} climbed and came to rest")
    for r in sorted(climbed, key=lambda r: -r[5])[:10]:
        print(f"  gap {r[0]:.4f} brake {r[1]:.4f} third {r[2]:.3f} for {r[3]:.3f}: climb_margin {1000 * r[5]:+.2f} mm")
    return 0


if __name__ == "__main__":
    sys.exit(main())
