#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the whole system (plant,
# controller, planner, health monitor as separate processes over loopback Fast DDS) on the
# paper's scenario with the paper's estimator (deploy/scenarios/paper.yaml, unless a --scenario
# is given), both controllers, with live progress; results in results/.
# Usage: scripts/run.sh [nadc up options…]   e.g. scripts/run.sh --mode realtime --duration 30
#        scripts/run.sh --scenario deploy/scenarios/nadc.yaml   (nadc's estimator)
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/ccache_env.sh
scripts/setup.sh
cmake --build build -j"$(nproc)"
scenario=(--scenario deploy/scenarios/paper.yaml)
for arg in "$@"; do
  case $arg in --scenario | --scenario=*) scenario=() ;; esac
done
# The default profile is localhost-only; where we may, we also run inside a private network
# namespace so that not a single packet can leave the machine.
if unshare -n true 2>/dev/null; then
  exec tests/support/netns_run.sh build/bin/nadc up --out results "${scenario[@]}" "$@"
fi
exec build/bin/nadc up --out results "${scenario[@]}" "$@"
