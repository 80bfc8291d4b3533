#!/usr/bin/env bash
# fault/dds test: the hot standby. A realtime paper run of two robots in one plant process:
#   robot 1: the primary (ownership strength 100) and a warm standby (`--standby`, 50, shard 1/2
#     = robot 1 only) learn from the same RobotStates (with the torque the plant applied);
#   robot 2: the primary only; the positive control.
# At t = 60 s the primary is SIGKILLed (kill) or SIGSTOPped (stop); at once a COLD standby
# (shard 0/2 = robot 2) is started for robot 2, as if no standby had been running.
# Asserted (watch probe of robot 1, `nadc record` traces, the in-process run as the
# uninterrupted reference, since a realtime run without a stale interval computes the same):
#   - robot 1's commands pass to the standby within the liveliness lease (1 s): at most
#     lease / T = 20 intervals with a stale or zero torque;
#   - the standby had learned: robot 1's RMS Kalman innovation |i_k| over the 20 s after the
#     switch is within 25 % of the uninterrupted run's over the same window, and so is its RMS
#     tracking error. The tracking error is judged only when the machine let that window run
#     (at most 1 % stale intervals in it): a stall of a loaded machine brakes the robot and
#     moves its tracking error 10x (seen here: 20 stale intervals in 20 s during a parallel
#     build), while the innovation, the estimator's own error, hardly moves;
#   - positive control: robot 2's (cold standby) innovation is not within that bound, so the
#     check can fail; before the signal both robots' innovations are (control of the
#     comparison);
#   - the monitor names the owner: robot 1's last owner change goes to the strength-50 standby,
#     in its log and on /metrics (nadc_controller_owner, _owner_strength, _owner_changes_total).
#     An owner that misses its deadline (200 ms, a stall) also passes ownership for a moment
#     (DDS EXCLUSIVE ownership), so the count is at least 1, not exactly 1;
#   - stop only: the primary resumed by SIGCONT takes robot 1 back (strength 100): it kept
#     its estimator and missed only the states of its stop.
# Usage: failover_test.sh kill|stop
source "$(dirname "$0")/../support/lib.sh"
enter_private_netns "$@"
kind=${1:?usage: $0 kill|stop}
setup_work
service_mode=realtime run_s=92
signal_at_s=60 window_s=20 lease_s=1 period_s=0.05 margin=0.25 cont_at_s=84
paper="$NADC_SOURCE_DIR/deploy/scenarios/paper.yaml"
failover="$NADC_SOURCE_DIR/tests/fault/failover.py"

"$NADC_BIN_DIR/nadc" sim --controller adaptive --robots 2 --scenario "$paper" \
  --set timing.duration_s=$run_s --out "$work/reference" >"$work/logs/reference.log" 2>&1 ||
  fail "nadc sim (the uninterrupted reference)"

start_service monitor nadc-monitor --scenario "$paper" --http 127.0.0.1:0 --publish-period 0.2
start_service primary nadc-controller --scenario "$paper"
start_service standby nadc-controller --scenario "$paper" --standby --shard 1/2
start_service planner nadc-planner --scenario "$paper" --robots 1-2 --wait-readers 4
timeout --kill-after=5 "$child_timeout_s" $(weighted) "$NADC_BIN_DIR/nadc" record --profile "$profile" \
  --domain "$domain" --out "$work/rec" >"$work/logs/record.log" 2>&1 &
recorder=$!
children+=($!)
wait_for_log standby 'controller ready' 30 || fail "the standby did not start"
wait_for_log record 'recording every nadc topic' 30 || fail "the recorder did not start"
start_watch $((run_s + 5)) --signal "$signal_at_s:${kind^^}:${pid[primary]}" \
  $([ "$kind" = stop ] && echo --signal "$cont_at_s:CONT:${pid[primary]}")
# RobotState readers: primary, standby (its shard's filter), planner, monitor, recorder, watch.
start_service plant nadc-plant --scenario "$paper" --robots 1-2 --wait-readers 6

# The signal, then the cold standby of robot 2 at once.
signalled() { grep -q '^K ' "$work/logs/watch.log"; }
wait_until $((signal_at_s + 60)) signalled || fail "the watch probe never signalled the primary"
start_service cold nadc-controller --scenario "$paper" --standby --shard 0/2
wait_until $((run_s + 60)) bash -c "[ \$(grep -c 'run finished at step' '$work/logs/plant.log') -eq 2 ]" ||
  fail "the plant did not finish its 2 robots"
