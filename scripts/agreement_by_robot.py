#!/usr/bin/python3
"""engine_features.py's border rows by robot and drive: per variant, the agreement.

Reads the rows `scripts/engine_features.py --json FILE` wrote (one or more files) and
prints, for each variant and each robot and drive of the agreement benchmark (48 designs
each at its defaults), the climbed-or-not agreement, the same outcome, the designs both
engines climb and the median |rigid - MuJoCo climb margin| on those (n).

  scripts/agreement_by_robot.py FILE [FILE ...]
"""
import argparse
import json
import statistics


def group_of(design):
    """'thesis base, all, 1 mm, #0' -> 'thesis base, all'."""
    return ", ".join(design.split(", ")[:2])


def cell(rows):
    """'agree (pct), same, both climbed, median margin diff mm (n)' for a list of rows."""
    if not rows:
        return "-"
    agree = sum((r["rigid"] == "climbed") == (r["mujoco"] == "climbed") for r in rows)
    same = sum(r["rigid"] == r["mujoco"] for r in rows)
    both = [r for r in rows if r["rigid"] == "climbed" and r["mujoco"] == "climbed"]
    diffs = [abs(r["rigid_margin"] - r["mujoco_margin"]) * 1e3 for r in both]
    median = f"{statistics.median(diffs):.2f} mm" if diffs else "-"
    return f"{agree} ({100.0 * agree / len(rows):.1f} %), {same}, {len(both)}, {median} ({len(both)})"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("files", nargs="+")
    args = ap.parse_args()
    rows = []
    for path in args.files:
        with open(path) as f:
            rows += [r for r in json.load(f) if r.get("kind") == "border" and "error" not in r]
    variants = list(dict.fromkeys(r["variant"] for r in rows))
    groups = sorted(dict.fromkeys(group_of(r["design"]) for r in rows))
    print("| robot, drive | " + " | ".join(variants) + " |")
    print("|---|" + "---|" * len(variants))
    for g in groups + ["all"]:
        cells = [cell([r for r in rows if r["variant"] == v and (g == "all" or group_of(r["design"]) == g)])
                 for v in variants]
        print(f"| {g} | " + " | ".join(cells) + " |")
    print("\ncells: climbed-or-not agree (share), same outcome, both climbed, median abs climb-margin diff "
          "on the designs both climb (n)")


if __name__ == "__main__":
    main()
