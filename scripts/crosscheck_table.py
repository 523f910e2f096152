#!/usr/bin/env python3
# The "Every example" table of docs/physics-crosscheck.md: runs `stepsynth crosscheck`
# on every examples/*.toml and prints one markdown row each (Debian's /usr/bin/python3).
# Usage: /usr/bin/python3 scripts/crosscheck_table.py [path/to/stepsynth]
import glob, json, os, subprocess, sys, tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build", "stepsynth")
TMP = tempfile.mkdtemp(prefix="crosscheck_table_")
rows = []
def ev(e):
    f = lambda k: "-" if e.get(k) is None else f"{e[k]:.3f}"
    return " / ".join(f(k) for k in ["front_liftoff", "front_on_top", "rear_liftoff", "rear_on_top"])
for path in sorted(glob.glob(os.path.join(ROOT, "examples", "*.toml"))):
    name = os.path.basename(path)[:-5]
    out = os.path.join(TMP, name + ".json")
    subprocess.run([BIN, "crosscheck", path, "--json", out], stdout=subprocess.DEVNULL, check=True)
    j = json.load(open(out)); r, m = j["rigid"], j["mujoco"]
    mm = lambda x: "-" if x is None else f"{1e3*x:+.2f}"
    rows.append(f"| {name} | {r['outcome']} | {mm(r['margins']['climb_margin'])} | {ev(r['events'])} | {m['outcome']} | {mm(m['margins']['climb_margin'])} | {ev(m['events'])} | {r['end_time']:.3f} / {m['end_time']:.3f} |")
print("\n".join(rows))