metrics=$(python3 -c 'import sys, urllib.request
print(urllib.request.urlopen(f"http://127.0.0.1:{sys.argv[1]}/metrics", timeout=10).read().decode())' \
  "$(sed -n 's/.*HTTP on 127.0.0.1:\([0-9]*\).*/\1/p' "$work/logs/monitor.log")") ||
  fail "no /metrics from the monitor"
kill -INT "$recorder"
wait "$recorder" || true
wait "$watch_pid" || true
cp "$work/rec/trace_robot1.csv" "$work/logs/trace_robot1.csv" 2>/dev/null || true
cp "$work/rec/trace_robot2.csv" "$work/logs/trace_robot2.csv" 2>/dev/null || true

signal_t=$(awk '$1 == "K" && !k { k = $2 } $1 == "S" && !t0 { t0 = $2; s0 = $4 }
  END { printf "%.3f", s0 + (k - t0) / 1e9 }' "$work/logs/watch.log")
echo "the primary was signalled at t = $signal_t s (sim time of robot 1)"
warm=$(python3 "$failover" "$work/logs/watch.log" "$signal_t" "$work/rec/trace_robot1.csv" \
  "$work/reference/robot_1/trace_adaptive.csv" $window_s $lease_s $period_s $margin) ||
  fail "failover.py (robot 1): $warm"
cold=$(python3 "$failover" "$work/logs/watch.log" "$signal_t" "$work/rec/trace_robot2.csv" \
  "$work/reference/robot_2/trace_adaptive.csv" $window_s $lease_s $period_s $margin --cold) ||
  fail "failover.py (robot 2): $cold"
echo "robot 1 (warm standby): $warm"
echo "robot 2 (cold standby): $cold"
below() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a <= b) }'; }
both_below() { below "$1" "$3" && below "$2" "$3"; }

check "robot 1: the standby owns its commands within the lease: $(field gap "$warm") intervals stale or braked <= $(field gap_limit "$warm") (lease / T)" \
  test "$(field gap "$warm")" -le "$(field gap_limit "$warm")"
check "control: before the signal both robots' estimators match the uninterrupted run's (RMS innovation ratio $(field inn_before_ratio "$warm"), $(field inn_before_ratio "$cold") <= $(field limit "$warm"))" \
  both_below "$(field inn_before_ratio "$warm")" "$(field inn_before_ratio "$cold")" "$(field limit "$warm")"
check "robot 1 (warm standby): RMS innovation $(field inn_after "$warm") N m over the $window_s s after the switch, $(field inn_ratio "$warm") x the uninterrupted run's <= $(field limit "$warm")" \
  below "$(field inn_ratio "$warm")" "$(field limit "$warm")"
check "positive control: robot 2 (cold standby) RMS innovation $(field inn_after "$cold") N m, $(field inn_ratio "$cold") x the uninterrupted run's > $(field limit "$cold")" \
  fails below "$(field inn_ratio "$cold")" "$(field limit "$cold")"
steps=$(awk -v w=$window_s -v T=$period_s 'BEGIN { printf "%d", w / T / 100 }')
if [ "$(field stale_after "$warm")" -le "$steps" ]; then
  check "robot 1 (warm standby): RMS tracking error $(field after "$warm") m over the $window_s s after the switch, $(field ratio "$warm") x the uninterrupted run's $(field ref_after "$warm") m <= $(field limit "$warm")" \
    below "$(field ratio "$warm")" "$(field limit "$warm")"
else
  echo "NOT JUDGED  robot 1's tracking error after the switch: $(field stale_after "$warm") stale intervals in the window (> $steps: the machine stalled the loop), ratio $(field ratio "$warm")"
fi
check "positive control: robot 2 (cold standby) RMS tracking error $(field after "$cold") m, $(field ratio "$cold") x the uninterrupted run's > $(field limit "$cold")" \
  fails below "$(field ratio "$cold")" "$(field limit "$cold")"

last_owner() { grep "robot $1: its commands come from another controller" "$work/logs/monitor.log" | tail -1; }
metric() { sed -n "s/^$1{robot=\"$2\"[^}]*} \(.*\)/\1/p" <<<"$metrics" | head -1; }
if [ "$kind" = kill ]; then
  check "the monitor logged robot 1's last owner change: to the standby (strength 50)" \
    grep -q -E 'writer [0-9a-f]+, strength=50 .*owner change [1-9][0-9]*$' <<<"$(last_owner 1)"
  check "/metrics: robot 1 is owned by the standby (strength $(metric nadc_controller_owner_strength 1)), after $(metric nadc_controller_owner_changes_total 1) owner changes (>= 1)" \
    test "$(metric nadc_controller_owner_strength 1)" = 50 -a "$(metric nadc_controller_owner_changes_total 1)" -ge 1
  check "/metrics: nadc_controller_owner names robot 1's owner" \
    grep -q '^nadc_controller_owner{robot="1",writer="[0-9a-f]*",controller="strength=50 host=.* pid=[0-9]*"} 1$' <<<"$metrics"
else
  check "the primary resumed by SIGCONT owns robot 1 again: the last owner change is to strength 100" \
    grep -q -E 'writer [0-9a-f]+, strength=100 .*owner change [2-9][0-9]*$' <<<"$(last_owner 1)"
  check "/metrics: robot 1 is owned by the primary again (strength $(metric nadc_controller_owner_strength 1)), after $(metric nadc_controller_owner_changes_total 1) owner changes (>= 2)" \
    test "$(metric nadc_controller_owner_strength 1)" = 100 -a "$(metric nadc_controller_owner_changes_total 1)" -ge 2
fi
check "every torque the plant applied to robot 1 was finite" python3 "$analyse" finite "$work/logs/watch.log"

for s in plant planner monitor standby cold $([ "$kind" = stop ] && echo primary); do
  stop_and_check "$s"
done
[ "$kind" = kill ] && { wait "${wrapper[primary]}" 2>/dev/null || true; }
finish
