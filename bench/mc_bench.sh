#!/bin/sh
# The Monte Carlo benchmark (issue 13: "100 paired runs of the 180 s scenario in <= 10 s"):
# wall and CPU time of `nadc mc --runs 100` with two paired configurations (adaptive vs
# non-adaptive; then paper.yaml vs resetting.yaml), on every core. In process: no DDS.
# Usage: mc_bench.sh BIN_DIR SOURCE_DIR [RUNS]   (`cmake --build build --target mc_bench`)
set -eu
BIN=$1
SRC=$2
RUNS=${3:-100}
WORK=$(mktemp -d /tmp/nadc_mc_bench.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
echo "$(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
bench() {
  label=$1
  shift
  /usr/bin/time -f "%e %U %S" -o "$WORK/time" "$BIN/nadc" mc --runs "$RUNS" "$@" >"$WORK/out"
  read -r wall user sys <"$WORK/time"
  printf '%-36s %s\n' "$label" "$(grep '^ran ' "$WORK/out")"
  printf '%-36s wall %s s, CPU %s s user + %s s system\n' "" "$wall" "$user" "$sys"
}
bench "adaptive vs non-adaptive" --controller both
bench "paper.yaml vs resetting.yaml" --compare "$SRC/deploy/scenarios/paper.yaml" \
  "$SRC/deploy/scenarios/resetting.yaml"
