#!/bin/sh
# The fleet benchmark, realtime (run inside tests/support/netns_run.sh; `cmake --build build
# --target fleet_realtime_bench` does): for each fleet size N, `nadc up --robots N --mode
# realtime` for DURATION s at 20 Hz, and what it held:
#   stale %       the plant's stale intervals (no usable command in time) of all N x steps
#   late          commands that came after their deadline (counted by the plant)
#   p50/p99 ms    state -> torque round trip, as the recorder saw it
#   CPU us/step   per robot-step, of each service in the steady run (/proc/PID/stat read twice,
#                 DURATION/4 after the launch and about 1.5 s before the end, over the
#                 robot-steps between):
#                 plant, planner, controller, monitor, and nadc up's recorder
#   bytes/step    loopback bytes of the whole system per robot-step
#   RSS MB        peak resident memory (VmHWM) of every process, summed (read at the second
#                 reading, then every 0.5 s once the plant has finished)
# The largest N with stale < 0.1 % is the fleet one controller serves at 20 Hz here. While the
# plant runs, the bench reads /proc twice and otherwise sleeps: it polled every second before
# (about 20 short processes a second: pgrep, sed, cat, awk), and that load of its own made stale
# intervals (200 robots, 60 s: 0.256 % stale polling, 0 in 3 runs of nadc up alone).
# Usage: fleet_realtime_bench.sh BIN_DIR [DURATION_S] [N ...]   (default: 60 s; N = 100 200)
#   NADC_BENCH_SET="KEY=VALUE ..." adds `--set KEY=VALUE` to nadc up (e.g.
#   diagnostics.every_n_steps=10)
set -eu
BIN=$1
DURATION=${2:-60}
shift $(( $# >= 2 ? 2 : 1 ))
SIZES=${*:-100 200}
DOMAIN=$(( $$ % 200 + 20 ))
WORK=$(mktemp -d /tmp/nadc_fleet_rt_bench.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
SETS=""
for kv in ${NADC_BENCH_SET:-}; do SETS="$SETS --set $kv"; done
STEPS=$(awk -v d="$DURATION" 'BEGIN { printf "%d", d / 0.05 + 0.5 }')
[ "$DURATION" -ge 8 ] || { echo "fleet_realtime_bench.sh: DURATION_S $DURATION: at least 8" >&2; exit 2; }
FIRST=$((DURATION / 4))  # s from the launch to the first CPU reading
# CPU seconds (utime + stime) of each nadc process, and the time of the reading, into $1.
cpu_now() {
  for p in $(pgrep '^nadc' || true); do
    cat "/proc/$p/comm" "/proc/$p/stat" 2>/dev/null | tr '\n' ' '
    echo
  done | awk -v t="$(date +%s.%N)" 'NF > 16 { print $1, $15 + $16, t }' >"$1"
}
# Peak resident memory (VmHWM) of each nadc process, appended to $WORK/rss.
rss_now() {
  for p in $(pgrep '^nadc' || true); do
    hwm=$(sed -n 's/^VmHWM:[[:space:]]*\([0-9]*\) kB/\1/p' "/proc/$p/status" 2>/dev/null || true)
    [ -z "$hwm" ] || echo "$p $hwm" >>"$WORK/rss"
  done
}
# /proc/net/dev is the reader's own namespace (sysfs shows the one it was mounted in)
lo_bytes() { awk '/^ *lo:/ { sub(/^ *lo:/, ""); print $9 }' /proc/net/dev; }
printf '%6s %8s %6s %8s %8s %36s %11s %8s\n' N "stale %" late "p50 ms" "p99 ms" \
  "CPU us/step plant/plan/ctrl/mon/rec" "bytes/step" "RSS MB"
for N in $SIZES; do
  bytes0=$(lo_bytes)
  timeout $((DURATION * 4 + 300)) "$BIN/nadc" up --robots "$N" --mode realtime \
    --duration "$DURATION" --controller adaptive --domain "$DOMAIN" --quiet \
    --out "$WORK/out" --no-robot-figures $SETS >"$WORK/up.txt" 2>&1 &
  up=$!
  sleep "$FIRST"
  cpu_now "$WORK/cpu0"
  sleep $((DURATION - FIRST))  # nadc up's start-up (discovery) before the plant's start: > 1 s
  cpu_now "$WORK/cpu1"
  : >"$WORK/rss"
  rss_now
  # Once the plant has finished polling no longer costs the run: the recorder's peak (writing
  # the outputs) comes after. tail --pid waits without starting a process a second.
  plant_pid=$(pgrep -x nadc-plant || true)
  [ -z "$plant_pid" ] || tail --pid="$plant_pid" -f /dev/null
  while kill -0 "$up" 2>/dev/null; do
    rss_now
    sleep 0.5
  done
  wait "$up" || { tail -n 30 "$WORK/up.txt"; exit 1; }
  bytes=$(( $(lo_bytes) - bytes0 ))
  plant_log="$WORK/out/logs/nadc-plant.log"
  stale=$(sed -n 's/.*run finished at step [0-9]* (stale intervals \([0-9]*\), late commands \([0-9]*\),.*/\1 \2/p' \
    "$plant_log" | awk '{ s += $1; l += $2 } END { print s + 0, l + 0 }')
  rt=$(sed -n 's/^state -> torque round trip: p50 \([0-9.]*\) us, p99 \([0-9.]*\) us.*/\1 \2/p' "$WORK/up.txt")
  [ -n "$rt" ] || rt="nan nan"
  cpu=$(awk -v n="$N" -v hz="$(getconf CLK_TCK)" '
    FNR == 1 { f++ }
    { name = $1; sub(/^nadc-/, "", name); c[f, name] += $2 / hz; t[f] = $3 }
    END { steps = n * 20 * (t[2] - t[1])  # 20 Hz
          split("plant planner controller monitor nadc", svc, " ")
          for (i = 1; i <= 5; i++)
            printf "%s%.0f", (i > 1 ? "/" : ""), (c[2, svc[i]] - c[1, svc[i]]) * 1e6 / steps }' \
    "$WORK/cpu0" "$WORK/cpu1")
  [ -n "$cpu" ] || cpu=-
  rss=$(awk '{ m[$1] = $2 } END { for (p in m) s += m[p]; printf "%.0f", s / 1024 }' "$WORK/rss")
  echo "$N $stale $rt $cpu $bytes $rss" | awk -v steps="$STEPS" '{
    printf "%6d %8.3f %6d %8.1f %8.1f %36s %11.0f %8s\n", $1, 100 * $2 / ($1 * steps), $3,
           $4 / 1000, $5 / 1000, $6, $7 / ($1 * steps), $8 }'
  rm -rf "$WORK/out"
done
