#!/usr/bin/env bash
# fault/dds test: the hot standby. A realtime paper run of two robots in one plant process:
#   robot 1: the primary (ownership strength 100) and a warm standby (`--standby`, 50, shard 1/2
#     = robot 1 only) learn from the same RobotStates (with the torque the plant applied);
#   robot 2: the primary only; the positive control.
# At t = 60 s the primary is SIGKILLed (kill) or SIGSTOPped (stop); 1 s later a COLD controller
# (shard 0/2 = robot 2) is started for robot 2, as a supervisor restarts a controller when no
# standby runs (a restart takes seconds; 1 s is generous).
# Asserted (watch probe of robot 1, `nadc record` traces, the in-process run as the
# uninterrupted reference, since a realtime run without a stale interval computes the same):
#   - robot 1's commands pass to the standby within the liveliness lease (1 s): at most
#     lease / T = 20 intervals with a stale or zero torque;
#   - the standby had learned: robot 1's RMS tracking error over the 20 s after the switch is
#     within 25 % of the uninterrupted run's over the same window; positive control: robot 2's
#     (no standby: braked for 1 s, then a cold controller) is not (measured 18-29x), so the
#     check can fail. The braking is most of that: a cold controller started within 0.15 s
#     of the signal (a CI run, before the 1 s wait) tracked at 1.19x over the same 20 s,
#     since a cold estimator relearns the paper's robot within seconds; the standby's worth
#     is the robot that never stops. A window is judged only
#     when the machine let it run: no command late or missing in it. A stall of a loaded
#     machine brakes the robot and moves its tracking error: 20 stale intervals in 20 s during
#     a parallel build, 10x; a few late commands while images built, 1.37x. A window not judged
#     says so, with its count. (The Kalman
#     innovation does not tell a cold estimator from a warm one: a cold one's large P fits
#     each sample, its innovation was 0.5-0.8x the uninterrupted run's.)
#   - the monitor names the owner: robot 1's last owner change goes to the strength-50 standby,
#     in its log and on /metrics (nadc_controller_owner, _owner_strength, _owner_changes_total).
#     An owner that misses its deadline (200 ms, a stall) also passes ownership for a moment
#     (DDS EXCLUSIVE ownership), so the count is at least 1, not exactly 1;
#   - the primary comes back and takes robot 1 back (strength 100). kill: a new primary is
#     started at t = 84 s on the checkpoint folder it shares with the standby, which kept
#     writing robot 1's state there: it resumes from a checkpoint the standby wrote after the
#     kill, and its tracking over the 10 s after its return is within 25 % of the
#     uninterrupted run's. stop: SIGCONT at t = 84 s; the resumed primary takes the robot back
#     at once with an estimator that missed its stop (it learns from its queued states, then
#     restarts its history at the gap): its tracking after the return is measured and printed
#     (1.20x measured; 2.76x before the controller restarted its history at a gap), not
#     asserted: README "Hot standby".
# Usage: failover_test.sh kill|stop
source "$(dirname "$0")/../support/lib.sh"
enter_private_netns "$@"
kind=${1:?usage: $0 kill|stop}
setup_work
service_mode=realtime run_s=98
signal_at_s=60 window_s=20 lease_s=1 period_s=0.05 margin=0.25 cont_at_s=84
paper="$NADC_SOURCE_DIR/deploy/scenarios/paper.yaml"
failover="$NADC_SOURCE_DIR/tests/fault/failover.py"

"$NADC_BIN_DIR/nadc" sim --controller adaptive --robots 2 --scenario "$paper" \
  --set timing.duration_s=$run_s --out "$work/reference" >"$work/logs/reference.log" 2>&1 ||
  fail "nadc sim (the uninterrupted reference)"

start_service monitor nadc-monitor --scenario "$paper" --http 127.0.0.1:0 --publish-period 0.2
ckpt="$work/checkpoints"  # shared by the primary and the standby (README "Hot standby")
start_service primary nadc-controller --scenario "$paper" --checkpoint-dir "$ckpt"
start_service standby nadc-controller --scenario "$paper" --standby --shard 1/2 --checkpoint-dir "$ckpt"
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
nap 1
start_service cold nadc-controller --scenario "$paper" --standby --shard 0/2
if [ "$kind" = kill ]; then  # the primary's return: a new process on the shared folder
  wait "${wrapper[primary]}" 2>/dev/null || true
  at_k=$(awk -v t=$cont_at_s -v T=$period_s 'BEGIN { printf "%d", t / T }')
  wait_until $((cont_at_s + 30)) bash -c "awk -v k=$at_k '\$1 == \"S\" && \$3 >= k { f = 1 } END { exit !f }' '$work/logs/watch.log'" ||
    fail "robot 1 never reached t = $cont_at_s s"
  start_service primary2 nadc-controller --scenario "$paper" --checkpoint-dir "$ckpt"
fi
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
back=$(python3 "$failover" "$work/logs/watch.log" "$cont_at_s" "$work/rec/trace_robot1.csv" \
  "$work/reference/robot_1/trace_adaptive.csv" 10 $lease_s $period_s $margin) ||
  fail "failover.py (robot 1, the primary's return): $back"
