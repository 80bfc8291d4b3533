#!/bin/sh
# dds test: while `nadc up` runs two robots, nadc-monitor's /metrics is valid Prometheus text
# with every nadc series for robot 1 and robot 2, and /healthz lists both robots; then
# `nadc plot` draws the run's outputs.
# Usage (inside tests/support/netns_run.sh): monitor_with_up_test.sh BIN_DIR
set -eu
BIN=$1
DOMAIN=$(( $$ % 150 + 60 ))
WORK=$(mktemp -d /tmp/nadc_monitor_up_test.XXXXXX)
UP=""
cleanup() {
  [ -z "$UP" ] || kill "$UP" 2>/dev/null || true
  [ -z "$UP" ] || wait "$UP" 2>/dev/null || true
  rm -rf "$WORK"
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; tail -n 30 "$WORK/up.log" >&2; exit 1; }
timeout 240 "$BIN/nadc" up --controller adaptive --robots 2 --duration 60 --domain $DOMAIN \
  --out "$WORK/out" >"$WORK/up.log" 2>&1 &
UP=$!
checked=0
while kill -0 $UP 2>/dev/null; do
  if [ $checked -eq 0 ] && curl -s "http://127.0.0.1:9464/metrics" >"$WORK/metrics.txt" 2>/dev/null \
      && grep -q 'nadc_health_state{robot="2"}' "$WORK/metrics.txt"; then
    "$BIN/health_metrics_check" 1 2 <"$WORK/metrics.txt" >"$WORK/check.txt" 2>"$WORK/check.err" \
      || fail "/metrics: $(cat "$WORK/check.err")"
    curl -s "http://127.0.0.1:9464/healthz" >"$WORK/healthz.json" || fail "no /healthz"
    grep -q '"robot":1' "$WORK/healthz.json" && grep -q '"robot":2' "$WORK/healthz.json" \
      || fail "/healthz: $(cat "$WORK/healthz.json")"
    checked=1
    echo "checked /metrics and /healthz while nadc up ran: $(cat "$WORK/check.err")"
  fi
  sleep 0.02
done
wait $UP || fail "nadc up failed"
UP=""
[ $checked -eq 1 ] || fail "never saw both robots on /metrics while nadc up ran"
"$BIN/nadc" plot "$WORK/out" >"$WORK/plot.txt" 2>&1 || fail "plot: $(cat "$WORK/plot.txt")"
[ -s "$WORK/out/robot_2/fig4.png" ] && [ -s "$WORK/out/robot_1/estimator_adaptive.png" ] || fail "plot: $(cat "$WORK/plot.txt")"
echo "PASS"
