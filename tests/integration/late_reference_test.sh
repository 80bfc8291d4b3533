#!/usr/bin/env bash
# dds test (realtime): a controller whose Reference reader matches the planner after the
# planner has written its first references still answers state 0 with Reference 0.
# The planner writes references 0 and 1 once one Reference reader has matched (here the
# monitor's) and then Reference k+2 on each state k; the plant repeats state 0 until it is
# answered. With volatile references a controller that matched late never had Reference 0
# (it stepped with a later one, or, when it had none at all, the loop never closed: plant at
# k = 0, planner silent, seen in CI under load). The realtime Reference topic is therefore
# transient-local with a short history (deploy/profiles/localhost.xml).
#   check: the controller's first step is k = 0 and no step went without its own reference;
#   the run completes.
source "$(dirname "$0")/../support/lib.sh"
enter_private_netns "$@"
setup_work
service_mode=realtime run_s=5   # steps 0..100
start_service monitor nadc-monitor --http off
start_service planner nadc-planner --robot-id 1 --wait-readers 1
wait_for_log planner 'references 0 and 1 written' 30 || fail "the planner wrote no reference"
start_service controller nadc-controller
start_service plant nadc-plant --robot-id 1 --wait-readers 3
wait_for_log plant 'run finished' 60 || fail "the run did not finish"
stop_service controller
check "the controller's first step is k = 0" log_has controller 'robot 1: first step k = 0$'
check "every step had its own reference" \
  log_has controller 'robot 1: 10[01] steps, [0-9]+ rejected inputs, 0 without their reference'
finish
