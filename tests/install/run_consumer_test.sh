#!/usr/bin/env bash
# Installs the built project into a temporary prefix, then configures, builds and runs a consumer
# project against it with find_package(rearrange VERSION). Checks that the exported targets name
# their dependencies as imported targets (no absolute library path of the build machine), and that
# the version file has 0.x semantics: VERSION's minor release is accepted, the next one refused.
# With PYTHON (the interpreter of the Python module), the installed package imports from the
# prefix's site directory and finds its data in the prefix.
# Usage: run_consumer_test.sh BUILD_DIR SOURCE_DIR MAJOR.MINOR [PYTHON]
set -euo pipefail
build_dir="$1"
source_dir="$2"
version="$3"
python="${4:-}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
targets="$(find "$work/prefix" -name rearrangeTargets.cmake)"
if grep -E 'INTERFACE_LINK_LIBRARIES.*"[^"]*/' "$targets"; then
  echo "the exported targets link absolute paths (above), not imported targets: $targets"
  exit 1
fi
cmake -S "$source_dir/tests/install/consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release -DREARRANGE_VERSION="$version" >/dev/null
cmake --build "$work/build" >/dev/null
"$work/build/consumer"
test -f "$work/prefix/share/rearrange/data/robots/sda10f.urdf" || { echo "data not installed"; exit 1; }
test -f "$work/prefix/include/rearrange/core/version.hpp" || { echo "version.hpp not installed"; exit 1; }
for internal in geometry/fcl_conversion.hpp world/json_reader.hpp; do
  if [ -e "$work/prefix/include/rearrange/$internal" ]; then
    echo "internal header installed: $internal"
    exit 1
  fi
done
if [ -n "$python" ]; then
  package="$(find "$work/prefix" -path '*-packages/rearrange/__init__.py')"
  [ -n "$package" ] || { echo "the Python package is not installed in a site directory"; exit 1; }
  site="$(dirname "$(dirname "$package")")"
  (cd "$work" && env -u REARRANGE_DATA_DIR PYTHONPATH="$site" "$python" - "$work/prefix" <<'PY'
import os, sys
import rearrange
prefix = os.path.realpath(sys.argv[1])
assert os.path.realpath(rearrange.__file__).startswith(prefix + os.sep), rearrange.__file__
data = rearrange.data_dir()
assert os.path.realpath(data) == os.path.join(prefix, "share", "rearrange", "data"), data
problem = rearrange.Problem.load(os.path.join(data, "problems", "grid_tabletop_4.json"))
assert len(problem.objects) == 4 and "birrt-fmrs" in rearrange.methods()
PY
  ) || { echo "the installed Python package does not import from $site"; exit 1; }
fi
next="${version%%.*}.$(( ${version#*.} + 1 ))"
if cmake -S "$source_dir/tests/install/consumer" -B "$work/build-next" \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DREARRANGE_VERSION="$next" >/dev/null 2>&1; then
  echo "find_package(rearrange $next) accepted version $version (a 0.x minor release may break the API)"
  exit 1
fi
echo "consumer built and ran against the installed package ($version accepted, $next refused)${python:+; the Python package imports from the prefix}"
