#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (unit, dds, fault, security, compose,
# then fuzz in a clang build).
# Usage: scripts/test.sh [ctest arguments…]   e.g. scripts/test.sh -L unit
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake --build build -j"$(nproc)"
(cd build && ctest --output-on-failure --timeout 900 "$@")
# The fuzzers need their own (clang, sanitizer) build; they run when all tests are asked for.
if [ $# -eq 0 ]; then
  scripts/fuzz.sh 20
fi
