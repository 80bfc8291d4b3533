#!/usr/bin/env bash
# fault/dds test: the controller stops answering in realtime mode — killed (SIGKILL) or stuck
# while its process lives (SIGSTOP, then SIGCONT). Asserted from RobotState (applied torque,
# stale counter) and WheelTorque seen by a probe on the plant's steady clock:
#   - the plant applies zero torque within one deadline (timing.deadline_s) of the last command
#     (plus one sampling period: the plant decides once per period) and keeps it at zero;
#   - stale_intervals counts every stopped interval; the plant keeps sampling;
#   - the monitor reports the controller FAULT, and counts deadline misses (first) and the
#     liveliness loss (after the 1 s lease) separately;
#   - SIGCONT: the loop resumes and no command answering a state older than the deadline is
#     applied; the robot goes on from where it is on its plan (the planner set the plan's clock
#     while the plant braked): the controller's tracking error over the 3 s from the resume stays
#     under the error the monitor calls DEGRADED (health.tracking_error_degraded_m). Before the
#     plan clock it chased the plan that had run on for the 4 s: 3.9 m, at saturated torque.
# Usage: command_timeout_test.sh kill|stop
source "$(dirname "$0")/../support/lib.sh"
enter_private_netns "$@"
kind=${1:?usage: $0 kill|stop}
setup_work
deadline_s=0.1 period_s=0.05 signal_at_s=8

start_services
if [ "$kind" = kill ]; then
  start_watch 12 --signal "$signal_at_s:KILL:${pid[controller]}"
else
  start_watch 15 --signal "$signal_at_s:STOP:${pid[controller]}" \
    --signal "$((signal_at_s + 4)):CONT:${pid[controller]}"
fi
start_plant
wait "$watch_pid" || { echo "FATAL: watch probe failed"; tail -5 "$work/logs/"*; exit 1; }

check "time to safe stop after SIG${kind^^} of the controller" \
  python3 "$analyse" safe_stop "$work/logs/watch.log" --deadline-s $deadline_s --period-s $period_s
check "health after SIG${kind^^} of the controller" \
  python3 "$analyse" health "$work/logs/watch.log"
if [ "$kind" = stop ]; then
  check "resume after SIGCONT" python3 "$analyse" resume "$work/logs/watch.log" --deadline-s $deadline_s
  check "rejoin after SIGCONT" python3 "$analyse" rejoin "$work/logs/watch.log" --after-s 3 \
    --threshold-m "$("$NADC_BIN_DIR/nadc" scenario | awk '$1 == "tracking_error_degraded_m:" { print $2 }')"
fi
check "every torque the plant applied was finite" python3 "$analyse" finite "$work/logs/watch.log"
if [ "$kind" = stop ]; then  # the same controller (the same DDS writer) resumes: not a new owner
  check "the monitor saw no owner change (the stopped controller resumed)" \
    bash -c "! grep -q 'owner change' '$work/logs/monitor.log'"
fi

# The survivors stop cleanly.
for s in plant planner monitor $([ "$kind" = stop ] && echo controller); do
  stop_and_check "$s"
done
[ "$kind" = kill ] && { wait "${wrapper[controller]}" 2>/dev/null || true; }
check "the plant logged its stale intervals" log_has plant 'stale intervals [1-9]'
finish
