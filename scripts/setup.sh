#!/usr/bin/env bash
# Installs the Debian packages rearrange needs (idempotent), then configures and builds Release.
# doxygen serves the docs.doxygen test; clang, libclang-rt-dev (libFuzzer) and llvm
# (llvm-symbolizer) serve the fuzz stage of scripts/test.sh; chromium-headless-shell (and a font
# for its screenshots) the browser tests of `rearrange view` pages (tests/cli/test_view_browser.cpp).
# parallel (GNU parallel) runs the shards of a sweep in the bench.shard_parallel test.
# pybind11-dev and python3-dev build the Python module (python/: the bindings and the
# interpreter's headers); python3-numpy holds its arrays, python3-pytest runs its tests.
# Usage: scripts/setup.sh [build-dir]   (default: build)
#        scripts/setup.sh --packages-only  (install the packages, build nothing)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR="${1:-build}"
PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev libfcl-dev libccd-dev liburdfdom-dev liburdfdom-headers-dev
  libompl-dev libboost-graph-dev libboost-filesystem-dev libboost-system-dev libboost-serialization-dev
  libassimp-dev nlohmann-json3-dev libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev
  python3-matplotlib ompl-demos doxygen
  clang libclang-rt-dev llvm
  chromium-headless-shell fonts-dejavu-core
  parallel
  libyaml-cpp-dev
  pybind11-dev python3-dev python3-numpy python3-pytest
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
[ "$BUILD_DIR" = "--packages-only" ] && exit 0
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)"
