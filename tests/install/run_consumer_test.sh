#!/usr/bin/env bash
# Installs the built project into a temporary prefix, then configures, builds and runs a consumer
# project against it with find_package(rearrange).
set -euo pipefail
build_dir="$1"
source_dir="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
cmake -S "$source_dir/tests/install/consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/build" >/dev/null
"$work/build/consumer"
test -f "$work/prefix/share/rearrange/data/robots/sda10f.urdf" || { echo "data not installed"; exit 1; }
echo "consumer built and ran against the installed package"
