#!/usr/bin/env bash
# The client commands honour their limits (issue 9, defect 2) and a recorder gets every
# command (defect 7):
#  1. every client waiting on an empty domain (echo, hz, record, health, inject, plan, topics)
#     exits within 1 s of SIGTERM (and of SIGINT), with a message naming the signal (inject,
#     plan) or its normal summary; positive control: it was still running (waiting) just
#     before the signal;
#  2. --wait/--timeout: each client with a limit of 1.5 s gives up no earlier than 1.5 s and no
#     later than 1.5 s + its start-up and teardown (bound below), with its message;
#  3. `nadc inject --subscribers 2` with only a plant: fails after --wait with the true count
#     ("1 matched"), not a hang or "0 of the 2" (the writer was used after the participant was
#     deleted); `--subscribers 1` succeeds (positive control);
#  4. a recorder started just before `nadc inject` / `nadc plan` (default --subscribers 1)
#     records every Disturbance and PlanRequest sent: 4 rounds each; and a recorder that
#     answers discovery 0.5 s late (SIGSTOPped) still gets the PlanRequest;
#  5. `nadc up` whose monitor cannot stop (SIGSTOPped) exits non-zero naming the SIGKILLed
#     child (it exited 0 with a warning).
# Usage: clients_stop_test.sh [BIN_DIR]; the harness is tests/support/lib.sh.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
export NADC_SOURCE_DIR=${NADC_SOURCE_DIR:-$(cd "$here/../.." && pwd)}
export NADC_BIN_DIR=${NADC_BIN_DIR:-${1:?usage: clients_stop_test.sh BIN_DIR}}
# shellcheck source=../support/lib.sh
source "$NADC_SOURCE_DIR/tests/support/lib.sh"
enter_private_netns "$@"
setup_work
nadc="$NADC_BIN_DIR/nadc"

# The bound of a client's own start-up plus teardown [s]: creating a participant from the XML
# profile and deleting it take 10-60 ms idle; 2 busy processes on 2 cores give a process at
# nice 0 about a third of a core, and the first run also loads the binary: 1.5 s is > 10x.
overhead_s=1.5

now_ns() { date +%s%N; }
elapsed_s() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.3f", (b - a) / 1e9 }'; }

# start_client NAME ARGS...: `nadc ARGS --domain $domain` in the background (log NAME.log).
start_client() {
  local name=$1
  shift
  # --foreground: `timeout` passes a signal to the client only, not again to its process group.
  timeout --foreground --kill-after=2 60 "$nadc" "$@" --domain "$domain" >"$work/logs/$name.log" 2>&1 &
  client_pid=$!
  children+=($!)
}

# stop_client NAME SIGNAL: the client must be waiting (alive) once it has run 1 s, then exit
# within 1 s of SIGNAL; the exit code and the last line are the evidence.
stop_client() {
  local name=$1 sig=$2 t0 t1 code=0 secs
  # It has started its participant and waits for something that never comes (empty domain).
  sleep 1
  if ! alive "$client_pid"; then
    failed "$name was waiting when signalled (it had exited: $(tail -1 "$work/logs/$name.log"))"
    wait "$client_pid" || true
    return
  fi
  t0=$(now_ns)
  kill "-$sig" "$client_pid"
  wait "$client_pid" || code=$?
  t1=$(now_ns)
  secs=$(elapsed_s "$t0" "$t1")
  check "$name exits within 1 s of SIG$sig: ${secs} s, exit $code, '$(tail -1 "$work/logs/$name.log" | cut -c1-120)'" \
    awk -v s="$secs" -v c="$code" 'BEGIN { exit !(s < 1.0 && c != 124 && c != 137) }'
}

# 1. waiting clients and SIGTERM / SIGINT.
for sig in TERM INT; do
  start_client "echo_$sig" echo RobotState
  stop_client "echo_$sig" "$sig"
  start_client "hz_$sig" hz RobotState --window 5
  stop_client "hz_$sig" "$sig"
  start_client "record_$sig" record --out "$work/rec_$sig"
  stop_client "record_$sig" "$sig"
  start_client "health_$sig" health
  stop_client "health_$sig" "$sig"
  start_client "inject_$sig" inject payload --mass 5 --wait 30
  stop_client "inject_$sig" "$sig"
  check_log "inject_$sig" "interrupted by SIG$sig while waiting for robot 1" \
    "inject says it was interrupted by SIG$sig (not 'no such robot')"
  start_client "plan_$sig" plan line --wait 30
  stop_client "plan_$sig" "$sig"
  start_client "topics_$sig" topics --wait 30
  stop_client "topics_$sig" "$sig"
