#!/usr/bin/env bash
# Installs the Debian 12 packages stepsynth needs, and only those missing:
# apt-get runs only when `dpkg -s` finds something not installed.
# Needs root (or sudo) only when something is missing.
# Then, if npm is on the PATH, installs the browser test's Node packages
# (tests/browser: playwright-core, from package-lock.json) with `npm ci`,
# only when they are missing or the lock file changed.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
browser_deps() {
  local dir="$root/tests/browser"
  if ! command -v npm >/dev/null 2>&1; then
    # Only when no Node.js is on PATH: a machine's own Node.js is left alone.
    echo "install-deps: npm not found: installing Debian's nodejs and npm for the browser test"
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends nodejs npm || true
  fi
  if ! command -v npm >/dev/null 2>&1; then
    echo "install-deps: npm not found: the browser test (tests/browser) will not run"
    return 0
  fi
  if cmp -s "$dir/package-lock.json" "$dir/node_modules/.stepsynth-lock" 2>/dev/null; then
    echo "install-deps: tests/browser node packages are installed"
    return 0
  fi
  echo "install-deps: npm ci in tests/browser"
  (cd "$dir" && npm ci --no-audit --no-fund)
  cp "$dir/package-lock.json" "$dir/node_modules/.stepsynth-lock"
}

packages=(
  cmake g++ pkg-config
  libsundials-dev libnlopt-cxx-dev coinor-libipopt-dev libeigen3-dev
  libgtest-dev libbenchmark-dev
  libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libfmt-dev
  libmujoco-dev
  pybind11-dev python3-dev python3-numpy python3-matplotlib
  clang libclang-rt-14-dev
  chromium
  parallel
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg -s "$p" 2>/dev/null | grep -q '^Status: install ok installed$'; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} Debian packages are installed"
  browser_deps
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
if [ "$(id -u)" -eq 0 ]; then
  sudo=()
elif command -v sudo >/dev/null 2>&1; then
  sudo=(sudo)
else
  echo "install-deps: error: missing packages (${missing[*]}) and not root; run as root" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update
"${sudo[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
browser_deps
