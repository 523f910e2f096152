#!/usr/bin/env bash
# Installs missing Debian packages, builds stepsynth (Release, in build/) and
# simulates the climbing example, writing out/climbing.json and out/climbing.csv.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
"$root/scripts/install-deps.sh"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"${JOBS:-2}" --target stepsynth
mkdir -p out
./build/stepsynth simulate examples/climbing.toml --json out/climbing.json --csv out/climbing.csv
