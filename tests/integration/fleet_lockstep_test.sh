#!/usr/bin/env bash
# fleet test (lockstep): `nadc up --robots N` serves the whole fleet with 4 service processes
# (plant, planner, controller, monitor), and every robot's trace equals, bit for bit, the
# in-process run of that robot (`nadc sim --robots N`: same scenario, fleet offset and noise
# seed), so one process per role changes nothing a robot sees; likewise with two controller
# shards (`--controllers 2`, 20 robots).
# Usage: fleet_lockstep_test.sh BIN_DIR [ROBOTS] [DURATION_S]
source "$(dirname "$0")/../support/lib.sh"
enter_private_netns "$@"
setup_work
robots=${2:-100} duration=${3:-20}
steps=$(awk -v d="$duration" 'BEGIN { printf "%d", d / 0.05 + 0.5 }')
"$NADC_BIN_DIR/nadc" sim --robots "$robots" --duration "$duration" --controller adaptive \
  --out "$work/sim" --no-robot-figures >"$work/sim.txt" || { cat "$work/sim.txt"; fail "nadc sim --robots failed"; }
t0=$(date +%s.%N)
timeout 900 $(weighted) "$NADC_BIN_DIR/nadc" up --robots "$robots" --duration "$duration" \
  --controller adaptive --domain "$domain" --quiet --out "$work/up" >"$work/up.txt" 2>&1 || {
  cat "$work/up.txt"; tail -n 20 "$work"/up/logs/*.log; fail "nadc up --robots $robots failed"; }
wall=$(awk -v t0="$t0" -v t1="$(date +%s.%N)" 'BEGIN { printf "%.1f", t1 - t0 }')
grep -E '^ran ' "$work/up.txt" | sed 's/^/  /'
echo "  $((robots * (steps + 1))) robot-steps in $wall s wall (nadc up, start-up included)"
services=$(cd "$work/up/logs" && ls -- *.log | tr '\n' ' ')
check "4 service processes served $robots robots: $services" \
  test "$(ls "$work/up/logs" | wc -l)" -eq 4
check "the plant process simulated every robot" \
  test "$(grep -c 'run finished at step' "$work/up/logs/nadc-plant.log")" -eq "$robots"
differ=() short=()
for i in $(seq 1 "$robots"); do
  f="$work/up/robot_$i/trace_adaptive.csv"
  [ "$(wc -l <"$f" 2>/dev/null || echo 0)" -eq $((steps + 2)) ] || short+=("$i")
  cmp -s "$work/sim/robot_$i/trace_adaptive.csv" "$f" || differ+=("$i")
done
check "every robot's trace has its $((steps + 1)) rows (short: ${short[*]:-none})" test ${#short[@]} -eq 0
check "every robot's trace equals its in-process run bit for bit (differ: ${differ[*]:-none})" \
  test ${#differ[@]} -eq 0
# Lockstep batches (docs/TOPICS.md): the plant sends the states of a pass as one sample; the
# robots advance together, so a batch carries about the whole fleet (one per robot: 1.0).
per_batch=$(sed -n 's/.*RobotState: [0-9]* states sent in [0-9]* batches (\([0-9.]*\) per batch).*/\1/p' \
  "$work/up/logs/nadc-plant.log")
check "the plant sent its states in batches of ${per_batch:-?} on average (> $robots / 4)" \
  awk -v b="${per_batch:-0}" -v n="$robots" 'BEGIN { exit !(b > n / 4) }'
check "fleet.csv has a row per robot and window" \
  test "$(grep -c ',adaptive,' "$work/up/fleet.csv")" -ge "$robots"
check "fleet.png drawn" test -s "$work/up/fleet.png"
missing=()
for i in $(seq 1 "$robots"); do [ -s "$work/up/robot_$i/fig4.png" ] || missing+=("$i"); done
check "every robot's fig4.png drawn (missing: ${missing[*]:-none})" test ${#missing[@]} -eq 0
check "nadc sim --no-robot-figures drew none" test ! -e "$work/sim/robot_1/fig4.png"

# Two controller shards (robot_id mod 2), each stepping its robots on 2 threads: every robot is
# served by exactly one controller, and by one of its threads, so the traces are again the
# in-process runs, bit for bit.
timeout 600 $(weighted) "$NADC_BIN_DIR/nadc" up --robots 20 --controllers 2 --threads 2 --duration "$duration" \
  --controller adaptive --domain "$domain" --quiet --out "$work/shards" --no-robot-figures >"$work/shards.txt" 2>&1 || {
  cat "$work/shards.txt"; tail -n 20 "$work"/shards/logs/*.log; fail "nadc up --controllers 2 failed"; }
differ=()
for i in $(seq 1 20); do
  cmp -s "$work/sim/robot_$i/trace_adaptive.csv" "$work/shards/robot_$i/trace_adaptive.csv" || differ+=("$i")
done
check "2 controller shards of 2 threads: every robot's trace equals its in-process run (differ: ${differ[*]:-none})" \
  test ${#differ[@]} -eq 0
for i in 0 1; do
  check "shard $i served 10 robots" \
    test "$(grep -c 'serving robot' "$work/shards/logs/nadc-controller-shard$i.log")" -eq 10
done
finish
