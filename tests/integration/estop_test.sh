#!/usr/bin/env bash
# dds test (realtime): an operator's E-stop and its clear (`nadc estop`, GateRequest →
# the plant's command gate → GateStatus).
#   positive control: before the E-stop the plant applies the controller's (non-zero) torques;
#   E-stop: confirmed by the plant, every interval after it brakes (tau_applied = 0), and it
#   stays latched while the controller keeps sending usable commands;
#   clear: confirmed, the robot drives again; the counters say one E-stop, one clear;
#   errors: a robot that does not exist, a reason longer than the IDL bound.
source "$(dirname "$0")/../support/lib.sh"
enter_private_netns "$@"
setup_work
N="timeout 60 $NADC_BIN_DIR/nadc"
service_mode=realtime run_s=120
start_service controller nadc-controller
start_service planner nadc-planner --robot-id 1 --wait-readers 1
start_service plant nadc-plant --robot-id 1 --wait-readers 2
wait_for_log controller 'robot 1: first step k = ' 60 || fail "the loop did not close"

# torques FILE: how many states of FILE (echo --json) applied a non-zero torque, of how many
torques() {
  python3 - "$1" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
print(sum(1 for r in rows if any(t != 0 for t in r["tau_applied_Nm"])), len(rows))
PY
}
echo_states() {
  $N echo RobotState --robot 1 --count "$2" --json --timeout 20 --domain "$domain" >"$work/$1.jsonl" \
    2>>"$work/logs/echo.log" || fail "echo RobotState ($1)"
}

echo_states before 10
read -r moving total < <(torques "$work/before.jsonl")
check "positive control: before the E-stop $moving of $total states applied a torque" test "$moving" -ge 8

$N estop --robot 1 --reason "person in the aisle" --domain "$domain" >"$work/estop.txt" \
  2>"$work/logs/estop.log" || fail "nadc estop: $(cat "$work/logs/estop.log")"
cat "$work/estop.txt"
check "the plant confirmed the E-stop" grep -q '^robot 1: gate estop' "$work/estop.txt"
check "the plant logged the operator's reason" log_has plant 'operator E-stop \(request [0-9]+\): person in the aisle'
echo_states estopped 10
read -r moving total < <(torques "$work/estopped.jsonl")
check "E-stop: $moving of $total states after it applied a torque (0 expected)" test "$moving" -eq 0 -a "$total" -eq 10
nap 2
echo_states latched 10
read -r moving total < <(torques "$work/latched.jsonl")
check "latched: 2 s later, with the controller still commanding, $moving of $total states applied a torque" \
  test "$moving" -eq 0 -a "$total" -eq 10

$N estop --clear --robot 1 --domain "$domain" >"$work/clear.txt" 2>"$work/logs/clear.log" \
  || fail "nadc estop --clear: $(cat "$work/logs/clear.log")"
cat "$work/clear.txt"
check "the clear was confirmed, one E-stop and one clear counted" \
  grep -q '^robot 1: gate [a-z]* .*(E-stops 1, clears 1,' "$work/clear.txt"
check "the gate left the E-stop" fails grep -q '^robot 1: gate estop' "$work/clear.txt"
echo_states cleared 20
read -r moving total < <(torques "$work/cleared.jsonl")
check "cleared: $moving of $total states applied a torque again" test "$moving" -ge 15

if $N estop --robot 9 --wait 2 --domain "$domain" 2>"$work/err.txt"; then fail "estop of robot 9 succeeded"; fi
check "a robot that does not exist: $(cat "$work/err.txt")" grep -q 'no such robot 9' "$work/err.txt"
if $N estop --robot 1 --reason "$(printf 'x%.0s' $(seq 129))" --domain "$domain" 2>"$work/err.txt"; then
  fail "a 129-character reason was accepted"
fi
check "a reason over 128 characters is refused: $(head -1 "$work/err.txt")" grep -q '128' "$work/err.txt"
finish
