#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) in build-clang/ and runs each for a
# bounded time from the committed corpus (ctest label "fuzz").
# Usage: scripts/fuzz.sh [seconds per target, default 20]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-20}"
cmake --preset clang -DNADC_FUZZ_SECONDS="$seconds" >/dev/null
cmake --build build-clang -j"$(nproc)" --target fuzz_scenario fuzz_types
cd build-clang
ctest --output-on-failure -L fuzz
