#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) in build-fuzz/ and runs
# each for FUZZ_SECONDS (default 20 s: about 2 minutes for the six), seeded
# with examples/ and the committed corpus fuzz/corpus/<target>/.
#   fuzz/run.sh [TARGET...]      targets: scenario problem designs payload merge mjcf
# Every crash, leak, timeout (> 10 s for one input) or out-of-memory input
# (> 2048 MB) is saved into fuzz/corpus/<target>/ (crash-*, leak-*, timeout-*,
# oom-*) and the script exits 1; inputs that reached new code are merged into
# fuzz/corpus/<target>/ too (at most 8 KiB each). Commit them:
# tests/fuzz/corpus_replay_test.cpp replays that corpus in the normal suite.
# FUZZ_BUILD_DIR (default build-fuzz), JOBS (default 2) and
# CMAKE_CXX_COMPILER_LAUNCHER (e.g. ccache) are read from the environment.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FUZZ_BUILD_DIR:-$root/build-fuzz}"
seconds="${FUZZ_SECONDS:-20}"
jobs="${JOBS:-2}"
targets=("$@")
[ "${#targets[@]}" -gt 0 ] || targets=(scenario problem designs payload merge mjcf)

# clang and its fuzzer runtime (clang, libclang-rt-14-dev) come with the other
# Debian packages: install them if either is missing.
have_fuzzer() {
  command -v clang++ >/dev/null 2>&1 &&
    [ -f "$(clang++ -print-file-name=libclang_rt.fuzzer-x86_64.a)" ]
}
have_fuzzer || "$root/scripts/install-deps.sh"
have_fuzzer || { echo "fuzz/run.sh: error: clang++ or its libFuzzer runtime not found" >&2; exit 1; }

launcher=()
[ -z "${CMAKE_CXX_COMPILER_LAUNCHER:-}" ] || launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER="$CMAKE_CXX_COMPILER_LAUNCHER")
# A build directory already configured for fuzzing (e.g. CI's sanitizer build,
# which also holds the tests) is reused as it is; otherwise configure one.
if ! grep -qs '^STEPSYNTH_BUILD_FUZZ:BOOL=ON$' "$build/CMakeCache.txt"; then
  CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DSTEPSYNTH_BUILD_FUZZ=ON -DSTEPSYNTH_BUILD_TESTS=OFF -DSTEPSYNTH_BUILD_BENCH=OFF "${launcher[@]}"
fi
cmake --build "$build" -j"$jobs" --target "${targets[@]/#/fuzz_}"

seeds_for() {
  case "$1" in
    scenario) echo "$root/examples" ;;
    problem) echo "$root/examples/problems" ;;
    designs) echo "$root/examples/problems" ;;
    payload) echo "" ;;
    merge) echo "" ;;
    mjcf) echo "" ;;
  esac
}

# Sanitizer reports end the run; a leak is a failure.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:${UBSAN_OPTIONS:-}"
limits=(-timeout=10 -rss_limit_mb=2048 -max_len=8192)
failed=()
for target in "${targets[@]}"; do
  corpus="$root/fuzz/corpus/$target"
  work="$build/corpus/$target"
  mkdir -p "$corpus" "$work"
  # shellcheck disable=SC2207
  seeds=($(seeds_for "$target"))
  echo "fuzz/run.sh: $target for ${seconds}s"
  if ! "$build/fuzz/fuzz_$target" "$work" "$corpus" "${seeds[@]}" "${limits[@]}" \
      -max_total_time="$seconds" -artifact_prefix="$corpus/" -print_final_stats=1; then
    failed+=("$target")
  fi
  # Keep what reached new code (the work corpus holds this run's finds).
  "$build/fuzz/fuzz_$target" -merge=1 "${limits[@]}" "$corpus" "$work" >/dev/null 2>&1 || true
done

if [ "${#failed[@]}" -gt 0 ]; then
  echo "fuzz/run.sh: FAILED: ${failed[*]} (inputs saved in fuzz/corpus/<target>/)" >&2
  exit 1
fi
echo "fuzz/run.sh: no crash, leak, timeout or out-of-memory in ${targets[*]}"
