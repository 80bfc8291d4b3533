#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the paper's scenario.
# Usage: scripts/run.sh [nadc sim options…]   (results in results/)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake --build build -j"$(nproc)"
exec build/bin/nadc sim --out results "$@"
