#!/bin/sh
# GIVEN the paper scenario in deterministic mode for 20 s
# WHEN it runs in one process (nadc sim) and over DDS in lockstep (nadc up)
# THEN both traces are identical text, every column, for both controllers.
. "$(dirname "$0")/common.sh"
"$BIN/nadc" sim --deterministic --duration 20 --controller both --out "$WORK/sim" > "$WORK/sim.txt"
timeout 120 "$BIN/nadc" up --deterministic --duration 20 --controller both --domain "$DOMAIN" \
  --quiet --out "$WORK/up" > "$WORK/up.txt" || { cat "$WORK/up.txt"; cat "$WORK"/up/logs/*.log; fail "nadc up failed"; }
cat "$WORK/up.txt"
for c in adaptive nonadaptive; do
  rows=$(wc -l < "$WORK/up/trace_$c.csv")
  # Positive control: a real trace (header + k = 0 … 400), not two empty files.
  [ "$rows" -eq 402 ] || fail "$c: nadc up trace has $rows lines, expected 402"
  cmp "$WORK/sim/trace_$c.csv" "$WORK/up/trace_$c.csv" || {
    diff "$WORK/sim/trace_$c.csv" "$WORK/up/trace_$c.csv" | head -5
    fail "$c: DDS lockstep trace differs from nadc sim"; }
  ok "$c trace identical to nadc sim ($rows lines)"
done
# Negative control of the comparison itself: a different seed-free change must differ.
"$BIN/nadc" sim --deterministic --duration 20 --controller adaptive --set controller.kd=0.4 \
  --out "$WORK/sim_kd" > /dev/null
if cmp -s "$WORK/sim/trace_adaptive.csv" "$WORK/sim_kd/trace_adaptive.csv"; then
  fail "comparison cannot tell two different runs apart"
fi
[ -s "$WORK/up/metrics.json" ] || fail "no metrics.json"
ok "metrics.json written"
