#!/usr/bin/env bash
# fleet test (lockstep): a mixed fleet on one domain — a plant process simulating robots 1-3
# and a single-robot plant process (robot 4, as a real robot would run its own), one planner
# for all four, one controller. Every robot runs to its end with every step answered. Bad robot
# sets are refused with the reason: a later plant that claims robot 3 (already simulated) exits
# 2 and the first plant keeps running; a set beyond the profile's max_instances; a malformed set.
source "$(dirname "$0")/../support/lib.sh"
enter_private_netns "$@"
setup_work
service_mode=lockstep run_s=20
steps=400
start_service controller nadc-controller --wait-readers 0 --torque-observers 0
start_service planner nadc-planner --robots 1-4 --wait-readers 1
start_service fleet nadc-plant --robots 1-3 --wait-readers 2
start_service single nadc-plant --robot-id 4 --wait-readers 2
wait_for_log fleet 'robots 1-3: every peer matched' 60 || fail "the fleet plant did not start"

# A later plant claiming robot 3 refuses before it publishes a state of it.
start_service rogue nadc-plant --robots 3,5 --wait-readers 0
gone() { ! alive "$1"; }
wait_until 30 gone "${wrapper[rogue]}" || fail "the overlapping plant kept running"
code=0
wait "${wrapper[rogue]}" || code=$?
check "an overlapping plant process exits 2 ($code)" test "$code" -eq 2
check "... naming the robot and the process that has it" \
  log_has rogue 'robots 3 are already simulated by .*plant.* \(robots 1-3\)'
check "the earlier plant reports the overlap and keeps running" log_has fleet 'also claims robots 3'

for r in 1 2 3 4; do wait_for_log controller "robot $r: first step k = " 60 || fail "robot $r never stepped"; done
wait_until 120 bash -c "[ \$(grep -c 'run finished at step $steps' '$work/logs/fleet.log') -eq 3 ]" ||
  fail "the fleet plant did not finish its 3 robots: $(grep -c 'run finished' "$work/logs/fleet.log")"
wait_for_log single "robot 4: run finished at step $steps \(stale intervals 0" 60 ||
  fail "the single plant did not finish"
for s in fleet single planner controller; do stop_and_check "$s"; done
for r in 1 2 3 4; do
  check "robot $r: every one of its $((steps + 1)) states answered, each with its reference" \
    log_has controller "robot $r: $((steps + 1)) steps, 0 rejected inputs, 0 without their reference"
done

# Sets the profile cannot hold, or that are not sets, are refused with the reason (exit 2/1).
refused() {  # refused NAME EXPECTED_CODE PATTERN ARGS...
  local name=$1 want=$2 pattern=$3 code=0
  shift 3
  timeout 60 "$NADC_BIN_DIR/nadc-plant" $(service_args) "$@" >"$work/logs/$name.log" 2>&1 || code=$?
  check "nadc-plant $* refused (exit $code): $(grep -E -o -m1 "$pattern" "$work/logs/$name.log")" \
    test "$code" -ne 0 -a \( "$want" = any -o "$code" = "$want" \) \
    -a -n "$(grep -E -m1 "$pattern" "$work/logs/$name.log")"
}
refused over 1 '1001 robots exceed max_instances = 1000 of the nadc/RobotState writer' --robots 1-1001
refused backwards 2 "'5-2' is a range that ends before it starts" --robots 5-2
refused both any 'excludes' --robots 1-2 --robot-id 3
finish
