#!/usr/bin/env bash
# GIVEN the paper scenario with the robot in MuJoCo (plant.engine=mujoco), noise on, seed 7,
# for 10 s
# WHEN it runs in one process (nadc sim) and over DDS in lockstep (nadc up: nadc-plant steps
# MuJoCo)
# THEN both traces are identical text, every column, for both controllers.
source "$(dirname "$0")/../support/lib.sh"
enter_private_netns "$@"
setup_work
args=(--seed 7 --duration 10 --controller both --set plant.engine=mujoco)
"$NADC_BIN_DIR/nadc" sim "${args[@]}" --out "$work/sim" > "$work/sim.txt"
timeout 150 $(weighted) "$NADC_BIN_DIR/nadc" up "${args[@]}" --domain "$domain" \
  --quiet --out "$work/up" > "$work/up.txt" || { cat "$work/up.txt"; cat "$work"/up/logs/*.log; fail "nadc up failed"; }
cat "$work/up.txt"
same_traces "$work/sim" "$work/up" 202  # header + k = 0 … N
# Negative control: the analytic plant under the same scenario gives another trace (so the
# traces above really come from MuJoCo), and both runs wrote the robot they ran.
"$NADC_BIN_DIR/nadc" sim --seed 7 --duration 10 --controller adaptive --out "$work/sim_model" > /dev/null
if cmp -s "$work/sim/trace_adaptive.csv" "$work/sim_model/trace_adaptive.csv"; then
  fail "the MuJoCo run cannot be told from the analytic one"
fi
[ -s "$work/up/robot.xml" ] && [ -s "$work/sim/robot.xml" ] || fail "no robot.xml written"
cmp "$work/sim/robot.xml" "$work/up/robot.xml" || fail "the two runs wrote different robots"
ok "robot.xml written, and the analytic plant's trace differs"
finish