done

# 2. --wait / --timeout are honoured: limit 1.5 s, no system on the domain.
limit=1.5
expect_limit() {
  local name=$1 pattern=$2 t0 t1 code=0 secs
  shift 2
  t0=$(now_ns)
  timeout --kill-after=2 30 "$nadc" "$@" --domain "$domain" >"$work/logs/$name.log" 2>&1 || code=$?
  t1=$(now_ns)
  secs=$(elapsed_s "$t0" "$t1")
  check "$name gives up after its limit ($limit s <= ${secs} s <= $limit + $overhead_s s), exit $code" \
    awk -v s="$secs" -v l="$limit" -v o="$overhead_s" -v c="$code" \
    'BEGIN { exit !(s >= l && s <= l + o && c == 1) }'
  check_log "$name" "$pattern" "$name names what it waited for"
}
expect_limit echo_timeout "no sample on nadc/RobotState within 1.5 s" echo RobotState --timeout "$limit"
expect_limit hz_timeout "no sample on nadc/RobotState within 1.5 s" hz RobotState --timeout "$limit" --window 0.1
# A report window longer than the limit must not delay it (hz gave up only at a window's end).
expect_limit hz_timeout_long_window "no sample on nadc/RobotState within 1.5 s" hz RobotState --timeout "$limit" --window 5
expect_limit inject_wait "no such robot 1 on domain" inject payload --wait "$limit"
expect_limit plan_wait "no such robot 1 on domain" plan line --wait "$limit"
expect_limit health_wait "no HealthStatus on domain" health --once --wait "$limit"
expect_limit topics_wait "nothing on domain" topics --wait "$limit"

# 3 and 4 need the system of robot 1: realtime plant, controller, planner.
run_s=120
start_service controller nadc-controller
start_service planner nadc-planner --robot-id 1 --wait-readers 0
start_service plant nadc-plant --robot-id 1 --wait-readers 0

code=0
t0=$(now_ns)
timeout 30 "$nadc" inject payload --mass 5 --subscribers 2 --wait 2 --domain "$domain" \
  >"$work/logs/inject_two.log" 2>&1 || code=$?
secs=$(elapsed_s "$t0" "$(now_ns)")
check "inject --subscribers 2 with only the plant fails after --wait 2 (${secs} s, exit $code)" \
  awk -v s="$secs" -v c="$code" -v o="$overhead_s" 'BEGIN { exit !(c == 1 && s >= 2 && s <= 2 + o) }'
check_log inject_two "1 matched of 1 announced nadc/Disturbance readers" \
  "inject --subscribers 2 reports the true count (1 matched)"
code=0
timeout 30 "$nadc" inject payload --mass 5 --wait 10 --domain "$domain" \
  >"$work/logs/inject_one.log" 2>&1 || code=$?
check "positive control: inject (--subscribers 1) to the plant succeeds (exit $code)" test "$code" -eq 0
check_log inject_one "queued it" "the plant confirmed the disturbance"
# A time in the robot's past is applied at once, with a warning (defect 6).
code=0
timeout 30 "$nadc" inject payload --mass 5 --at 0 --wait 10 --domain "$domain" \
  >"$work/logs/inject_past.log" 2>&1 || code=$?
check "inject --at 0 into a running robot succeeds (exit $code)" test "$code" -eq 0
check_log inject_past "warning: --at 0 s is in robot 1's past" "inject --at in the past warns"

