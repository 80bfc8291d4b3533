#!/usr/bin/env bash
# fault/dds test: bad input on the real topics, from a probe participant, while the realtime
# loop runs (plant, planner, controller, monitor).
#   malformed: a raw-bytes type registered under each real type name (e.g.
#     "nadc::msg::WheelTorque") publishes bad encapsulation, truncated, header-only, all-0xff
#     payloads, sequence lengths far beyond the payload, and a sequence past its IDL bound, on
#     RobotState, WheelTorque, Reference, EstimatorDiagnostics, PlanRequest, Disturbance;
#   absurd: well-formed samples with NaN/Inf or absurd values (WheelTorque NaN, Inf, 1e12 N m;
#     RobotState at 1e12 m or NaN; Reference NaN/Inf) for robot 1, with k far ahead.
#     WheelTorque is EXCLUSIVE (the hot standby, deploy/profiles/localhost.xml): the rogue's
#     torques at DDS's default strength 0 never reach the plant, the controller's (strength 100)
#     own robot 1; a second rogue at strength 1000 owns robot 1 while it lives, and the plant
#     refuses its torques (zero torque, never a NaN) until it leaves and the controller owns
#     the robot again.
# Asserted: every service stays up, RobotState k keeps increasing, the plant keeps applying the
# controller's (finite) commands, the drops are counted (controller: EstimatorDiagnostics.
# dropped_samples, monitor: HealthStatus.dropped_samples, plant: its exit log line), and
# nothing refused reaches the controller's core (rejected_inputs unchanged).
# Usage: bad_input_test.sh malformed|absurd
source "$(dirname "$0")/../support/lib.sh"
enter_private_netns "$@"
kind=${1:?usage: $0 malformed|absurd}
setup_work
n=20  # samples per topic and mode / per case

start_services
start_watch 30
start_plant
wait_states 80 60  # 4 s of loop: the baseline

if [ "$kind" = malformed ]; then
  run_probe inject raw --count $n --rate-hz 200 \
    --topic nadc/RobotState nadc/WheelTorque nadc/Reference nadc/EstimatorDiagnostics \
    nadc/PlanRequest nadc/Disturbance \
    --mode bad_encap truncated header_only garbage huge_sequence over_bound || true
  # What each service must have refused (a sample counted at least once):
  #   controller reads RobotState, Reference: 4 modes each (all-0xff carries k = -1: refused)
  #   monitor reads RobotState, Reference, WheelTorque, EstimatorDiagnostics (+ huge_sequence)
  min_controller=$((2 * 4 * n)) min_monitor=$((4 * 4 * n + n))
else
  # WheelTorque: plant, monitor, watch; RobotState: controller, planner, monitor, watch;
  # Reference: controller, monitor.
  run_probe inject rogue --count $n --rate-hz 100 --readers 3 4 2 --case torque_nan torque_inf torque_huge \
    state_huge state_nan reference_nan reference_inf || true
  # The monitor's WheelTorque reader is EXCLUSIVE too: the weaker rogue's torques are dropped.
  min_controller=$((4 * n)) min_monitor=$((4 * n))
fi
cat "$work/logs/inject.log"
grep -q '^mark end' "$work/logs/inject.log" || { echo "FATAL: the probe did not inject"; exit 1; }
sleep 3

for s in controller planner monitor plant; do
  check "$s is still running after the $kind samples" alive "${pid[$s]}"
done
end_s=$(awk '$1 == "S" { if (!t0) t0 = $9; t = $9 } END { printf "%.1f", (t - t0) / 1e9 - 2.5 }' \
  "$work/logs/watch.log")
check "the loop goes on after the $kind samples" \
  python3 "$analyse" progress "$work/logs/watch.log" --after-s "$end_s" --min-steps 40 --max-stale 2
check "the drops are counted and the loop kept its commands" \
  python3 "$analyse" counters "$work/logs/watch.log" --marks "$work/logs/inject.log" \
  --min-controller $min_controller --min-monitor $min_monitor --max-stale 3
if [ "$kind" = absurd ]; then
  # A rogue stronger than the controller owns robot 1 while it lives: its absurd torques are
  # refused by the plant (counted at its exit, below), which brakes; once it has left, the
  # controller's commands own the robot again.
  run_probe inject_strong --torque-strength 1000 rogue --count $n --rate-hz 100 --readers 3 4 2 \
    --case torque_nan torque_inf torque_huge || true
  grep -q '^mark end' "$work/logs/inject_strong.log" || { echo "FATAL: the strong rogue did not inject"; exit 1; }
  sleep 3
  end_s=$(awk '$1 == "S" { if (!t0) t0 = $9; t = $9 } END { printf "%.1f", (t - t0) / 1e9 - 2.5 }' \
    "$work/logs/watch.log")
  check "the loop goes on once the stronger rogue has left" \
    python3 "$analyse" progress "$work/logs/watch.log" --after-s "$end_s" --min-steps 40 --max-stale 2
fi
check "every torque the plant applied was finite" python3 "$analyse" finite "$work/logs/watch.log"

for s in plant planner controller monitor; do
  stop_and_check "$s"
done
echo "what each service logged about the drops:"
for s in plant planner controller; do
  grep -h -E 'refused|malformed' "$work/logs/$s.log" | tail -3 | sed "s/^/      $s: /" || true
done
if [ "$kind" = malformed ]; then
  # The plant reads WheelTorque and Disturbance: bad_encap, truncated, header_only each (the
  # all-0xff samples name robot 4294967295 and are ignored before validation).
  check "the plant counted its malformed samples (>= $((2 * 3 * n)))" bash -c \
    "grep -E -o 'malformed samples [0-9]+' '$work/logs/plant.log' | awk '{ exit !(\$3 >= $((2 * 3 * n))) }'"
else
  # The stronger rogue's torques own robot 1's instance while it lives, in a KEEP_LAST reader:
  # some are replaced before the listener takes them (never applied either way).
  check "the plant refused the stronger rogue's NaN/Inf/1e12 torques it took (>= $n of $((3 * n)) sent), none of the weaker one's" bash -c \
    "grep -E -o 'refused samples [0-9]+' '$work/logs/plant.log' | awk '{ exit !(\$3 >= $n && \$3 <= $((3 * n))) }'"
fi
finish
