#!/usr/bin/env bash
# Installs the Debian 12 packages nadc needs (every section of scripts/packages.txt, only the
# missing ones), then configures the default CMake preset. Usage: scripts/setup.sh
set -euo pipefail
cd "$(dirname "$0")/.."

# The package list is scripts/packages.txt (its [build] section is also what the builder stage
# of deploy/docker/Dockerfile installs): add a new package there.
scripts/packages.sh --install scripts/packages.txt
cmake --preset default >/dev/null
echo "setup: configured build/ (cmake --preset default)"
