#!/usr/bin/env bash
# fault/dds test: the plant is killed (SIGKILL) in a realtime run and a new plant of the same
# robot starts 2 s later. The new plant is a new run: its k starts again from 0 (positive
# control: k went backwards), from the scenario's initial pose. The others re-match and serve
# it: the controller (a new RobotState writer is a new run: per-run state reset, the estimator's
# ŵ and P kept, its one-step history forgotten), the planner (references again from the new k).
# Asserted: the loop closes again and every later step has its own reference (missing_reference
# flat), tracking converges to what it was before the kill, and the new plant never applies a
# command older than the deadline — from its own log (it measures the age of every command it
# applies) and from the wire (the newest command it had at each late step).
source "$(dirname "$0")/../support/lib.sh"
enter_private_netns "$@"
setup_work
deadline_s=0.1

start_services
start_watch 30
start_plant
wait_states 120 60
t_kill=$(mono_ns)
kill -KILL "${pid[plant]}"
wait "${wrapper[plant]}" 2>/dev/null || true
sleep 2
t_restart=$(mono_ns)
# The same 4 RobotState readers (controller, planner, monitor, watch) are still there.
start_service plant2 nadc-plant --robot-id 1 --wait-readers 4
sleep 10
t_end=$(mono_ns)
stop_and_check plant2

log="$work/logs/watch.log"
# Re-match: from the restart to the first command answering a state of the new run.
rematch=$(awk -v t="$t_restart" '$1 == "S" && $9 > t && first == "" { first = $3 }
  $1 == "T" && $6 > t { printf "first_new_k=%d rematch_ms=%.0f\n", first, ($2 - t) / 1e6; exit }' "$log")
echo "restarted plant: $rematch"
check "the new plant's k starts over (first k $(field first_new_k "$rematch")) and the controller answers it within 10 s ($(field rematch_ms "$rematch") ms)" \
  awk -v k="$(field first_new_k "$rematch")" -v ms="$(field rematch_ms "$rematch")" \
  'BEGIN { exit !(k == 0 && ms != "" && ms < 10000) }'
check "the controller started a new run and kept its estimator" log_has controller 'new plant run from k = 0, estimator kept'
check "the planner publishes the new run's references" log_has planner 'new plant run from k = 0'

# The new run repeats the scenario from k = 0: its tracking is compared with the first run's
# over the same steps (both before the scenario's disturbance at t = 10 s, k = 200).
k_from=40 k_to=110
before=$(python3 "$analyse" diag "$log" --to-ns "$t_kill" --from-k $k_from --to-k $k_to)
same=$(python3 "$analyse" diag "$log" --from-ns "$t_restart" --from-k $k_from --to-k $k_to)
# The first new steps may use the newest reference while the planner catches up; from 2 s on
# every step must have its own.
after=$(python3 "$analyse" diag "$log" --from-ns $((t_restart + 2000000000)) --to-ns "$t_end")
echo "first run, steps $k_from..$k_to: $before"
echo "new run, same steps:   $same"
echo "new run from 2 s:      $after"
check "every step of the new run has its reference (missing +$(field missing "$after"))" \
  test "$(field missing "$after")" -eq 0
# Over 70 steps the error's maximum is set by the sampling noise (sigma_xy 1 mm per axis: about
# 3.5 sigma * sqrt(2) = 5 mm) and by the loop; the warm estimator must not do worse than the
# cold one did: at most twice the first run's maximum plus that noise maximum.
check "tracking of the new run ($(field error_max "$same") m) as in the first run ($(field error_max "$before") m) over steps $k_from..$k_to" \
  awk -v a="$(field error_max "$same")" -v b="$(field error_max "$before")" 'BEGIN { exit !(a != "" && a <= 2 * b + 0.005) }'
check "no command older than the deadline applied by the new plant (wire)" \
  python3 "$analyse" resume "$log" --deadline-s $deadline_s --from-ns "$t_restart"
ages=$(log_has plant2 'applied commands')
check "the new plant's own count: every applied command younger than the deadline" \
  awk -v l="$ages" 'BEGIN { print l; n = split(l, w, " ");
    for (i = 1; i <= n; i++) { if (w[i] == "commands") c = w[i + 1] + 0; if (w[i] == "max") m = w[i + 1] + 0 }
    exit !(c >= 150 && m <= 1e3 * '"$deadline_s"') }'
for s in controller planner monitor; do
  stop_and_check "$s"
done
finish
