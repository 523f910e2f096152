#!/usr/bin/env bash
# CTest sweep_shard_merge_parallel: a step-height sweep cut into shards
# (`optimise ... --sweep ... --shard K/N`) and merged (`merge`) against the
# single sweep, on tests/problems/data/sweep_slice.toml with an evaluation
# budget (deterministic):
#  1. chained: shard 2/2 seeded with shard 1/2's file (--seed-from), merged
#     with --repair, equals the single sweep (its repair included), and shard
#     1/2 run on 2 threads gives the same answers as on 1;
#  2. in parallel (GNU parallel, no seeds across shards): the merge reports
#     the non-monotone points with the command that repairs them, or none;
#     the lower shard's points are the chained run's;
#  3. overlapping, missing and mismatched shards are errors naming the file.
# usage: sweep_shard_merge_parallel.sh STEPSYNTH SOURCE_DIR WORK_DIR
set -euo pipefail
cli=$1 src=$2 work=$3
if ! command -v parallel >/dev/null 2>&1; then
  echo "GNU parallel not found: scripts/install-deps.sh installs Debian's 'parallel'" >&2
  exit 1
fi
rm -rf "$work"
mkdir -p "$work"
problem="$src/tests/problems/data/sweep_slice.toml"
sweep=step.height=1.55in:1.7in:0.05in
args=(shortest-slider "$problem" --sweep "$sweep" --max-evaluations 60 --no-mujoco --quiet)

# The answers of two JSON files, without what a run's clock or thread count
# changes: wall times, the seconds in the messages, and (with `threads`) the
# order the history recorded parallel evaluations in (and so the evaluation numbers
# in the message: first feasible, the answer's) and the echoed thread count.
same() {
  python3 - "$@" <<'PY'
import json, re, sys
mode, a, b = sys.argv[1], sys.argv[2], sys.argv[3]
def clean(v):
    if isinstance(v, dict):
        out = {}
        for k, x in v.items():
            if k == "wall_time" or (mode == "threads" and k in ("history", "threads")):
                continue
            out[k] = clean(x)
        return out
    if isinstance(v, list):
        return [clean(x) for x in v]
    if isinstance(v, str):
        v = re.sub(r"\(\d+\.\d s\)", "(s)", v)
        if mode == "threads":  # the evaluation numbers follow the order parallel runs finished in
            v = re.sub(r"evaluation \d+", "evaluation N", v)
        return v
    return v
def frontier(path):
    j = json.load(open(path))
    return clean({k: j[k] for k in ("kind", "name", "objective", "sweep", "frontier") if k in j})
fa, fb = frontier(a), frontier(b)
if mode == "lower":  # the first n points of b are a's (a: a shard), but for the merge's notes
    fb["frontier"] = fb["frontier"][:len(fa["frontier"])]
    for p in fa["frontier"] + fb["frontier"]:
        p.pop("frontier_note", None)
    fa = {"frontier": fa["frontier"]}; fb = {"frontier": fb["frontier"]}
if fa != fb:
    for i, (x, y) in enumerate(zip(fa.get("frontier", []), fb.get("frontier", []))):
        if x != y:
            print(f"{a} and {b} differ at point {i}:", json.dumps(x)[:400], json.dumps(y)[:400], sep="\n", file=sys.stderr)
            break
    else:
        print(f"{a} and {b} differ", file=sys.stderr)
    sys.exit(1)
PY
}

expect_error() {  # expect_error TEXT COMMAND...: exit code 2 and TEXT on stderr
  local text=$1
  shift
  if "$@" >"$work/err.out" 2>"$work/err.txt"; then
    echo "expected an error ($text): $*" >&2
    exit 1
  fi
  if ! grep -qF -- "$text" "$work/err.txt"; then
    echo "expected '$text' in the error of: $*" >&2
    cat "$work/err.txt" >&2
    exit 1
  fi
}

