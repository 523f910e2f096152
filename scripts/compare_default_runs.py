#!/usr/bin/python3
"""Two builds' default runs compared byte for byte: a new option must leave the default as it was.

Runs `stepsynth simulate FILE --no-mujoco --json` with each build on every design of an
agreement benchmark file (scripts/agreement_benchmark.py --json; each design written as a
TOML scenario) and every examples/*.toml, and compares the JSON: outcome, message, events,
margins, peaks, trajectory, solver counters, warnings, everything but the scenario echo's
keys that the new build adds (--new-keys, e.g. simulation.corner_restitution).

  scripts/compare_default_runs.py OLD_STEPSYNTH NEW_STEPSYNTH [--designs BENCH.json]
                                  [--new-keys SECTION.KEY,...] [--jobs N] [--out DIR]

A baseline is an older build (a git worktree of main, STYLE.md), never a switch in the library.
Exits 1 if any run differs.
"""
import argparse
import glob
import json
import os
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def toml_value(v):
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    return repr(v)


def toml_text(sc):
    lines = [f"{k} = {toml_value(v)}" for k, v in sc.items() if not isinstance(v, dict)]
    for k, v in sc.items():
        if isinstance(v, dict):
            lines.append(f"[{k}]")
            lines += [f"{kk} = {toml_value(vv)}" for kk, vv in v.items()]
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--designs", help="an agreement benchmark --json file")
    ap.add_argument("--new-keys", default="", help="scenario keys only the new build echoes")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", help="keep the files here (default: a temporary directory)")
    args = ap.parse_args()
    args.old, args.new = os.path.abspath(args.old), os.path.abspath(args.new)
    out = args.out or tempfile.mkdtemp(prefix="compare_default_runs.")
    os.makedirs(out, exist_ok=True)
    files = []
    if args.designs:
        with open(args.designs) as f:
            for i, row in enumerate(json.load(f)):
                path = os.path.join(out, f"design{i}.toml")
                with open(path, "w") as g:
                    g.write(toml_text(row["scenario"]))
                files.append(path)
    files += sorted(glob.glob(os.path.join(ROOT, "examples", "*.toml")))
    new_keys = [k.split(".", 1) for k in filter(None, args.new_keys.split(","))]

    def run(path):
        res = []
        for exe, tag in ((args.old, "old"), (args.new, "new")):
            target = os.path.join(out, f"{os.path.basename(path)}.{tag}.json")
            subprocess.run(["nice", "-n", "5", exe, "simulate", path, "--no-mujoco", "--json", target],
                           capture_output=True, cwd=os.path.join(ROOT, "examples"))
            res.append(json.load(open(target)) if os.path.exists(target) else None)
        a, b = res
        if a is None or b is None:
            return path, ["no JSON from " + ("old" if a is None else "new")]
        for section, key in new_keys:
            b["scenario"].get(section, {}).pop(key, None)
        return path, sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))

    with ThreadPoolExecutor(args.jobs) as ex:
        results = list(ex.map(run, files))
    bad = [(p, d) for p, d in results if d]
    print(f"{len(results)} runs compared ({out}): {len(bad)} differ")
    for p, d in bad[:30]:
        print(f"  {p}: {', '.join(d)}")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
