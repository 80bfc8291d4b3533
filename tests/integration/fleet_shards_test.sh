#!/usr/bin/env bash
# fleet test (realtime): two controller shards serve a fleet of 20 robots (shard I: robot_id
# mod 2 = I; the other shard's samples are filtered out before they reach it). SIGKILL of one
# shard: its robots are stopped safely (zero torque within one deadline, every interval after
# it braked) while the other shard's robots keep tracking without a stale interval.
source "$(dirname "$0")/../support/lib.sh"
enter_private_netns "$@"
setup_work
N="timeout 60 $NADC_BIN_DIR/nadc"
service_mode=realtime run_s=40
start_service shard0 nadc-controller --shard 0/2
start_service shard1 nadc-controller --shard 1/2
start_service planner nadc-planner --robots 1-20 --wait-readers 2
start_service plant nadc-plant --robots 1-20 --wait-readers 3
for r in 1 2 19 20; do
  wait_for_log "shard$((r % 2))" "robot $r: first step k = " 60 || fail "robot $r never stepped"
done
nap 5
served() { grep -E -o 'serving robot [0-9]+' "$work/logs/$1.log" | awk '{print $3}' | sort -n | tr '\n' ' '; }
check "shard 0 serves the even robots only: $(served shard0)" \
  test "$(served shard0)" = "2 4 6 8 10 12 14 16 18 20 "
check "shard 1 serves the odd robots only: $(served shard1)" \
  test "$(served shard1)" = "1 3 5 7 9 11 13 15 17 19 "

# states ROBOT COUNT FILE: the next COUNT RobotStates of ROBOT as JSON lines.
states() { $N echo RobotState --robot "$1" --count "$2" --json --timeout 20 --domain "$domain" >"$3"; }
# torques FILE: "moving total" — states with a non-zero applied torque, of all.
torques() {
  python3 -c 'import json, sys
rows = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
print(sum(1 for r in rows if any(t != 0 for t in r["tau_applied_Nm"])), len(rows))' "$1"
}
states 1 10 "$work/odd_before.jsonl" || fail "echo robot 1"
read -r moving total < <(torques "$work/odd_before.jsonl")
check "positive control: robot 1 drives before its shard dies ($moving of $total states)" test "$moving" -ge 9

kill -KILL "${pid[shard1]}"
nap 0.5  # a few deadlines (0.1 s)
states 1 20 "$work/odd_after.jsonl" || fail "echo robot 1 after the kill"
states 3 20 "$work/odd3_after.jsonl" || fail "echo robot 3 after the kill"
states 2 20 "$work/even_after.jsonl" || fail "echo robot 2 after the kill"
read -r moving total < <(torques "$work/odd_after.jsonl")
check "robot 1 (killed shard) brakes: $moving of $total states after the kill applied a torque" test "$moving" -eq 0
read -r moving total < <(torques "$work/odd3_after.jsonl")
check "robot 3 (killed shard) brakes: $moving of $total states applied a torque" test "$moving" -eq 0
read -r moving total < <(torques "$work/even_after.jsonl")
check "robot 2 (live shard) keeps driving: $moving of $total states applied a torque" test "$moving" -ge 19

wait_until 90 bash -c "[ \$(grep -c 'run finished at step' '$work/logs/plant.log') -eq 20 ]" ||
  fail "the plant did not finish its 20 robots"
check "stale and braked intervals per shard" python3 - "$work/logs/plant.log" "$run_s" <<'PY'
import re, sys
log, run_s = open(sys.argv[1]).read(), float(sys.argv[2])
steps = int(run_s / 0.05)
rows = {int(r): (int(s), int(b)) for r, s, b in re.findall(
    r"robot (\d+): run finished at step \d+ \(stale intervals (\d+), .*?braked intervals (\d+)", log)}
assert len(rows) == 20, rows
even_stale = max(rows[r][0] for r in rows if r % 2 == 0)
odd_braked = min(rows[r][1] for r in rows if r % 2 == 1)
# The kill came after >= 5 s of the 40 s run; every interval after it brakes.
print(f"ok: live shard's robots: at most {even_stale} stale intervals of {steps}; "
      f"killed shard's robots: at least {odd_braked} braked intervals")
assert even_stale <= steps // 100, f"live shard's robots had {even_stale} stale intervals"
assert odd_braked >= steps // 4, f"killed shard's robots braked only {odd_braked} intervals"
PY
for s in shard0 planner plant; do stop_and_check "$s"; done
finish
