#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (unit, app, dds, fault, security,
# compose; then, in the clang sanitizer build, the unit tests under ASan + UBSan and the fuzzers).
# With CI=true the build treats warnings as errors (preset "ci", NADC_WERROR=ON).
# Usage: scripts/test.sh [ctest arguments…]   e.g. scripts/test.sh -L unit
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/ccache_env.sh
scripts/setup.sh
if [ "${CI:-}" = true ]; then
  cmake --preset ci >/dev/null
  echo "test.sh: CI=true, warnings are errors (cmake --preset ci)"
fi
cmake --build build -j"$(nproc)"
(cd build && ctest --output-on-failure --timeout 900 "$@")
# The sanitizer build runs when all tests are asked for.
if [ $# -eq 0 ]; then
  scripts/fuzz.sh 20
fi
