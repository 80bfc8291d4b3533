#!/usr/bin/env bash
# fleet test (realtime): `nadc up --robots N --mode realtime` (default 100 robots, 20 s) holds
# the 20 Hz loop of every robot with 4 service processes:
#   - every robot keeps tracking: its RMS error over [5 s, end] is within 2x that of the
#     one-robot realtime run of the same scenario (`nadc up --mode realtime`, robot 1); at a
#     load above the core count the fleet's median within 2x, each robot within 5x
#   - stale intervals: none on an idle machine; at a load above the core count a few are
#     scheduling, as in realtime_tracking.sh: 2 % of the fleet's intervals
#   - the monitor's /metrics has every robot's diagnostics while the fleet runs
# Before a controller answered only a robot's newest state, a backlog of states made every
# answer late and 100 robots failed here (98 % of the intervals stale).
# Usage: fleet_realtime_test.sh BIN_DIR [ROBOTS] [DURATION_S]
source "$(dirname "$0")/../support/lib.sh"
enter_private_netns "$@"
setup_work
robots=${2:-100} duration=${3:-20}
steps=$(awk -v d="$duration" 'BEGIN { printf "%d", d / 0.05 + 0.5 }')

# rms_over_5_end TRACE: the RMS of err_norm over the rows with t >= 5 s.
rms_over_5_end() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    $c["t"] >= 5 { s += $c["err_norm"] ^ 2; n++ } END { if (n) printf "%.6g\n", sqrt(s / n) }' "$1"
}

timeout 300 $(weighted) "$NADC_BIN_DIR/nadc" up --mode realtime --duration "$duration" \
  --controller adaptive --domain "$domain" --quiet --out "$work/logs/one" >"$work/one.txt" 2>&1 || {
  cat "$work/one.txt"; fail "nadc up --mode realtime (one robot) failed"; }
one_rms=$(rms_over_5_end "$work/logs/one/trace_adaptive.csv")
[ -n "$one_rms" ] || fail "no RMS error of the one-robot run in $work/logs/one/trace_adaptive.csv"
echo "  one robot, realtime: RMS error over [5, $duration] s $one_rms m"

timeout 600 $(weighted) "$NADC_BIN_DIR/nadc" up --robots "$robots" --mode realtime \
  --duration "$duration" --controller adaptive --domain "$domain" --quiet --out "$work/logs/up" --no-robot-figures \
  >"$work/up.txt" 2>&1 &
up_pid=$!
children+=($up_pid)
# While the fleet runs (after its start-up): every robot's series on the monitor's /metrics.
metrics_robots=0
for _ in $(seq 1 120); do
  sleep 0.5
  curl -s --max-time 2 http://127.0.0.1:9464/metrics >"$work/metrics.txt" 2>/dev/null || continue
  metrics_robots=$(grep -c '^nadc_diagnostics_samples_total{robot=' "$work/metrics.txt" || true)
  [ "$metrics_robots" -lt "$robots" ] || break
done
up_code=0
wait "$up_pid" || up_code=$?
[ "$up_code" -eq 0 ] || { cat "$work/up.txt"; tail -n 20 "$work"/logs/up/logs/*.log; fail "nadc up --robots $robots --mode realtime failed (exit $up_code)"; }
grep -E '^(ran |state -> torque)' "$work/up.txt" | sed 's/^/  /'
check "the monitor's /metrics had the diagnostics of all $robots robots while they ran ($metrics_robots)" \
  test "$metrics_robots" -eq "$robots"
check "4 service processes served $robots robots" test "$(ls "$work/logs/up/logs" | wc -l)" -eq 4
check "the plant process ran every robot to its last step" \
  test "$(grep -c "run finished at step $steps " "$work/logs/up/logs/nadc-plant.log")" -eq "$robots"

load=$(cut -d' ' -f1 /proc/loadavg)
stale=$(sed -n 's/.*run finished at step [0-9]* (stale intervals \([0-9]*\),.*/\1/p' \
  "$work/logs/up/logs/nadc-plant.log" | awk '{ s += $1 } END { print s + 0 }')
allowed=0
awk -v l="$load" -v c="$(nproc)" 'BEGIN { exit !(l >= c) }' && allowed=$((robots * steps / 50))
check "stale intervals: $stale of $((robots * steps)) (allowed $allowed at load $load)" \
  test "$stale" -le "$allowed"

for i in $(seq 1 "$robots"); do
  f="$work/logs/up/robot_$i/trace_adaptive.csv"
  [ ! -s "$f" ] || echo "$i $(rms_over_5_end "$f")"
done >"$work/logs/fleet_rms.txt"
check "every robot has its RMS error over [5, $duration] s" \
  test "$(wc -l <"$work/logs/fleet_rms.txt")" -eq "$robots"
# Idle: every robot within 2x. Loaded (load >= cores): the late and braked intervals that
# scheduling causes fall on the robots served last in each period (the highest ids), so the
# fleet's median stays within 2x and each robot within 5x (measured 3.4x at load 3.6 under
# stress-ng --cpu 2).
factor=2
[ "$allowed" -eq 0 ] || factor=5
median=$(sort -k2 -g "$work/logs/fleet_rms.txt" | awk '{ v[NR] = $2 } END { print v[int((NR + 1) / 2)] }')
check "the fleet's median RMS error $median m is within 2x the one-robot run's" \
  awk -v m="$median" -v one="$one_rms" 'BEGIN { exit !(m <= 2 * one) }'
worse=$(awk -v one="$one_rms" -v f="$factor" '$2 > f * one { printf "%d (%.4g m) ", $1, $2 }' "$work/logs/fleet_rms.txt")
summary=$(sort -k2 -g "$work/logs/fleet_rms.txt" | awk '{ v[NR] = $2 } END {
  printf "median %.4g m, worst %.4g m", v[int((NR + 1) / 2)], v[NR] }')
check "every robot tracks within ${factor}x the one-robot run's $one_rms m ($summary; worse: ${worse:-none})" \
  test -z "$worse"
finish
