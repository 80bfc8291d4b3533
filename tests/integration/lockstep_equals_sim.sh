#!/usr/bin/env bash
# GIVEN the paper scenario in deterministic mode for 20 s
# WHEN it runs in one process (nadc sim) and over DDS in lockstep (nadc up)
# THEN both traces are identical text, every column, for both controllers.
source "$(dirname "$0")/../support/lib.sh"
enter_private_netns "$@"
setup_work
"$NADC_BIN_DIR/nadc" sim --deterministic --duration 20 --controller both --out "$work/sim" > "$work/sim.txt"
timeout 120 $(weighted) "$NADC_BIN_DIR/nadc" up --deterministic --duration 20 --controller both --domain "$domain" \
  --quiet --out "$work/up" > "$work/up.txt" || { cat "$work/up.txt"; cat "$work"/up/logs/*.log; fail "nadc up failed"; }
cat "$work/up.txt"
same_traces "$work/sim" "$work/up" 402  # header + k = 0 … N
# Negative control of the comparison itself: a different seed-free change must differ.
"$NADC_BIN_DIR/nadc" sim --deterministic --duration 20 --controller adaptive --set controller.kd=0.4 \
  --out "$work/sim_kd" > /dev/null
if cmp -s "$work/sim/trace_adaptive.csv" "$work/sim_kd/trace_adaptive.csv"; then
  fail "comparison cannot tell two different runs apart"
fi
[ -s "$work/up/metrics.json" ] || fail "no metrics.json"
ok "metrics.json written"
finish
