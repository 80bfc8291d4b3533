#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (unit, dds, fault, security, compose).
# Usage: scripts/test.sh [ctest arguments…]   e.g. scripts/test.sh -L unit
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake --build build -j"$(nproc)"
cd build
ctest --output-on-failure --timeout 900 "$@"
