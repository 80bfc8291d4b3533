#!/usr/bin/env bash
# fault/dds test: restart and late join while the realtime loop runs.
#   planner: SIGKILL, a new planner 3 s later. While it is gone the controller runs on the
#     newest reference (EstimatorDiagnostics.missing_reference grows: the positive control);
#     once the new one matched (missing_reference stops growing, within a bound), every step
#     has its reference again (missing_reference flat for 4 s more) and the tracking error
#     converges back to what it was before the kill, within a bound.
#     The scenario's disturbance (t = 10 s) is off: the error after it would be compared with
#     one before it, and its adaptation time depends on the machine's load.
#   monitor: SIGTERM, a new monitor 2 s later (late join): it sees the robot and publishes
#     HealthStatus for every service, OK.
# RobotState k keeps increasing throughout, with no stale interval but the machine's own.
# Every wait is for an event in the watch log (bounded), not a fixed sleep: a loaded machine
# stretches process start-up and discovery, not the assertions.
source "$(dirname "$0")/../support/lib.sh"
enter_private_netns "$@"
setup_work

run_s=150 # the plant's run outlasts every bounded wait below
start_services
start_watch 140
start_plant --set disturbance.payload_enabled=false --set disturbance.fault_enabled=false
wait_states 120 60
t_kill=$(mono_ns)
kill -KILL "${pid[planner]}"
wait "${wrapper[planner]}" 2>/dev/null || true
sleep 3
t_restart=$(mono_ns)
start_service planner2 nadc-planner --robot-id 1 --wait-readers 2
# The new planner re-matched when missing_reference stops growing (flat for 1 s = 20 steps).
# Bound: process start, participant discovery (initial announcements every 0.1 s) and
# endpoint matching on loopback take well under a second idle; 20 s for a loaded machine.
rematch_bound_s=20
rematched() { python3 "$analyse" rematch "$work/logs/watch.log" --from-ns "$t_restart" --hold-s 1; }
wait_until "$rematch_bound_s" rematched || true
rematch=$(rematched) || true
check "the new planner re-matched within $rematch_bound_s s: $rematch" rematched
t_rematch=$(field rematch_ns "$rematch")
t_rematch=${t_rematch:-$t_restart}
# 4 s of the loop on the new planner (80 diagnostics after the re-match).
diags_after() { [ "$(awk -v t="$1" '$1 == "D" && $2 > t { n++ } END { print n + 0 }' "$work/logs/watch.log")" -ge "$2" ]; }
wait_until 30 diags_after "$t_rematch" 80 || true
t_monitor_stop=$(mono_ns)
stop_and_check monitor
sleep 2
t_monitor_start=$(mono_ns)
start_service monitor2 nadc-monitor --http off --publish-period 0.2
# The late-joining monitor's HealthStatus: at least 4 reports of each service, from 2 s after
# its start (publish period 0.2 s: 10 s bound for a loaded machine's start-up).
reports_of_each() {
  awk -v t="$((t_monitor_start + 2000000000))" '$1 == "H" && $2 > t { n[$3]++ }
    END { exit !(n["plant"] > 3 && n["controller"] > 3 && n["planner"] > 3) }' "$work/logs/watch.log"
}
wait_until 20 reports_of_each || true
t_end=$(mono_ns)

before=$(python3 "$analyse" diag "$work/logs/watch.log" --from-ns $((t_kill - 3000000000)) --to-ns "$t_kill")
gap=$(python3 "$analyse" diag "$work/logs/watch.log" --from-ns $((t_kill + 500000000)) --to-ns "$t_restart")
after=$(python3 "$analyse" diag "$work/logs/watch.log" --from-ns "$t_rematch" --to-ns "$t_monitor_stop")
late=$(python3 "$analyse" diag "$work/logs/watch.log" --from-ns $((t_monitor_start + 2000000000)) --to-ns "$t_end")
echo "before the planner kill: $before"
echo "planner gone:            $gap"
echo "new planner:             $after"
echo "new monitor:             $late"
check "positive control: without a planner the controller ran on its newest reference" \
  test "$(field missing "$gap")" -ge 20
