#!/usr/bin/env bash
# The sanitizer build: clang with ASan + UBSan (a UB finding fails, -fno-sanitize-recover) in
# build-clang/ (preset "clang"). Builds the unit tests (ctest label "unit") and the libFuzzer
# targets, runs the unit tests under the sanitizers (test preset "sanitize"), then each fuzzer
# for a bounded time from the committed corpus (label "fuzz"). Only tests/, the fuzzers and the
# nadc command are built (unit tests run it: nadc_mc_cli, estimator_nadc_scenario), not the
# services or benchmarks.
# Usage: scripts/fuzz.sh [seconds per fuzz target, default 20] [--no-unit]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-20}"
run_unit=1
[ "${2:-}" = "--no-unit" ] && run_unit=0
jobs="$(nproc)"
cmake --preset clang -DNADC_FUZZ_SECONDS="$seconds" >/dev/null
targets=(fuzz_scenario fuzz_types)
# tests/all: the Ninja folder target (unit tests, probes); nadc: the command some of them run.
[ "$run_unit" -eq 1 ] && targets+=(tests/all nadc)
cmake --build build-clang -j"$jobs" --target "${targets[@]}"
if [ "$run_unit" -eq 1 ]; then
  ctest --preset sanitize -j"$jobs" --timeout 600
fi
cd build-clang
ctest --output-on-failure -L fuzz
