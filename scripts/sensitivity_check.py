#!/usr/bin/python3
"""The sensitivities of every example against central differences of whole runs.

Runs `stepsynth sensitivities EXAMPLE --check --json` on each examples/*.toml (the rigid
model; the default keys: those a problem can free that apply to the example) and prints a
Markdown table: per example, the stable comparisons (both sides of both difference steps
keep the event sequence and the two steps agree), the median and worst relative error of
those whose difference is at least 1e-4 SI per SI, how many are near 0 (judged absolutely,
within 1e-6 + their noise) and how many disagree beyond 2e-3 relative + 1e-6. This is the
figure of docs/sensitivities.md ("Accuracy").

  scripts/sensitivity_check.py --cli build/stepsynth
  scripts/sensitivity_check.py --cli build/stepsynth --options=--exact-grid-central   # the reference replay
"""
import argparse
import glob
import json
import os
import statistics
import subprocess
import sys
import tempfile


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cli", default="build/stepsynth", help="the stepsynth program")
    ap.add_argument("--examples", default="examples", help="directory of the example scenarios")
    ap.add_argument("--wrt", default="", help="keys to differentiate by (default: the command's default)")
    ap.add_argument("--options", default="", help="more options of `stepsynth sensitivities`, space-separated "
                    "(e.g. --options='--replay-rtol 0 --differences central')")
    args = ap.parse_args()
    print("| example | outcome | events | keys | stable | median rel. error | worst rel. error | near 0 | disagree | not stable |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    with tempfile.TemporaryDirectory() as work:
        for path in sorted(glob.glob(os.path.join(args.examples, "*.toml"))):
            out = os.path.join(work, "s.json")
            cmd = [args.cli, "sensitivities", path, "--check", "--json", out]
            if args.wrt:
                cmd += ["--wrt", args.wrt]
            cmd += args.options.split()
            run = subprocess.run(cmd, capture_output=True, text=True)
            name = os.path.basename(path)
            if run.returncode != 0:
                print(f"| {name} | (exit {run.returncode}: {run.stderr.strip()[:80]}) | | | | | | | | |")
                continue
            j = json.load(open(out))
            rel, near, disagree, unstable = [], 0, 0, 0
            for c in j.get("check", []):
                if not c["stable"]:
                    unstable += 1
                    continue
                if c["relative_error"] is None:
                    near += 1
                else:
                    rel.append(c["relative_error"])
                g, d, s = c["gradient"], c["difference"], c["spread"]
                if abs(g - d) > 2e-3 * abs(d) + 1e-6 + 10 * s:
                    disagree += 1
            med = f"{statistics.median(rel):.1e}" if rel else "-"
            worst = f"{max(rel):.1e}" if rel else "-"
            print(f"| {name} | {j['outcome']} | {len(j['event_sequence'])} | {len(j['keys'])} | {len(rel) + near} | "
                  f"{med} | {worst} | {near} | {disagree} | {unstable} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
