#!/usr/bin/env bash
# fault/dds test: malformed lockstep batches (docs/TOPICS.md, "Batches") while the lockstep loop
# runs (plant, planner, controller, monitor). A raw-bytes type under each batch type name
# publishes bad encapsulation, truncated, header-only and all-0xff payloads, and a sample count
# far beyond the payload, on the batch topics nadc/RobotStateBatch, WheelTorqueBatch and
# ReferenceBatch and the observers' logs nadc/RobotStateLog and EstimatorDiagnosticsLog (each a
# batch of one sample of robot 1, broken).
# Asserted: every service stays up; lockstep still answers every step (the plant integrates
# step k only after WheelTorque k, so "run finished at step N" with 0 stale intervals is the
# whole run); the drops are counted where the batches are read: the plant (WheelTorqueBatch: 5
# modes) and the controller (RobotStateBatch, ReferenceBatch: 5 modes each). In lockstep these
# services read the batch topics only, so the counts come from the batches.
source "$(dirname "$0")/../support/lib.sh"
enter_private_netns "$@"
setup_work
fault_mode=lockstep
run_s=900 # 18 000 steps: several seconds of lockstep loop, longer than the injection
steps=18000
n=20 # samples per topic and mode
modes="bad_encap truncated header_only garbage huge_sequence"

start_service controller nadc-controller --wait-readers 1 --torque-observers 1
start_service planner nadc-planner --robot-id 1 --wait-readers 2
start_service monitor nadc-monitor --http off --publish-period 0.2
start_service plant nadc-plant --robot-id 1 --wait-readers 3
wait_for_log plant "every peer matched, starting" 60 || fail "the plant did not start"

run_probe inject raw --count $n --rate-hz 400 \
  --topic nadc/RobotStateBatch nadc/WheelTorqueBatch nadc/ReferenceBatch \
  nadc/RobotStateLog nadc/EstimatorDiagnosticsLog --mode $modes || true
cat "$work/logs/inject.log"
grep -q '^mark end' "$work/logs/inject.log" || fail "the probe did not inject"
check "the probe wrote every malformed batch ($((5 * 5 * n)))" \
  grep -q "raw: total_written=$((5 * 5 * n))$" "$work/logs/inject.log"
check "the loop was still running when the injection ended" \
  bash -c "! grep -q 'run finished at step' '$work/logs/plant.log'"
wait_for_log plant "run finished at step" 120 || fail "the lockstep run did not finish"

for s in controller planner monitor plant; do
  check "$s is still running after the malformed batches" alive "${pid[$s]}"
done
check_log plant "run finished at step $steps .stale intervals 0," \
  "every one of the $steps lockstep steps was answered, none stale"
for s in plant planner controller monitor; do
  stop_and_check "$s"
done
malformed() { grep -E -o 'malformed samples [0-9]+' "$work/logs/$1.log" | tail -1 | awk '{ print $3 }'; }
echo "malformed samples counted: plant $(malformed plant), controller $(malformed controller)"
check "the plant counted the malformed WheelTorqueBatch samples (>= $((5 * n)))" \
  test "$(malformed plant)" -ge $((5 * n))
check "the controller counted the malformed RobotStateBatch and ReferenceBatch samples (>= $((2 * 5 * n)))" \
  test "$(malformed controller)" -ge $((2 * 5 * n))
finish
