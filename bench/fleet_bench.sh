#!/bin/sh
# The fleet benchmark, lockstep (run inside tests/support/netns_run.sh; `cmake --build build
# --target fleet_bench` does): for each fleet size N, `nadc up --robots N` (4 service
# processes and the recorder) next to the in-process loop (`nadc sim --robots N`):
#   sim steps/s   robot-steps per second of the in-process loop
#   loop steps/s  of the DDS loop: from the plant's "every peer matched, starting" to its last
#                 robot's "run finished" (the plant's log)
#   up steps/s    of the whole command, start-up, discovery and outputs (traces, metrics, no
#                 per-robot figure) included
#   discovery s   from nadc up's start to the plant's start (every peer matched)
#   CPU us/step   user + system CPU of every process, per robot-step (whole command)
#   bytes/step    loopback bytes sent by the whole system, per robot-step (the namespace's lo)
#   RSS MB        the services' and recorder's peak resident memory (VmHWM), summed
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
# /proc/net/dev is the reader's own namespace (sysfs shows the one it was mounted in)
lo_bytes() { awk '/^ *lo:/ { sub(/^ *lo:/, ""); print $9 }' /proc/net/dev; }
# seconds of the day of a log line's [HH:MM:SS.mmm] stamp
stamp_s() { sed -n 's/^\[\([0-9]*\):\([0-9]*\):\([0-9.]*\)\].*/\1 \2 \3/p' | head -n 1 |
  awk '{ printf "%.3f", $1 * 3600 + $2 * 60 + $3 }'; }
printf '%6s %12s %12s %12s %11s %11s %11s %9s\n' N "sim steps/s" "loop steps/s" "up steps/s" \
  "discovery s" "CPU us/step" "bytes/step" "RSS MB"
for N in $SIZES; do
  t0=$(date +%s.%N)
  "$BIN/nadc" sim --robots "$N" --duration "$DURATION" --controller adaptive >/dev/null
  t1=$(date +%s.%N)
  start_of_day=$(date +%H:%M:%S.%N | awk -F: '{ printf "%.3f", $1 * 3600 + $2 * 60 + $3 }')
  bytes0=$(lo_bytes)
  # CPU time of nadc up and every service it waited for (RUSAGE_CHILDREN counts descendants).
  python3 -c 'import resource, subprocess, sys
code = subprocess.run(sys.argv[2:], stdout=open(sys.argv[1], "w"), stderr=subprocess.STDOUT).returncode
r = resource.getrusage(resource.RUSAGE_CHILDREN)
print(r.ru_utime, r.ru_stime)
sys.exit(code)' "$WORK/up.txt" timeout 3600 "$BIN/nadc" up --robots "$N" --duration "$DURATION" \
    --controller adaptive --domain "$DOMAIN" --quiet --out "$WORK/out" --no-robot-figures \
    >"$WORK/cpu" &
  up=$!
  # Peak memory: each process's VmHWM, read while it runs (the last reading counts).
  : >"$WORK/rss"
  while kill -0 "$up" 2>/dev/null; do
    for p in $(pgrep '^nadc' || true); do
      hwm=$(sed -n 's/^VmHWM:[[:space:]]*\([0-9]*\) kB/\1/p' "/proc/$p/status" 2>/dev/null || true)
      [ -z "$hwm" ] || echo "$p $hwm" >>"$WORK/rss"
    done
    sleep 0.5
  done
  wait "$up" || { cat "$WORK/up.txt"; exit 1; }
  t2=$(date +%s.%N)
  bytes=$(( $(lo_bytes) - bytes0 ))
  plant_log="$WORK/out/logs/nadc-plant.log"
  loop0=$(grep 'every peer matched, starting' "$plant_log" | stamp_s)
  loop1=$(grep 'run finished at step' "$plant_log" | tail -n 1 | stamp_s)
  rss=$(awk '{ m[$1] = $2 } END { for (p in m) s += m[p]; printf "%.0f", s / 1024 }' "$WORK/rss")
  awk -v n="$N" -v s="$STEPS" -v t0="$t0" -v t1="$t1" -v t2="$t2" -v cpu="$(cat "$WORK/cpu")" \
    -v l0="$loop0" -v l1="$loop1" -v d0="$start_of_day" -v bytes="$bytes" -v rss="$rss" 'BEGIN {
    split(cpu, c, " "); steps = n * s
    printf "%6d %12.0f %12.0f %12.0f %11.2f %11.1f %11.0f %9s\n", n, steps / (t1 - t0),
           steps / (l1 - l0), steps / (t2 - t1), l0 - d0, (c[1] + c[2]) * 1e6 / steps,
           bytes / steps, rss }'
  rm -rf "$WORK/out"
done