"$cli" optimise "${args[@]}" --threads 1 --json "$work/single.json" >"$work/single.txt"
grep -q "searched again" "$work/single.txt" || { echo "the single sweep needed no repair: the test would not test --repair" >&2; exit 1; }

# 1. Chained: shard 2 seeded with shard 1's designs; merged with --repair.
"$cli" optimise "${args[@]}" --threads 1 --shard 1/2 --json "$work/chain1.json" >"$work/chain1.txt"
"$cli" optimise "${args[@]}" --threads 1 --shard 2/2 --seed-from "$work/chain1.json" --json "$work/chain2.json" >"$work/chain2.txt"
"$cli" merge "$work/chain2.json" "$work/chain1.json" --repair "$problem" --threads 1 --quiet --json "$work/chained.json" >"$work/chained.txt"
same exact "$work/single.json" "$work/chained.json"
"$cli" optimise "${args[@]}" --threads 2 --shard 1/2 --json "$work/chain1_threads2.json" >/dev/null
same threads "$work/chain1.json" "$work/chain1_threads2.json"

# 2. In parallel, each shard on its own.
parallel --will-cite --halt now,fail=1 \
  "$cli" optimise "${args[@]}" --threads 1 --shard {}/2 --json "$work/par{}.json" ::: 1 2 >"$work/parallel.txt"
"$cli" merge "$work/par1.json" "$work/par2.json" --json "$work/merged.json" >"$work/merged.txt"
same lower "$work/chain1.json" "$work/merged.json"
python3 - "$work/merged.json" "$work/merged.txt" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); text = open(sys.argv[2]).read()
assert j["kind"] == "sweep" and len(j["frontier"]) == 4, "not the sweep's four points"
noted = [p for p in j["frontier"] if (p["frontier_note"] or "").startswith("not monotone")]
for p in noted:
    assert "stepsynth merge --repair" in p["frontier_note"], p["frontier_note"]
assert ("not monotone" in text) == bool(noted), text
PY
# --units: the merged table in the system asked for (the shards' problem is imperial).
"$cli" merge "$work/par1.json" "$work/par2.json" --units si >"$work/merged_si.txt"
grep -q "step \[mm\]" "$work/merged_si.txt"
if grep -q "step \[in\]" "$work/merged_si.txt"; then echo "merge --units si printed inches" >&2; exit 1; fi
grep -q "step \[in\]" "$work/merged.txt"
"$cli" merge "$work/par1.json" "$work/par2.json" --repair "$problem" --threads 1 --quiet --json "$work/repaired.json" >"$work/repaired.txt"
grep -q "^repair (--repair" "$work/repaired.txt"

# 3. Errors naming the file.
expect_error "par1.json: shard 1/2 given twice" "$cli" merge "$work/chain1.json" "$work/par1.json"
expect_error "missing sweep shard(s) 2/2" "$cli" merge "$work/par1.json"
"$cli" optimise shortest-slider "$problem" --sweep "$sweep" --max-evaluations 30 --no-mujoco --quiet --threads 1 \
  --shard 2/2 --json "$work/other2.json" >/dev/null
expect_error "other2.json: from another sweep" "$cli" merge "$work/par1.json" "$work/other2.json"
printf '{"stepsynth_robustness_shard": 2}\n{}\n' >"$work/robust.jsonl"
expect_error "robust.jsonl' is not a sweep shard" "$cli" merge "$work/par1.json" "$work/robust.jsonl"
expect_error "--seed-from: seeds the heights of a sharded sweep" "$cli" optimise "${args[@]}" --seed-from "$work/par1.json"
expect_error "the sweep has 4 heights, so at most 4 shards" "$cli" optimise "${args[@]}" --shard 1/5 --json "$work/x.json"
expect_error "--repair" "$cli" merge "$work/par1.json" "$work/par2.json" --repair "$src/examples/problems/my_robot.toml"
echo "sweep shards: chained == single sweep (repair included), 2 threads == 1, parallel merge checked, bad shards named"