check "the new planner re-matched: every step has its reference again (missing +$(field missing "$after"))" \
  test "$(field missing "$after")" -eq 0
# While the planner is gone the reference is frozen and the trajectory runs away (the error
# right after the re-match is the catch-up transient); the loop must converge back: |e| within
# twice its maximum before the kill plus 2 cm, for 1 s without a break. Waited for, up to a
# bound from the Kanayama loop (29)-(31) linearised about the reference: e1 decays at
# k1 = 6 /s; e2, e3 at zeta*omega_n = k3 v_r / 2, slowest where the figure-eight is slowest
# (v_r = a*sqrt(9/2) = 0.30 m/s, a = 1.2/sqrt(73) rad/s): tau = 2 / (k3 v_r) = 1.3 s. The
# frozen reference lets the error grow to at most the distance the reference runs in the
# outage (kill to re-match, 1.2 m/s peak: 3.6 m for 3 s); down to 2 cm takes
# ln(1.2 m/s * outage / 0.02 m) tau (6.9 s for 3 s); twice that for steps lost on a loaded
# machine (a stale interval brakes the robot). Counted from the re-match.
echo "catch-up transient after the new planner: max |e| $(field error_max "$after") m"
threshold=$(awk -v b="$(field error_max "$before")" 'BEGIN { print 2 * b + 0.02 }')
outage_s=$(awk -v a="$t_kill" -v b="$t_rematch" 'BEGIN { printf "%.2f", (b - a) / 1e9 }')
converge_bound_s=$(awk -v o="$outage_s" 'BEGIN { tau = 2 / (5 * 1.2 / sqrt(73) * sqrt(4.5)); printf "%.0f", 2 * log(1.2 * o / 0.02) * tau }')
converged() { python3 "$analyse" converge "$work/logs/watch.log" --from-ns "$t_rematch" --threshold-m "$threshold"; }
wait_until $((converge_bound_s + 2)) converged || true
conv=$(converged) || true
check "tracking error converges back after the planner re-matched: $conv (bound $converge_bound_s s for a $outage_s s outage; $(field error_max "$before") m before the kill)" \
  awk -v t="$(field converged_s "$conv")" -v b="$converge_bound_s" 'BEGIN { exit !(t != "" && t <= b) }'
check "the late-joining monitor reports every service OK" \
  awk -v t="$((t_monitor_start + 2000000000))" '$1 == "H" && $2 > t { n[$3]++; if ($4 != "OK") bad[$3]++ }
    END { for (s in n) printf "%s: %d reports, %d not OK\n", s, n[s], bad[s];
          exit !(n["plant"] > 3 && n["controller"] > 3 && n["planner"] > 3 && !bad["plant"] && !bad["controller"] && !bad["planner"]) }' \
  "$work/logs/watch.log"
# Stale intervals: none caused by the restarts. A controller that waited for the dead planner
# would run stale for the whole outage (60 and more intervals); the machine itself stalls
# every process now and then: with 2 busy processes plus builds (load 15-25) on this 2-core VM
# a nice -10 thread measured one wake-up > 100 ms (the command deadline) per ~15 s. Allowed:
# one per 20 s of run (400 steps).
# The span holds both restarts (120 states, the 3 s outage, 80 diagnostics on the new planner,
# the monitor's restart: >= 300 steps); its length follows the events, so the steps are
# counted against the periods the plant's clock made over it (a fixed 380 was 2 short once).
allowed_stale=$(($(last_k) / 400))
check "RobotState k kept increasing through both restarts, stale intervals <= $allowed_stale (machine stalls)" \
  python3 "$analyse" progress "$work/logs/watch.log" --after-s 0 --min-steps 300 --min-fraction 0.95 \
  --max-stale "$allowed_stale"
for s in plant controller planner2 monitor2; do
  stop_and_check "$s"
done
finish