# 4. A recorder just started (its participant exists; its readers may not have matched yet)
# gets every command.
for round in 1 2 3 4; do
  rec="$work/rec_round$round"
  start_client "record_round$round" record --out "$rec"
  rec_pid=$client_pid
  wait_for_log "record_round$round" "recording every nadc topic" 10 \
    || failed "recorder $round started"
  code=0
  timeout 30 "$nadc" inject friction --factor 2 --wait 10 --domain "$domain" \
    >"$work/logs/inject_round$round.log" 2>&1 || code=$?
  req=$(sed -n 's/.*, request \([0-9]*\).*/\1/p' "$work/logs/inject_round$round.log")
  code_plan=0
  timeout 30 "$nadc" plan line --wait 10 --domain "$domain" \
    >"$work/logs/plan_round$round.log" 2>&1 || code_plan=$?
  plan_id=$(sed -n 's/^sent plan \([0-9]*\) .*/\1/p' "$work/logs/plan_round$round.log")
  kill -INT "$rec_pid"
  wait "$rec_pid" || true
  check "round $round: inject (exit $code) and plan (exit $code_plan) succeeded" \
    test "$code" -eq 0 -a "$code_plan" -eq 0
  check "round $round: the recorder has the Disturbance of request ${req:-?}" \
    grep -q "${req:-none}" "$rec/Disturbance.csv"
  check "round $round: the recorder has PlanRequest ${plan_id:-?}" \
    awk -F, -v id="${plan_id:-none}" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "plan_id") c = i; next }
      c && $c == id { found = 1 } END { exit !found }' "$rec/PlanRequest.csv"
done

# A recorder that answers discovery late (a loaded machine; seen in CI): SIGSTOPped when
# `nadc plan` starts and resumed 0.5 s later, after plan has written to the planner (plan waits
# for the planner's Reference, then sends). Plan keeps listening for one announcement period
# and a half (1.5 s) after its writer exists, finds the recorder and waits for its reader too.
rec="$work/rec_late"
start_client record_late record --out "$rec"
rec_pid=$client_pid
wait_for_log record_late "recording every nadc topic" 10 || failed "late recorder started"
sleep 1  # the recorder is matched with the running services (its discovery is over)
rec_nadc=$(pgrep -P "$rec_pid" -x nadc) || failed "no nadc under the late recorder's timeout"
kill -STOP "${rec_nadc:-none}" || true
code_plan=0
timeout 30 "$nadc" plan line --wait 10 --domain "$domain" \
  >"$work/logs/plan_late.log" 2>&1 &
plan_pid=$!
sleep 0.5
kill -CONT "${rec_nadc:-none}" || true
wait "$plan_pid" || code_plan=$?
plan_id=$(sed -n 's/^sent plan \([0-9]*\) .*/\1/p' "$work/logs/plan_late.log")
kill -INT "$rec_pid"
wait "$rec_pid" || true
check "late recorder: plan succeeded (exit $code_plan)" test "$code_plan" -eq 0
check "late recorder: it has PlanRequest ${plan_id:-?} (it answered discovery 0.5 s late)" \
  awk -F, -v id="${plan_id:-none}" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "plan_id") c = i; next }
    c && $c == id { found = 1 } END { exit !found }' "$rec/PlanRequest.csv"

stop_and_check plant 1
stop_and_check planner 1
stop_and_check controller 1

# 5. `nadc up` reports a child it had to SIGKILL as an error naming it: the monitor is
# SIGSTOPped during a lockstep run (the run itself does not need it once started), so it
# cannot stop on SIGTERM and is SIGKILLed after the 5 s grace.
up_domain=$((domain + 1))  # nothing else of this test runs there (own network namespace)
# 180 s of lockstep take 2-4 s of wall time: the monitor is still running when it is stopped
# (a 4 s run could end before the SIGSTOP: seen in CI as "kill: No such process").
timeout --kill-after=5 120 "$nadc" up --mode lockstep --duration 180 --controller adaptive \
  --quiet --domain "$up_domain" >"$work/logs/up_stopped.log" 2>&1 &
up_pid=$!
children+=($!)
monitor_pid=""
for _ in $(seq 200); do
  monitor_pid=$(pgrep -f "nadc-monitor .*--domain $up_domain" | head -1 || true)
  [ -n "$monitor_pid" ] && break
  sleep 0.05
done
if [ -n "$monitor_pid" ]; then
  sleep 0.5  # it has created its participant (the plant waits for its readers before k = 0)
  check "the monitor is stopped while nadc up runs" kill -STOP "$monitor_pid"
  code=0
  wait "$up_pid" || code=$?
  check "nadc up with a SIGKILLed monitor exits non-zero (exit $code)" test "$code" -ne 0
  check_log up_stopped "nadc-monitor \(pid [0-9]+\).*SIGKILL|SIGKILLed: nadc-monitor" \
    "nadc up names the SIGKILLed monitor"
else
  failed "nadc up started a monitor"
fi
finish
