#!/usr/bin/env bash
# Installs the Debian 12 packages nadc needs (only the missing ones), then configures the
# default CMake preset. Usage: scripts/setup.sh
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  cmake ninja-build g++ pkg-config git
  libeigen3-dev libfastrtps-dev libfastcdr-dev fastddsgen
  libspdlog-dev libyaml-cpp-dev libcli11-dev libcpp-httplib-dev nlohmann-json3-dev
  libgtest-dev googletest libbenchmark-dev
  gnuplot-nox iproute2 tcpdump util-linux procps
  clang libclang-rt-14-dev
  libmujoco-dev  # plant.engine: mujoco (plant_sim/mujoco)
  curl  # dds tests of nadc-monitor query /healthz and /metrics
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
cmake --preset default >/dev/null
echo "setup: configured build/ (cmake --preset default)"
