#!/usr/bin/env bash
# Each service gets only the topics it needs: a genuine, authenticated identity cannot create
# an endpoint its grant does not allow. Only the controller publishes nadc/WheelTorque; the
# planner, the plant, the monitor and the client are refused the writer; the planner may not
# even read torques; the plant may not publish references, the controller may not forge state.
# Genuine peers accept exactly one match each, the positive control's: the controller's torque
# writer and the planner's reference writer.
source "$(dirname "$0")/../support/lib.sh"
ensure_packages openssl
enter_private_netns "$@"
setup_work
setup_pki

w=$negative_wait_s
start_probe peer_torque_reader match --profile "$(profile_of plant)" --subscribe \
  --topic nadc/WheelTorque --full-duration --max-matched 1 --duration-s $((w + 4))
start_probe peer_reference_reader match --profile "$(profile_of controller)" --subscribe \
  --topic nadc/Reference --full-duration --max-matched 1 --duration-s $((w + 4))
start_probe peer_state_reader match --profile "$(profile_of controller)" --subscribe \
  --topic nadc/RobotState --full-duration --min-matched 0 --min-received 0 --max-matched 0 \
  --duration-s $((w + 4))
sleep 1
start_probe control_torque match --profile "$(profile_of controller)" --publish \
  --topic nadc/WheelTorque --duration-s "$w"
start_probe control_reference match --profile "$(profile_of planner)" --publish \
  --topic nadc/Reference --duration-s "$w"

refused() { # IDENTITY ROLE TOPIC DESCRIPTION
  expect_probe "$1_$2_${3#nadc/}" 4 "$4" match --profile "$(profile_of "$1")" "--$2" --topic "$3" \
    --duration-s 1
}
refused planner publish nadc/WheelTorque "the planner may not publish WheelTorque: writer refused"
check_log planner_publish_WheelTorque "participant=created" \
  "... although the planner itself was authenticated and admitted"
refused plant publish nadc/WheelTorque "the plant may not publish WheelTorque: writer refused"
refused monitor publish nadc/WheelTorque "the monitor may not publish WheelTorque: writer refused"
refused client publish nadc/WheelTorque "the client may not publish WheelTorque: writer refused"
refused planner subscribe nadc/WheelTorque "the planner may not read WheelTorque: reader refused"
refused plant publish nadc/Reference "the plant may not publish Reference: writer refused"
refused controller publish nadc/RobotState "the controller may not forge RobotState: writer refused"

finish_probe control_torque 0 "control: the controller's WheelTorque writer matched the plant"
finish_probe control_reference 0 "control: the planner's Reference writer matched the controller"
finish_probe peer_torque_reader 0 "the plant's WheelTorque reader matched only the controller"
finish_probe peer_reference_reader 0 "the controller's Reference reader matched only the planner"
finish_probe peer_state_reader 0 "the controller's RobotState reader matched no forged state writer"
finish
