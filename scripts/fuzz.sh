#!/usr/bin/env bash
# The sanitizer build: clang with ASan + UBSan (a UB finding fails, -fno-sanitize-recover) in
# build-clang/ (preset "clang"). Builds the unit tests (ctest label "unit") and the libFuzzer
# targets, runs the unit and app tests under the sanitizers (test preset "sanitize"), then each
# fuzzer for a bounded time from the committed corpus (label "fuzz"). Only the test executables
# (target sanitized_tests) and the fuzzers are built: not the services, the nadc command (the
# two unit tests that run it, label "cli", run in the main build) or the benchmarks.
# Usage: scripts/fuzz.sh [seconds per fuzz target, default 20] [--no-unit]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-20}"
run_unit=1
[ "${2:-}" = "--no-unit" ] && run_unit=0
jobs="$(nproc)"
cmake --preset clang -DNADC_FUZZ_SECONDS="$seconds" >/dev/null
targets=(fuzz_scenario fuzz_types)
[ "$run_unit" -eq 1 ] && targets+=(sanitized_tests)
cmake --build build-clang -j"$jobs" --target "${targets[@]}"
if [ "$run_unit" -eq 1 ]; then
  ctest --preset sanitize -j"$jobs" --timeout 600
fi
cd build-clang
ctest --output-on-failure -L fuzz
