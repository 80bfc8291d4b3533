#!/usr/bin/env bash
# dds test: nadc-monitor watching the real plant, controller and planner in lockstep.
#   - /metrics is valid Prometheus text with every nadc series for robot 1 (while running)
#   - /healthz answers 200 + "OK" before the disturbance at 10 s
#   - the monitor turns DEGRADED when the payload and wheel fault hit (t = 10 s), logs it once,
#     and comes back to OK after the estimator adapts; HealthStatus says the same
source "$(dirname "$0")/../support/lib.sh"
enter_private_netns "$@"
setup_work
# The services at nice 0 (the script keeps its weight): a lockstep run goes as fast as the
# services get CPU, and the DEGRADED phase is seen by polling /healthz: at nice -10 the whole
# 150 s ran before the poll caught it (seen 0 times at load 20; at nice 0, seen).
service_nice=0
PORT=9464
# Rules of this test: the innovation rule alone decides DEGRADED/OK (the NIS-rate rule needs
# ~10 simulated minutes to clear on the paper's scenario; health_rules_test covers that).
# The hold times are long: with nadc's estimator the innovation clears ~6 simulated seconds
# after the disturbance, which a lockstep run passes in ~0.1 s of wall time, shorter than a
# poll of /healthz can be sure to catch (CI missed it once). Held 90 s, DEGRADED spans ~10 to
# ~100 s: over a second of wall time, and OK again well before the end at 150 s.
service_mode=lockstep run_s=150
RULES="--set health.nis_rate_degraded=1 --set health.nis_rate_clear=0.9"
RULES+=" --set health.clear_hold_s=90 --set health.event_hold_s=90"

start_service monitor nadc-monitor $RULES --http 127.0.0.1:$PORT --publish-period 0.2
# HTTP is up before any robot: /healthz must say 503 "no robot seen yet".
i=0
until curl -s -o "$work/h0.json" -w '%{http_code}' "http://127.0.0.1:$PORT/healthz" \
    >"$work/code0" 2>/dev/null; do
  i=$((i + 1)); [ $i -lt 100 ] || fail "monitor HTTP never came up"; sleep 0.1
done
[ "$(cat "$work/code0")" = 503 ] || fail "/healthz before any robot: $(cat "$work/code0")"
grep -q 'no robot seen yet' "$work/h0.json" || fail "/healthz body: $(cat "$work/h0.json")"

# A HealthStatus observer that joins now (durable topic), as a user would.
timeout 240 "$NADC_BIN_DIR/nadc" echo HealthStatus --json --profile "$profile" --domain $domain \
  >"$work/health.jsonl" 2>"$work/logs/echo.log" &
children+=($!)

start_service controller nadc-controller $RULES --wait-readers 1 --torque-observers 1
start_service planner nadc-planner $RULES --robot-id 1 --wait-readers 2
start_service plant nadc-plant $RULES --robot-id 1 --wait-readers 3

metric() {  # metric NAME: the value of NAME{robot="1"} in $work/metrics.txt
  awk -v n="$1" '$1 == n"{robot=\"1\"}" { print $2 }' "$work/metrics.txt"
}
# Lockstep runs 150 s of simulated time in a few seconds: poll until the plant is done.
seen_degraded=0; seen_ok_after=0; checked_metrics=0
deadline=$(( $(date +%s) + 90 ))
until grep -q 'run finished' "$work/logs/plant.log"; do
  [ "$(date +%s)" -lt $deadline ] || fail "run did not finish in time"
  alive "${wrapper[plant]}" || fail "plant exited early"
  curl -s "http://127.0.0.1:$PORT/metrics" >"$work/metrics.txt" || { sleep 0.05; continue; }
  code=$(curl -s -o "$work/h.json" -w '%{http_code}' "http://127.0.0.1:$PORT/healthz" || true)
  state=$(metric nadc_health_state)
  [ -n "$state" ] || { sleep 0.02; continue; }
  if [ $checked_metrics -eq 0 ]; then  # while running: every series present for robot 1
    "$NADC_BIN_DIR/health_metrics_check" 1 <"$work/metrics.txt" >"$work/metrics_check.txt" \
      2>"$work/metrics_check.err" || fail "/metrics: $(cat "$work/metrics_check.err")"
    checked_metrics=1
  fi
  case "$state" in
    0) [ $seen_degraded -eq 0 ] || seen_ok_after=1 ;;  # (the run moves on between two GETs)
    1) if [ "$code" = 503 ] && grep -q '"status":"DEGRADED"' "$work/h.json"; then
         grep -q '"code":"innovation_high"' "$work/h.json" || fail "no reason: $(cat "$work/h.json")"
         seen_degraded=1
       fi ;;
    *) fail "unexpected health state $state: $(cat "$work/h.json")" ;;
  esac
  sleep 0.02
