#!/usr/bin/env bash
# Installs dependencies, builds Release and runs the whole test suite with ctest, then
#   asan: builds <build-dir>-asan with AddressSanitizer and UndefinedBehaviorSanitizer (clang)
#         and runs the test suite there without the labels install (packaging, not code) and
#         cli (whole-CLI runs with wall-clock limits, which a sanitized build does not meet),
#         and without the tests that build the SDA10F roadmap (Arm*, and the CLI runs
#         SolveValidateCli, CmdRoadmap, CmdRobot: minutes each when sanitized). The layers'
#         other tests all run (planar spaces and planners, labeled graphs, loaders, IK, ...).
#         The Python module is not built there (REARRANGE_BUILD_PYTHON=OFF), so neither is its
#         test (label python): a sanitized extension loads only with the sanitizer runtime
#         preloaded into the interpreter;
#   fuzz: builds the libFuzzer targets of tests/fuzz in <build-dir>-fuzz (clang) and runs each
#         one briefly (REARRANGE_FUZZ_SECONDS, default 20) over its seed corpus, which replays
#         every seed, including the inputs that once crashed a loader.
# Usage: scripts/test.sh [build-dir]   (default: build)
#   REARRANGE_TEST_STAGES="release asan fuzz"   the stages to run (default: all three)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR="${1:-build}"
STAGES="${REARRANGE_TEST_STAGES:-release asan fuzz}"
FUZZ_SECONDS="${REARRANGE_FUZZ_SECONDS:-20}"
JOBS="$(nproc)"

stage() { [[ " $STAGES " == *" $1 "* ]]; }
banner() { echo "== $* ($(date +%T))"; }

if stage release; then
  banner "release: build and test in $BUILD_DIR"
  scripts/setup.sh "$BUILD_DIR"
  ctest --test-dir "$BUILD_DIR" --output-on-failure -j"$JOBS" --timeout 900
elif stage asan || stage fuzz; then
  # The packages only; the stages below configure their own builds.
  scripts/setup.sh --packages-only
fi

if stage asan; then
  ASAN_DIR="$BUILD_DIR-asan"
  banner "asan: AddressSanitizer + UndefinedBehaviorSanitizer build and test in $ASAN_DIR"
  # -O1 -g1: the sanitized build compiles in about 2/3 of the time of -O2 -g, with line numbers
  # in the reports still. clang: g++ takes 1.5x as long to compile a test with both sanitizers
  # (19.6 s against 13.4 s for tests/mcr/test_move_search.cpp), most of it UBSan's.
  # REARRANGE_SKIP_ARM_TESTS: the test executables whose tests are all excluded below are not
  # built (tests/CMakeLists.txt lists them).
  cmake -S . -B "$ASAN_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DREARRANGE_SANITIZE=ON \
    -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DREARRANGE_BUILD_BENCHMARKS=OFF \
    -DREARRANGE_SKIP_ARM_TESTS=ON -DREARRANGE_BUILD_PYTHON=OFF >/dev/null
  cmake --build "$ASAN_DIR" -j"$JOBS"
  # Any report fails the test that triggered it: ASan aborts, UBSan is built without recovery,
  # LeakSanitizer runs at exit of every test process.
  ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1" \
  UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
    ctest --test-dir "$ASAN_DIR" --output-on-failure -j"$JOBS" --timeout 900 -LE '^(install|cli)$' \
      -E '^(Arm|SolveValidateCli\.|CmdRoadmap\.|CmdRobot\.)'
fi

if stage fuzz; then
  FUZZ_DIR="$BUILD_DIR-fuzz"
  banner "fuzz: libFuzzer targets in $FUZZ_DIR, ${FUZZ_SECONDS} s each"
  cmake -S . -B "$FUZZ_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
    -DREARRANGE_FUZZ=ON -DREARRANGE_BUILD_TESTS=OFF -DREARRANGE_BUILD_BENCHMARKS=OFF \
    -DREARRANGE_BUILD_PYTHON=OFF >/dev/null
  cmake --build "$FUZZ_DIR" --target fuzz -j"$JOBS"
  for corpus in tests/fuzz/corpus/*/; do
    name="$(basename "$corpus")"
    # New inputs go to a scratch directory (the first corpus argument), not into the sources;
    # a crashing input is written to $FUZZ_DIR/artifacts/.
    scratch="$FUZZ_DIR/scratch/$name"
    mkdir -p "$scratch" "$FUZZ_DIR/artifacts"
    if [ "$name" = urdf ]; then dict=tests/fuzz/urdf.dict; else dict=tests/fuzz/json.dict; fi
    log="$FUZZ_DIR/fuzz_$name.log"
    if ! "$FUZZ_DIR/tests/fuzz/fuzz_$name" -max_total_time="$FUZZ_SECONDS" -print_final_stats=1 \
      -dict="$dict" -artifact_prefix="$FUZZ_DIR/artifacts/$name-" "$scratch" "$corpus" \
      >"$log" 2>&1; then
      cat "$log"
      echo "fuzz_$name failed: the input is in $FUZZ_DIR/artifacts/; add it to $corpus and as a test"
      exit 1
    fi
    echo "-- fuzz_$name: $(grep -E '^(stat::number_of_executed_units|Done)' "$log" | tr '\n' ' ')"
  done
fi
banner "all stages passed: $STAGES"
