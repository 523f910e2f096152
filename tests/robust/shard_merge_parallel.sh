#!/usr/bin/env bash
# CTest robustness_shard_merge_parallel: a robustness run of
# examples/climbing.toml cut into two shards run by GNU parallel and merged
# must equal the single run byte for byte (JSON and worst-sample scenarios),
# and every worst-sample scenario must reproduce its outcome with `simulate`.
# usage: shard_merge_parallel.sh STEPSYNTH SOURCE_DIR WORK_DIR
set -euo pipefail
cli=$1 src=$2 work=$3
if ! command -v parallel >/dev/null 2>&1; then
  echo "GNU parallel not found: scripts/install-deps.sh installs Debian's 'parallel'" >&2
  exit 1
fi
rm -rf "$work"
mkdir -p "$work"
scenario="$src/examples/climbing.toml"
args=(--samples 16 --seed 3 --threads 1 --worst 3 --quiet)

"$cli" robustness "$scenario" "${args[@]}" --json "$work/single.json" --worst-dir "$work/worst" >"$work/single.txt"
parallel --will-cite --halt now,fail=1 \
  "$cli" robustness "$scenario" "${args[@]}" --shard {}/2 --json "$work/shard{}.jsonl" ::: 1 2 >"$work/parallel.txt"
"$cli" merge "$work/shard2.jsonl" "$work/shard1.jsonl" --json "$work/merged.json" \
  --worst-dir "$work/worst_merged" >"$work/merged.txt"

cmp "$work/single.json" "$work/merged.json"
diff -r "$work/worst" "$work/worst_merged"

count=0
for f in "$work"/worst/worst_*.toml; do
  outcome=${f##*_sample_}   # <index>_<outcome>.toml
  outcome=${outcome#*_}
  outcome=${outcome%.toml}
  "$cli" simulate "$f" --json "$work/simulated.json" >/dev/null
  if ! grep -q "\"outcome\": \"$outcome\"" "$work/simulated.json"; then
    echo "$f: simulate does not give $outcome" >&2
    exit 1
  fi
  count=$((count + 1))
done
if [ "$count" -ne 3 ]; then
  echo "expected 3 worst-sample scenarios, found $count" >&2
  exit 1
fi
echo "sharded (2 shards via GNU parallel) == single run, byte for byte; $count worst samples reproduced"
