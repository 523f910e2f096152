"""What the border-set scripts share: reading the designs and writing their rows.

scripts/agreement_benchmark.py, corner_landing.py, engine_features.py, margin_difference.py
and approach_replay.py read a JSON list of border designs (scripts/agreement_benchmark.py
--json writes one) and write their rows as JSON, whole or not at all.
"""
import json
import os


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
