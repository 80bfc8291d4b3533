#!/usr/bin/env bash
# dds test: while `nadc up` runs two robots, nadc-monitor's /metrics is valid Prometheus text
# with every nadc series for robot 1 and robot 2, and /healthz lists both robots; then
# `nadc plot` draws the run's outputs.
source "$(dirname "$0")/../support/lib.sh"
enter_private_netns "$@"
setup_work
# `nadc up` without the services' CPU weight: its lockstep run (60 s x 2 robots) goes as fast
# as it gets CPU, and /metrics is polled while it runs: at nice -10 it ran in 2.4 s, over
# before a poll had both robots (1 of 2 runs); at nice 0 it takes ~20 s.
timeout 240 "$NADC_BIN_DIR/nadc" up --controller adaptive --robots 2 --duration 60 \
  --domain "$domain" --out "$work/out" >"$work/logs/up.log" 2>&1 &
UP=$!
children+=($UP)
checked=0
while alive $UP; do
  if [ $checked -eq 0 ] && curl -s "http://127.0.0.1:9464/metrics" >"$work/metrics.txt" 2>/dev/null \
      && grep -q 'nadc_health_state{robot="2"}' "$work/metrics.txt"; then
    "$NADC_BIN_DIR/health_metrics_check" 1 2 <"$work/metrics.txt" >"$work/check.txt" 2>"$work/check.err" \
      || fail "/metrics: $(cat "$work/check.err")"
    curl -s "http://127.0.0.1:9464/healthz" >"$work/healthz.json" || fail "no /healthz"
    grep -q '"robot":1' "$work/healthz.json" && grep -q '"robot":2' "$work/healthz.json" \
      || fail "/healthz: $(cat "$work/healthz.json")"
    checked=1
    ok "checked /metrics and /healthz while nadc up ran: $(cat "$work/check.err")"
  fi
  sleep 0.02
done
wait $UP || fail "nadc up failed"
[ $checked -eq 1 ] || fail "never saw both robots on /metrics while nadc up ran"
"$NADC_BIN_DIR/nadc" plot "$work/out" >"$work/plot.txt" 2>&1 || fail "plot: $(cat "$work/plot.txt")"
[ -s "$work/out/robot_2/fig4.png" ] && [ -s "$work/out/robot_1/estimator_adaptive.png" ] || fail "plot: $(cat "$work/plot.txt")"
ok "nadc plot drew both robots' figures"
finish
