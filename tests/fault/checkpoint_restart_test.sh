#!/usr/bin/env bash
# fault/dds test: restart without forgetting. The paper scenario (payload and wheel fault at
# 10 s) in lockstep, the adaptive controller checkpointing every 1 s of sim time; once the
# estimator has relearnt the robot (k >= 1400, 70 s) the controller is SIGKILLed and a new one
# started. Lockstep makes both cases exact to compare: the plant waits (repeating the state it
# waits on) and no interval goes without a command.
#   reference: the same scenario and seed in-process (`nadc sim`), which a lockstep DDS run
#     equals bit for bit: up to the restart each run must equal it exactly.
#   warm: the new controller reads the same checkpoint dir. Its RMS tracking error over the
#     10 s after the restart must be no worse than over the 10 s before the kill, allowing for
#     the change the path itself brings between those two windows (the reference's ratio of
#     the same windows: the error varies along the figure-eight by -30..+60 %) and a margin of
#     25 % for the restart's own cost (up to one checkpoint period, 20 steps, of learning and one
#     Kalman update skipped; measured -1..+8 % in 7 runs; a cold restart is 9-15x worse;
#     tests/fault/checkpoint_windows.py).
#   The recorder may lack the killed controller's last torques (the plant got them; a SIGKILL
#   ends the writer before its repairs to a slower reader): the "before" window then ends at
#   the last recorded step (lost_tail, at most one window; checkpoint_windows.py).
#   monitor: a nadc-monitor watches each run; the restarted controller is a new DDS writer of
#     the robot's commands, which it logs as exactly one owner change
#     (nadc_controller_owner_changes_total; command_timeout_test's SIGSTOP/SIGCONT of the same
#     controller is the negative control).
#   cold (the positive control): the same with an empty dir. It relearns from scratch and must
#     fail that very check, so the warm check can fail.
source "$(dirname "$0")/../support/lib.sh"
enter_private_netns "$@"
setup_work

fault_mode=lockstep
# The paper's scenario and estimator, for which the margin below was measured: without
# --scenario the services run deploy/scenarios/nadc.yaml, whose gating, resets and adaptive R
# make a restart cost more: the warm check failed in 4 of 5 runs here (after/limit 1.01-1.05),
# on the code before the hot standby too. With paper.yaml: after/limit 0.81-0.85 in 3 of 3.
paper="$NADC_SOURCE_DIR/deploy/scenarios/paper.yaml"
run_s=300   # lockstep runs ~1000 steps/s: the kill lands somewhere after kill_k
kill_k=1400
window=200   # steps: 10 s
margin=0.25
windows="$NADC_SOURCE_DIR/tests/fault/checkpoint_windows.py"

# checkpoint_reached FILE: the checkpoint in FILE (v1: k at byte 84) is of a step k >= kill_k.
checkpoint_reached() {
  [ "$(stat -c %s "$1" 2>/dev/null || echo 0)" -ge 92 ] || return 1
  [ "$(od -An -t d8 -j 84 -N 8 "$1" | tr -d ' ')" -ge "$kill_k" ]
}