cold=$(python3 "$failover" "$work/logs/watch.log" "$signal_t" "$work/rec/trace_robot2.csv" \
  "$work/reference/robot_2/trace_adaptive.csv" $window_s $lease_s $period_s $margin --cold) ||
  fail "failover.py (robot 2): $cold"
echo "robot 1 (warm standby): $warm"
echo "robot 2 (cold standby): $cold"
below() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a <= b) }'; }
both_below() { below "$1" "$3" && below "$2" "$3"; }

check "robot 1: the standby owns its commands within the lease: $(field gap "$warm") intervals stale or braked <= $(field gap_limit "$warm") (lease / T)" \
  test "$(field gap "$warm")" -le "$(field gap_limit "$warm")"
steps=0  # late or stale intervals a judged window may hold
if [ "$(field stale_before "$warm")" -le "$steps" ]; then
check "control: before the signal both robots track as the uninterrupted run (RMS ratio $(field before_ratio "$warm"), $(field before_ratio "$cold") <= $(field limit "$warm"); $(field stale_before "$warm") stale intervals)" \
  both_below "$(field before_ratio "$warm")" "$(field before_ratio "$cold")" "$(field limit "$warm")"
else
  echo "NOT JUDGED  the control before the signal: $(field stale_before "$warm") late or stale intervals in its window (the machine stalled the loop)"
fi
if [ "$(field stale_after "$warm")" -le "$steps" ]; then
  check "robot 1 (warm standby): RMS tracking error $(field after "$warm") m over the $window_s s after the switch, $(field ratio "$warm") x the uninterrupted run's $(field ref_after "$warm") m <= $(field limit "$warm")" \
    below "$(field ratio "$warm")" "$(field limit "$warm")"
else
  echo "NOT JUDGED  robot 1's tracking error after the switch: $(field stale_after "$warm") late or stale intervals in the window (the machine stalled the loop), ratio $(field ratio "$warm")"
fi
check "positive control: robot 2 (cold standby) RMS tracking error $(field after "$cold") m, $(field ratio "$cold") x the uninterrupted run's > $(field limit "$cold")" \
  fails below "$(field ratio "$cold")" "$(field limit "$cold")"

owner_changes() { grep "robot $1: its commands come from another controller" "$work/logs/monitor.log"; }
metric() { sed -n "s/^$1{robot=\"$2\"[^}]*} \(.*\)/\1/p" <<<"$metrics" | head -1; }
check "the monitor logged robot 1's owner change to the standby (strength 50)" \
  grep -q -E 'writer [0-9a-f]+, strength=50 ' <<<"$(owner_changes 1)"
check "the primary came back and owns robot 1 again: its last owner change is to strength 100" \
  grep -q -E 'writer [0-9a-f]+, strength=100 .*owner change [2-9][0-9]*$' <<<"$(owner_changes 1 | tail -1)"
check "/metrics: robot 1 is owned by the primary (strength $(metric nadc_controller_owner_strength 1)), after $(metric nadc_controller_owner_changes_total 1) owner changes (>= 2)" \
  test "$(metric nadc_controller_owner_strength 1)" = 100 -a "$(metric nadc_controller_owner_changes_total 1)" -ge 2
check "/metrics: nadc_controller_owner names robot 1's owner" \
  grep -q '^nadc_controller_owner{robot="1",writer="[0-9a-f]*",controller="strength=100 host=.* pid=[0-9]*"} 1$' <<<"$metrics"
echo "robot 1 after the primary's return: $back"
if [ "$kind" = kill ] && [ "$(field stale_after "$back")" -le "$steps" ]; then
  check "robot 1: RMS tracking error over the 10 s after the new primary's return $(field ratio "$back") x the uninterrupted run's <= $(field limit "$back")" \
    below "$(field ratio "$back")" "$(field limit "$back")"
else  # stop: measured, not asserted (README "Hot standby": the resumed primary missed its stop)
  echo "MEASURED  robot 1 over the 10 s after the primary's return ($kind): tracking $(field ratio "$back") x, $(field stale_after "$back") stale intervals"
fi
if [ "$kind" = kill ]; then
  resumed_k=$(sed -n 's/.*robot 1: resumed from checkpoint at k = \([0-9]*\).*/\1/p' "$work/logs/primary2.log" | tail -1)
  check "the new primary resumed robot 1 from a checkpoint the standby wrote after the kill (k = ${resumed_k:-none} > $((${signal_at_s%.*} * 20 + 20)))" \
    test "${resumed_k:-0}" -gt $((${signal_at_s%.*} * 20 + 20))
fi
check "every torque the plant applied to robot 1 was finite" python3 "$analyse" finite "$work/logs/watch.log"

for s in plant planner monitor standby cold $([ "$kind" = stop ] && echo primary || echo primary2); do
  stop_and_check "$s"
done
[ "$kind" = kill ] && { wait "${wrapper[primary]}" 2>/dev/null || true; }
finish
