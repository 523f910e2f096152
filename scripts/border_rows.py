"""What the border-set scripts share: reading the designs, editing them, writing their rows.

scripts/agreement_benchmark.py, corner_landing.py, engine_features.py, margin_difference.py,
approach_replay.py, compliant_landing.py, step_penetration.py, corner_tyre_impulse.py and
first_step_contact.py read a JSON list of border designs (scripts/agreement_benchmark.py
--json writes one), edit their scenarios by SECTION.KEY (--overrides), and write their rows
as JSON, whole or not at all.
"""
import json
import os
import statistics


def parse_overrides(text, overrides=None):
    """SECTION.KEY=VALUE,... (a --overrides argument) as {"SECTION.KEY": value}, a number where
    VALUE reads as one, into `overrides` if given."""
    out = {} if overrides is None else overrides
    for item in filter(None, text.split(",")):
        k, v = item.split("=", 1)
        try:
            v = float(v)
        except ValueError:
            pass
        out[k] = v
    return out


def edited(scenario, edits):
    """A deep copy of the scenario dict with {"SECTION.KEY": value} applied in order."""
    sc = json.loads(json.dumps(scenario))
    for key, value in edits.items():
        section, name = key.split(".", 1)
        sc.setdefault(section, {})[name] = value
    return sc


def load_designs(path, limit=0):
    """The designs of a border set, the first `limit` of them if limit > 0."""
    with open(path) as f:
        designs = json.load(f)
    return designs[:limit] if limit else designs


def write_json(path, value):
    """Writes value to path through a temporary file and a rename: no half file."""
    with open(path + ".tmp", "w") as f:
        json.dump(value, f, indent=1)
    os.replace(path + ".tmp", path)


def median_range(values, spec=".2f"):
    """"median [10 %, 90 %]" of the values that are not None, each formatted by spec; "-" if none."""
    v = sorted(x for x in values if x is not None)
    if not v:
        return "-"
    n = len(v)
    return f"{format(statistics.median(v), spec)} [{format(v[int(0.1 * (n - 1))], spec)}, " \
           f"{format(v[int(0.9 * (n - 1))], spec)}]"


def add_arguments(ap):
    """The options every border-set script takes: the designs, the rigid drive, MuJoCo's
    options, the jobs, a limit, where to write the rows and an earlier file to report."""
    ap.add_argument("--designs", help="the agreement benchmark's --json file")
    ap.add_argument("--traction", choices=("rolling", "slip"), help="robot.traction for the rigid runs")
    ap.add_argument("--mujoco-option", action="append", default=[], help="NAME=VALUE, repeatable")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--limit", type=int, default=0)
    ap.add_argument("--json", help="write every row here")
    ap.add_argument("--from-json", help="report an earlier --json file instead of running")


def mujoco_options(args):
    """--mujoco-option NAME=VALUE, ... as a dict of floats."""
    out = {}
    for item in args.mujoco_option:
        k, v = item.split("=", 1)
        out[k] = float(v)
    return out