# run_case NAME RESTART_DIR: one run, the controller killed at kill_k and restarted on
# RESTART_DIR; prints the analysis line; the logs stay in $work/logs/NAME.*.
run_case() {
  local name=$1 restart_dir=$2 i
  mkdir -p "$work/$name.first"
  # The monitor reads every topic the recorder reads: each writer waits for one reader more
  # (a wait counts readers, so without it the monitor could stand in for a recorder that has
  # not matched yet, which then misses the first samples).
  start_service "$name.monitor" nadc-monitor --scenario "$paper" --http off --publish-period 0.2
  start_service "$name.controller" nadc-controller --scenario "$paper" --torque-observers 2 --wait-readers 2 \
    --checkpoint-dir "$work/$name.first"
  start_service "$name.planner" nadc-planner --scenario "$paper" --robot-id 1 --wait-readers 3
  timeout --kill-after=5 "$child_timeout_s" $(weighted) "$NADC_BIN_DIR/nadc" record --profile "$profile" \
    --domain "$domain" --out "$work/$name.rec" >"$work/logs/$name.record.log" 2>&1 &
  local recorder=$!
  children+=($!)
  start_service "$name.plant" nadc-plant --scenario "$paper" --robot-id 1 --wait-readers 4
  # Progress from the checkpoint file itself (k: i64 at byte 84, checkpoint_windows.py), read
  # by od, not a python3 start per turn: the lockstep loop runs ~1000 steps/s and a checkpoint
  # every 20 steps; a poll slower than the run (at load a python3 start takes ~1 s) killed
  # the controller only after the run's end.
  # The monitor must have seen the first controller's commands before the kill, or the new
  # controller is its first owner, not a change (a loaded machine can delay its discovery past
  # the ~1.5 s the run takes to kill_k; the run then goes on beyond kill_k, which is allowed).
  wait_for_log "$name.monitor" 'robot 1: commands from controller writer' 60 || true
  wait_until 60 checkpoint_reached "$work/$name.first/robot_1.ckpt" || true
  kill -KILL "${pid[$name.controller]}"
  wait "${wrapper[$name.controller]}" 2>/dev/null || true
  cp "$work/$name.first/robot_1.ckpt" "$work/logs/$name.ckpt" 2>/dev/null || true
  start_service "$name.controller2" nadc-controller --scenario "$paper" --torque-observers 2 --wait-readers 2 \
    --checkpoint-dir "$restart_dir"
  for i in $(seq 600); do
    log_has "$name.plant" 'run finished' >/dev/null && break
    sleep 0.1
  done
  log_has "$name.plant" 'run finished' >/dev/null || { echo "FATAL: $name: the run did not finish" >&2; exit 1; }
  kill -INT "$recorder"
  wait "$recorder" || true
  stop_service "$name.controller2"  # its checkpoint summary
  kill -TERM "${pid[$name.plant]}" "${pid[$name.planner]}" "${pid[$name.monitor]}" 2>/dev/null || true
  cp "$work/$name.rec/trace_robot1.csv" "$work/logs/$name.trace.csv" 2>/dev/null || true
  local restart_k
  restart_k=$(sed -n 's/.*robot 1: first step k = \([0-9]*\).*/\1/p' "$work/logs/$name.controller2.log")
  result=$(python3 "$windows" windows "$work/$name.rec/trace_robot1.csv" "$restart_k" "$window" \
    "$work/reference/trace_adaptive.csv" "$margin")
}

"$NADC_BIN_DIR/nadc" sim --controller adaptive --scenario "$paper" --set timing.duration_s=$run_s \
  --out "$work/reference" >"$work/logs/reference.log" 2>&1 || { echo "FATAL: nadc sim" >&2; exit 1; }
run_case warm "$work/warm.first"
warm=$result
echo "warm restart: $warm"
check "warm: the new controller resumed from the checkpoint" \
  log_has warm.controller2 'robot 1: resumed from checkpoint at k = [0-9]+'
check "warm: the checkpoint of the killed controller was whole ($(stat -c %s "$work/logs/warm.ckpt") bytes)" \
  test -s "$work/logs/warm.ckpt"
check "warm: checkpoints written in the background, none failed" \
  log_has warm.controller2 'checkpoints in .*: [1-9][0-9]* written .* 0 failed'
check "warm: the monitor saw the robot's commands change owner once (the restarted controller)" \
  log_has warm.monitor 'robot 1: its commands come from another controller .* owner change 1$'
check "warm: ... and not twice" bash -c "! grep -q 'owner change 2' '$work/logs/warm.monitor.log'"
check "warm: the run equals the uninterrupted in-process run up to the restart ($(field mismatched "$warm") of $(field compared "$warm") steps differ)" \
  test "$(field mismatched "$warm")" -eq 0 -a "$(field compared "$warm")" -ge "$window"
check "warm: RMS error after the restart $(field after "$warm") m <= before the kill $(field before "$warm") m x tolerance $(field tolerance "$warm")" \
  awk -v a="$(field after "$warm")" -v l="$(field limit "$warm")" 'BEGIN { exit !(a <= l) }'

allocate_domain domain  # a second domain: the first run's leftovers never meet the second
run_case cold "$work/cold.empty"
cold=$result
echo "cold restart: $cold"
check "cold: the run equals the uninterrupted in-process run up to the restart ($(field mismatched "$cold") of $(field compared "$cold") steps differ)" \
  test "$(field mismatched "$cold")" -eq 0 -a "$(field compared "$cold")" -ge "$window"
check "cold: the new controller found no checkpoint" \
  log_has cold.controller2 'robot 1: no checkpoint .*, cold start'
check "positive control: after a cold restart the RMS error $(field after "$cold") m exceeds before x tolerance $(field limit "$cold") m" \
  awk -v a="$(field after "$cold")" -v l="$(field limit "$cold")" 'BEGIN { exit !(a > l) }'
finish
