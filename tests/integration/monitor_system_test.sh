#!/bin/sh
# dds test: nadc-monitor watching the real plant, controller and planner in lockstep.
#   - /metrics is valid Prometheus text with every nadc series for robot 1 (while running)
#   - /healthz answers 200 + "OK" before the disturbance at 10 s
#   - the monitor turns DEGRADED when the payload and wheel fault hit (t = 10 s), logs it once,
#     and comes back to OK after the estimator adapts; HealthStatus says the same
# Usage (inside tests/support/netns_run.sh): monitor_system_test.sh BIN_DIR
set -eu
BIN=$1
DOMAIN=$(( $$ % 150 + 60 ))
WORK=$(mktemp -d /tmp/nadc_monitor_test.XXXXXX)
PORT=9464
PIDS=""
cleanup() {
  for p in $PIDS; do kill "$p" 2>/dev/null || true; done
  for p in $PIDS; do wait "$p" 2>/dev/null || true; done
  rm -rf "$WORK"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  for f in "$WORK"/*.log; do echo "== $f" >&2; tail -n 30 "$f" >&2; done
  exit 1
}
# Rules of this test: the innovation rule alone decides DEGRADED/OK (the NIS-rate rule needs
# ~10 simulated minutes to clear on the paper's scenario; health_rules_test covers that).
SCEN="--domain $DOMAIN --mode lockstep --set timing.duration_s=150 \
  --set health.nis_rate_degraded=1 --set health.nis_rate_clear=0.9 --log-level info"

timeout 240 "$BIN/nadc-monitor" $SCEN --http 127.0.0.1:$PORT --publish-period 0.2 \
  >"$WORK/monitor.log" 2>&1 &
PIDS="$PIDS $!"
# HTTP is up before any robot: /healthz must say 503 "no robot seen yet".
i=0
until curl -s -o "$WORK/h0.json" -w '%{http_code}' "http://127.0.0.1:$PORT/healthz" \
    >"$WORK/code0" 2>/dev/null; do
  i=$((i + 1)); [ $i -lt 100 ] || fail "monitor HTTP never came up"; sleep 0.1
done
[ "$(cat "$WORK/code0")" = 503 ] || fail "/healthz before any robot: $(cat "$WORK/code0")"
grep -q 'no robot seen yet' "$WORK/h0.json" || fail "/healthz body: $(cat "$WORK/h0.json")"

# A HealthStatus observer that joins now (durable topic), as a user would.
timeout 240 "$BIN/nadc" echo HealthStatus --json --domain $DOMAIN >"$WORK/health.jsonl" \
  2>"$WORK/echo.log" &
PIDS="$PIDS $!"

timeout 240 "$BIN/nadc-controller" $SCEN --wait-readers 1 --torque-observers 1 \
  >"$WORK/controller.log" 2>&1 &
PIDS="$PIDS $!"
timeout 240 "$BIN/nadc-planner" $SCEN --robot-id 1 --wait-readers 2 >"$WORK/planner.log" 2>&1 &
PIDS="$PIDS $!"
timeout 240 "$BIN/nadc-plant" $SCEN --robot-id 1 --wait-readers 3 >"$WORK/plant.log" 2>&1 &
PLANT=$!
PIDS="$PIDS $PLANT"

metric() {  # metric NAME: the value of NAME{robot="1"} in $WORK/metrics.txt
  awk -v n="$1" '$1 == n"{robot=\"1\"}" { print $2 }' "$WORK/metrics.txt"
}
# Lockstep runs 150 s of simulated time in a few seconds: poll until the plant is done.
seen_degraded=0; seen_ok_after=0; checked_metrics=0
deadline=$(( $(date +%s) + 90 ))
until grep -q 'run finished' "$WORK/plant.log"; do
  [ "$(date +%s)" -lt $deadline ] || fail "run did not finish in time"
  kill -0 $PLANT 2>/dev/null || fail "plant exited early"
  curl -s "http://127.0.0.1:$PORT/metrics" >"$WORK/metrics.txt" || { sleep 0.05; continue; }
  code=$(curl -s -o "$WORK/h.json" -w '%{http_code}' "http://127.0.0.1:$PORT/healthz" || true)
  state=$(metric nadc_health_state)
  [ -n "$state" ] || { sleep 0.02; continue; }
  if [ $checked_metrics -eq 0 ]; then  # while running: every series present for robot 1
    "$BIN/health_metrics_check" 1 <"$WORK/metrics.txt" >"$WORK/metrics_check.txt" \
      2>"$WORK/metrics_check.err" || fail "/metrics: $(cat "$WORK/metrics_check.err")"
    checked_metrics=1
  fi
  case "$state" in
    0) [ $seen_degraded -eq 0 ] || seen_ok_after=1 ;;  # (the run moves on between two GETs)
    1) if [ "$code" = 503 ] && grep -q '"status":"DEGRADED"' "$WORK/h.json"; then
         grep -q '"code":"innovation_high"' "$WORK/h.json" || fail "no reason: $(cat "$WORK/h.json")"
         seen_degraded=1
       fi ;;
    *) fail "unexpected health state $state: $(cat "$WORK/h.json")" ;;
  esac
  sleep 0.02
done
sleep 1.5  # the monitor drains its queue and publishes
curl -s "http://127.0.0.1:$PORT/metrics" >"$WORK/metrics.txt" || fail "no /metrics at the end"
"$BIN/health_metrics_check" 1 <"$WORK/metrics.txt" >"$WORK/metrics_check.txt" \
  2>"$WORK/metrics_check.err" || fail "/metrics at the end: $(cat "$WORK/metrics_check.err")"
code=$(curl -s -o "$WORK/h.json" -w '%{http_code}' "http://127.0.0.1:$PORT/healthz")
echo "end: /healthz $code $(cat "$WORK/h.json")"
echo "end: samples $(metric nadc_diagnostics_samples_total), NIS mean $(metric nadc_nis_mean), innovation $(metric nadc_innovation_norm_filtered)"
[ "$checked_metrics" -eq 1 ] || fail "never read /metrics with robot 1 while running"
[ "$(metric nadc_diagnostics_samples_total)" = 3001 ] || fail "monitor saw $(metric nadc_diagnostics_samples_total) of 3001 diagnostics"
[ "$(metric nadc_state_samples_total)" = 3001 ] || fail "monitor saw $(metric nadc_state_samples_total) of 3001 states"
[ "$code" = 200 ] || fail "/healthz $code after the estimator adapted"
grep -q '"status":"OK"' "$WORK/h.json" || fail "end body: $(cat "$WORK/h.json")"
[ "$(metric nadc_health_state)" = 0 ] || fail "health state $(metric nadc_health_state) at the end"
echo "polled: DEGRADED seen over HTTP=$seen_degraded, OK again=$seen_ok_after"
[ $seen_degraded -eq 1 ] || fail "/healthz never said DEGRADED (503) after the disturbance"

# The log: each change once (OK at start, DEGRADED at ~10 s, OK again), not once per sample.
grep 'robot 1:' "$WORK/monitor.log" >"$WORK/changes.txt" || true
cat "$WORK/changes.txt"
degraded_line=$(grep -m1 -- '-> DEGRADED' "$WORK/changes.txt") || fail "no DEGRADED log line"
t=$(echo "$degraded_line" | sed -n 's/.*at t = \([0-9.]*\) s.*/\1/p')
awk -v t="$t" 'BEGIN { exit !(t >= 10.0 && t < 11.0) }' || fail "DEGRADED logged at t = $t s"
grep -q -- '(new) -> OK at t = 0.00 s' "$WORK/changes.txt" || fail "no OK at the start"
grep -q -- 'DEGRADED -> OK' "$WORK/changes.txt" || fail "no DEGRADED -> OK log line"
n=$(grep -c -- ' -> ' "$WORK/changes.txt")
[ "$n" -le 6 ] || fail "$n state changes logged: flapping or logging per sample"

# HealthStatus (durable) carried the same states, with the reason.
# system status of robot 1 in order: OK, then DEGRADED, then OK
grep '"service":"system"' "$WORK/health.jsonl" | sed -n 's/.*"level":"\([A-Z]*\)".*/\1/p' | uniq \
  | tr '\n' ' ' >"$WORK/levels.txt"
echo "HealthStatus levels: $(cat "$WORK/levels.txt")"
grep -q '^OK DEGRADED OK' "$WORK/levels.txt" || fail "HealthStatus sequence: $(cat "$WORK/levels.txt")"
grep -q '"code":"innovation_high"' "$WORK/health.jsonl" || fail "no innovation_high reason"
grep -q '"service":"controller"' "$WORK/health.jsonl" || fail "no per-service HealthStatus"
echo "PASS"
