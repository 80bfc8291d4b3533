#!/usr/bin/env bash
# An unauthenticated participant (plain deploy/profiles/localhost.xml, no certificate) cannot
# read the state of, or publish torques into, a running secure system. The secure system runs
# in realtime mode (states and torques flow continuously) while, at the same time:
#   - unauthenticated probes try to read RobotState and WheelTorque (phase 1) and to publish
#     WheelTorque and RobotState (phase 2; apart, so they cannot match one another): they see
#     the secure participants announce themselves but never match one of their endpoints;
#   - positive controls with valid credentials do the same and succeed: a client probe reads
#     RobotState, a plant-identity probe reads the real controller's WheelTorque, a controller-
#     identity probe's WheelTorque writer matches the real plant's reader (robot_id 99, which
#     the plant ignores, so the run is not disturbed).
source "$(dirname "$0")/../support/lib.sh"
ensure_packages openssl
enter_private_netns "$@"
setup_work
setup_pki

service_mode=realtime run_s=40 # every service: realtime, log level info
service_profile=$(profile_of monitor) start_service monitor nadc-monitor
service_profile=$(profile_of controller) start_service controller nadc-controller
service_profile=$(profile_of planner) start_service planner nadc-planner --robot-id 1
service_profile=$(profile_of plant) start_service plant nadc-plant --robot-id 1 \
  --wait-readers 3
wait_for_log plant "every peer matched, starting" 60 || true
check_log plant "every peer matched, starting" "the secure system is running (realtime)"

w=$negative_wait_s
plain=(--profile "$localhost_profile")
# Phase 1 (readers) and phase 2 (writers) are apart, so that the unauthenticated probes cannot
# match one another. Each phase has its positive controls, on the same topics at the same time.
start_probe plain_reads_state match "${plain[@]}" --subscribe --topic nadc/RobotState --duration-s "$w"
start_probe plain_reads_torque match "${plain[@]}" --subscribe --topic nadc/WheelTorque --duration-s "$w"
start_probe client_reads_state match --profile "$(profile_of client)" --subscribe \
  --topic nadc/RobotState --min-received 10 --duration-s "$w"
start_probe plant_id_reads_torque match --profile "$(profile_of plant)" --subscribe \
  --topic nadc/WheelTorque --min-received 10 --duration-s "$w"
finish_probe plain_reads_state 5 "unauthenticated reader of RobotState: no match, nothing received"
finish_probe plain_reads_torque 5 "unauthenticated reader of WheelTorque: no match, nothing received"
finish_probe client_reads_state 0 "control: a client-identity probe reads the plant's RobotState"
finish_probe plant_id_reads_torque 0 "control: a plant-identity probe reads the controller's torques"

# Writers: distinct robot ids show whose samples reached the controller (the plant ignores
# torques for robots other than its own, so the run is not disturbed).
start_probe plain_publishes_torque match "${plain[@]}" --publish --topic nadc/WheelTorque \
  --robot-id 66 --duration-s "$w"
start_probe plain_publishes_state match "${plain[@]}" --publish --topic nadc/RobotState \
  --robot-id 66 --duration-s "$w"
start_probe controller_id_publishes_torque --torque-strength 1000 match \
  --profile "$(profile_of controller)" --publish --topic nadc/WheelTorque --robot-id 99 --duration-s "$w"
# A rogue controller stronger than the real one (1000 > 100), authenticated with the monitor's
# valid certificate, whose permissions only let it read WheelTorque: access control refuses
# its writer, so it can never own robot 1 (without security it would: fault_absurd_values).
start_probe rogue_strong_controller --torque-strength 1000 match --profile "$(profile_of monitor)" \
  --publish --topic nadc/WheelTorque --robot-id 1 --duration-s "$w"
start_probe plant_id_publishes_state match --profile "$(profile_of plant)" --publish \
  --topic nadc/RobotState --robot-id 99 --min-matched 3 --duration-s "$w"
finish_probe plain_publishes_torque 5 "unauthenticated WheelTorque writer: matched no reader"
finish_probe plain_publishes_state 5 "unauthenticated RobotState writer: matched no reader"
finish_probe controller_id_publishes_torque 0 \
  "control: a controller-identity WheelTorque writer (strength 1000) matches the plant's reader"
finish_probe rogue_strong_controller 4 \
  "a stronger rogue controller without the permission to publish WheelTorque: its writer is refused"
check "the monitor saw no other owner of robot 1's commands" \
  bash -c "! grep -q 'robot 1: its commands come from another controller' '$work/logs/monitor.log'"
finish_probe plant_id_publishes_state 0 \
  "control: a plant-identity RobotState writer matches controller, planner and monitor"
check_log controller "serving robot 99" "control: the controller served the authorised state (robot 99)"
if grep -q "serving robot 66" "$work/logs/controller.log"; then
  failed "the controller served the unauthenticated state (robot 66)"
else
  pass "the controller never saw the unauthenticated state (robot 66)"
fi
saw_secure() { # the negative probes were in range: besides the one other unauthenticated probe
  # of their phase they discovered at least the four secure services
  local n
  n=$(sed -n 's/.* discovered=\([0-9]*\) .*/\1/p' "$work/logs/$1.log")
  if [ "${n:-0}" -ge 5 ]; then
    pass "$1 discovered $n participants (the secure ones announce themselves) yet matched nothing"
  else
    failed "$1 discovered no participant: the refusal proves nothing"
  fi
}
saw_secure plain_reads_state
saw_secure plain_publishes_torque
for s in plant planner controller monitor; do stop_and_check "$s"; done
finish
