#!/usr/bin/env bash
# An authorised system runs: plant, controller, planner and monitor, each with its own secure
# profile (own certificate and permissions), run a short lockstep scenario to the end, while a
# client-identity probe reads every RobotState. Lockstep means the plant integrates step k only
# after WheelTorque k arrived, so "the run finished at step N" proves N authenticated, access-
# controlled and encrypted state -> reference -> torque round trips.
source "$(dirname "$0")/../support/lib.sh"
ensure_packages openssl
enter_private_netns "$@"
setup_work
setup_pki

duration_s=5 # 100 steps of T = 0.05 s
steps=100
service_mode=lockstep run_s=$duration_s # every service: lockstep, log level info

# RobotState readers the plant waits for: controller, planner, monitor, the observer probe.
start_probe observer match --profile "$(profile_of client)" --mode lockstep --subscribe \
  --topic nadc/RobotState --min-received $((steps + 1)) --duration-s 120
service_profile=$(profile_of monitor) start_service monitor nadc-monitor
service_profile=$(profile_of controller) start_service controller nadc-controller \
  --wait-readers 1
service_profile=$(profile_of planner) start_service planner nadc-planner --robot-id 1 \
  --wait-readers 1
service_profile=$(profile_of plant) start_service plant nadc-plant --robot-id 1 \
  --wait-readers 4

if ! wait_for_log plant "run finished at step" 150; then
  echo "the run did not finish within 150 s"
fi
check_log plant "every peer matched, starting" \
  "the plant matched the secure controller and every secure state reader"
check_log plant "run finished at step $steps " "the plant ran all $steps lockstep steps"
finish_probe observer 0 "a client-identity probe received every RobotState (k = 0..$steps)"
# A lockstep plant repeats the state it waits on every 500 ms (start-up, a restarted
# controller), so a state may arrive more than once: at least every state, and a few repeats.
received=$(sed -n 's/.* received=\([0-9]*\) .*/\1/p' "$work/logs/observer.log" | tail -1)
check "the observer counted ${received:-no} samples of the $((steps + 1)) states (repeats <= 20)" \
  test "${received:-0}" -ge $((steps + 1)) -a "${received:-0}" -le $((steps + 21))
for s in plant planner controller monitor; do stop_and_check "$s"; done
check_log controller "robot 1: $((steps + 1)) steps, 0 rejected inputs, 0 without their reference" \
  "the controller answered every state (k = 0..$steps), none without its reference"
check_log planner "robot 1: published references 0\.\.10[0-9]" \
  "the planner published every reference (one step ahead)"
check_log planner "refused samples 0," "the planner refused no sample"
finish
