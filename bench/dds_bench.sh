#!/bin/sh
# The DDS benchmark (run inside tests/support/netns_run.sh; `cmake --build build --target
# dds_bench` does): the 180 s paper scenario through lockstep DDS (wall time and state →
# torque round trip as seen by the loop), then plain Fast DDS ping-pong with the same sizes,
# and fleet rounds of plain Fast DDS (N keyed states out, N torques back: the floor under
# `nadc up --robots N`, which bench/fleet_bench.sh measures), one sample per robot and batched
# as nadc's lockstep sends them.
# Usage: dds_bench.sh BIN_DIR
set -eu
BIN=$1
DOMAIN=$(( $$ % 200 + 20 ))
WORK=$(mktemp -d /tmp/nadc_dds_bench.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
echo "== in-process (nadc sim, paper scenario, adaptive)"
"$BIN/nadc" sim --controller adaptive | grep "simulated"
echo "== lockstep DDS (nadc up, paper scenario 180 s, adaptive; wall time includes start-up and discovery)"
start=$(date +%s.%N)
timeout 120 "$BIN/nadc" up --controller adaptive --domain "$DOMAIN" --quiet --out "$WORK/up" \
  | grep -E "over DDS|round trip"
end=$(date +%s.%N)
python3 -c "print(f'nadc up total, process start to exit: {$end - $start:.2f} s')"
echo "== plain Fast DDS ping-pong"
timeout 120 "$BIN/nadc_dds_pingpong" "$((DOMAIN + 1))" 5000
echo "== plain Fast DDS fleet rounds"
timeout 120 "$BIN/nadc_dds_pingpong" "$((DOMAIN + 2))" 2000 "" 10
timeout 120 "$BIN/nadc_dds_pingpong" "$((DOMAIN + 3))" 200 "" 100
echo "== plain Fast DDS fleet rounds, batched (one sample of N states out, one of N torques back)"
timeout 120 "$BIN/nadc_dds_pingpong" "$((DOMAIN + 4))" 2000 "" 10 batched
timeout 120 "$BIN/nadc_dds_pingpong" "$((DOMAIN + 5))" 2000 "" 100 batched
timeout 120 "$BIN/nadc_dds_pingpong" "$((DOMAIN + 6))" 1000 "" 256 batched
