#!/usr/bin/env bash
# Runs doxygen on the public headers with warnings as errors (Doxyfile: WARN_AS_ERROR =
# FAIL_ON_WARNINGS): an undocumented public class, struct or enum fails the test.
# Exits 77 (ctest: skipped) when doxygen is not installed.
# Usage: run_doxygen.sh SOURCE_DIR OUTPUT_DIR
set -euo pipefail
if ! command -v doxygen >/dev/null 2>&1; then
  echo "doxygen not installed (scripts/setup.sh installs it): skipped"
  exit 77
fi
mkdir -p "$2"
cd "$1"
REARRANGE_DOXYGEN_OUTPUT="$2" doxygen Doxyfile
echo "doxygen: no warnings"