done
sleep 1.5  # the monitor drains its queue and publishes
curl -s "http://127.0.0.1:$PORT/metrics" >"$work/metrics.txt" || fail "no /metrics at the end"
"$NADC_BIN_DIR/health_metrics_check" 1 <"$work/metrics.txt" >"$work/metrics_check.txt" \
  2>"$work/metrics_check.err" || fail "/metrics at the end: $(cat "$work/metrics_check.err")"
code=$(curl -s -o "$work/h.json" -w '%{http_code}' "http://127.0.0.1:$PORT/healthz")
echo "end: /healthz $code $(cat "$work/h.json")"
echo "end: samples $(metric nadc_diagnostics_samples_total), NIS mean $(metric nadc_nis_mean), innovation $(metric nadc_innovation_norm_filtered)"
[ "$checked_metrics" -eq 1 ] || fail "never read /metrics with robot 1 while running"
[ "$(metric nadc_diagnostics_samples_total)" = 3001 ] || fail "monitor saw $(metric nadc_diagnostics_samples_total) of 3001 diagnostics"
[ "$(metric nadc_state_samples_total)" = 3001 ] || fail "monitor saw $(metric nadc_state_samples_total) of 3001 states"
[ "$code" = 200 ] || fail "/healthz $code after the estimator adapted"
grep -q '"status":"OK"' "$work/h.json" || fail "end body: $(cat "$work/h.json")"
[ "$(metric nadc_health_state)" = 0 ] || fail "health state $(metric nadc_health_state) at the end"
echo "polled: DEGRADED seen over HTTP=$seen_degraded, OK again=$seen_ok_after"
[ $seen_degraded -eq 1 ] || fail "/healthz never said DEGRADED (503) after the disturbance"

# The log: each change once (OK at start, DEGRADED at ~10 s, OK again), not once per sample.
grep 'robot 1:' "$work/logs/monitor.log" >"$work/changes.txt" || true
cat "$work/changes.txt"
degraded_line=$(grep -m1 -- '-> DEGRADED' "$work/changes.txt") || fail "no DEGRADED log line"
t=$(echo "$degraded_line" | sed -n 's/.*at t = \([0-9.]*\) s.*/\1/p')
awk -v t="$t" 'BEGIN { exit !(t >= 10.0 && t < 11.0) }' || fail "DEGRADED logged at t = $t s"
grep -q -- '(new) -> OK at t = 0.00 s' "$work/changes.txt" || fail "no OK at the start"
grep -q -- 'DEGRADED -> OK' "$work/changes.txt" || fail "no DEGRADED -> OK log line"
n=$(grep -c -- ' -> ' "$work/changes.txt")
[ "$n" -le 6 ] || fail "$n state changes logged: flapping or logging per sample"

# HealthStatus (durable) carried the same states, with the reason.
# system status of robot 1 in order: OK, then DEGRADED, then OK
grep '"service":"system"' "$work/health.jsonl" | sed -n 's/.*"level":"\([A-Z]*\)".*/\1/p' | uniq \
  | tr '\n' ' ' >"$work/levels.txt"
echo "HealthStatus levels: $(cat "$work/levels.txt")"
grep -q '^OK DEGRADED OK' "$work/levels.txt" || fail "HealthStatus sequence: $(cat "$work/levels.txt")"
grep -q '"code":"innovation_high"' "$work/health.jsonl" || fail "no innovation_high reason"
grep -q '"service":"controller"' "$work/health.jsonl" || fail "no per-service HealthStatus"
ok "/metrics and /healthz while running, DEGRADED after the disturbance and OK again, logged once, HealthStatus in order"
finish
