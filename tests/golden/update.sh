#!/usr/bin/env bash
# Rewrites the committed golden trace(s) from the current build.
#
# The golden trace is a change indicator (PX4 EKF2 style): golden_trace_test fails on any
# difference, down to the last printed digit, between the committed CSV and a fresh
# in-process run of the deterministic paper scenario (adaptive law, 12 s, across the
# disturbance at 10 s). A numerical change to the model, the plant, the estimator or the
# controller therefore shows up in review as a diff of this file.
#
# Only run this script when such a change is deliberate. Say in the commit message why the
# numbers moved and by how much (for example, compare err_norm before and after), and commit
# the rewritten CSV together with the code change that caused it. Never run it just to make
# a red test green.
#
# Usage: tests/golden/update.sh [BUILD_DIR]   (default: <repo>/build, configured already)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
build="${1:-$repo/build}"

cmake --build "$build" --target nadc_write_golden_trace
"$build/bin/nadc_write_golden_trace" "$here/trace_adaptive_deterministic_12s.csv"
echo "rewrote $here/trace_adaptive_deterministic_12s.csv; review it with: git diff --stat -- $here"
