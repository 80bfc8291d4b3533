#!/bin/sh
# The fleet benchmark (run inside tests/support/netns_run.sh; `cmake --build build --target
# fleet_bench` does): for each fleet size N, the lockstep throughput in robot-steps per second
# of the whole system over DDS (`nadc up --robots N`: 4 service processes; wall time from
# process start to exit, so start-up and discovery are included, and CPU time of every
# process: user + system, per robot-step), next to the in-process loop (`nadc sim --robots N`).
# Usage: fleet_bench.sh BIN_DIR [DURATION_S] [N ...]   (default: 20 s; N = 1 10 100)
set -eu
BIN=$1
DURATION=${2:-20}
shift $(( $# >= 2 ? 2 : 1 ))
SIZES=${*:-1 10 100}
DOMAIN=$(( $$ % 200 + 20 ))
WORK=$(mktemp -d /tmp/nadc_fleet_bench.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
STEPS=$(awk -v d="$DURATION" 'BEGIN { printf "%d", d / 0.05 + 1.5 }')  # rows k = 0..n
printf '%6s %14s %14s %12s %14s\n' N "sim steps/s" "up steps/s" "up wall s" "up CPU us/step"
for N in $SIZES; do
  t0=$(date +%s.%N)
  "$BIN/nadc" sim --robots "$N" --duration "$DURATION" --controller adaptive >/dev/null
  t1=$(date +%s.%N)
  # CPU time of nadc up and every service it waited for (RUSAGE_CHILDREN counts descendants).
  python3 -c 'import resource, subprocess, sys
code = subprocess.run(sys.argv[2:], stdout=open(sys.argv[1], "w"), stderr=subprocess.STDOUT).returncode
r = resource.getrusage(resource.RUSAGE_CHILDREN)
print(r.ru_utime, r.ru_stime)
sys.exit(code)' "$WORK/up.txt" timeout 1800 "$BIN/nadc" up --robots "$N" --duration "$DURATION" \
    --controller adaptive --domain "$DOMAIN" --quiet >"$WORK/cpu" || { cat "$WORK/up.txt"; exit 1; }
  t2=$(date +%s.%N)
  awk -v n="$N" -v s="$STEPS" -v t0="$t0" -v t1="$t1" -v t2="$t2" -v cpu="$(cat "$WORK/cpu")" 'BEGIN {
    split(cpu, c, " "); steps = n * s
    printf "%6d %14.0f %14.0f %12.2f %14.1f\n", n, steps / (t1 - t0), steps / (t2 - t1), t2 - t1,
           (c[1] + c[2]) * 1e6 / steps }'
done
