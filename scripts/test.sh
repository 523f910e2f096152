#!/usr/bin/env bash
# Installs missing Debian packages, builds and runs the whole test suite.
#   scripts/test.sh [BUILD_DIR [CMAKE_ARGS...]]
# BUILD_DIR defaults to build/ (a Release build); extra arguments go to cmake,
# e.g. scripts/test.sh build-asan -DSTEPSYNTH_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo
# JOBS sets the parallelism (default 2); CTEST_EXCLUDE leaves tests out (below).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-build}"
shift || true
jobs="${JOBS:-2}"
case "$build" in /*) ;; *) build="$root/$build" ;; esac

"$root/scripts/install-deps.sh"
if [ "$#" -eq 0 ]; then set -- -DCMAKE_BUILD_TYPE=Release; fi
cmake -S "$root" -B "$build" -DSTEPSYNTH_BUILD_TESTS=ON "$@"
cmake --build "$build" -j"$jobs"
# CTEST_EXCLUDE: a regular expression of tests to leave out (ctest -E); CI's
# sanitizer run leaves out the longest optimiser tests, which the Release run has.
ctest --test-dir "$build" --output-on-failure -j"$jobs" ${CTEST_EXCLUDE:+-E "$CTEST_EXCLUDE"}
