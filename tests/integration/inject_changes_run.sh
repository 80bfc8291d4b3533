#!/usr/bin/env bash
# GIVEN a realtime, deterministic run without scheduled disturbances
# WHEN a payload Disturbance is sent at ~3 s and a waypoint PlanRequest at ~6 s
# THEN up to the disturbance the trace equals the undisturbed in-process one, the plant
#      changes after it (the torque needed changes), and the reference changes after the plan.
source "$(dirname "$0")/../support/lib.sh"
enter_private_netns "$@"
setup_work
SET="--set disturbance.payload_enabled=false --set disturbance.fault_enabled=false"
"$NADC_BIN_DIR/nadc" sim --deterministic --duration 10 --controller adaptive $SET --out "$work/sim" >/dev/null
timeout 60 $(weighted) "$NADC_BIN_DIR/nadc" up --mode realtime --deterministic --duration 10 --controller adaptive \
  $SET --domain "$domain" --quiet --out "$work/up" > "$work/up.txt" 2>&1 &
UP=$!
children+=($UP)
sleep 4
run_probe send_payload send --hold 1 payload || fail "send payload"
sleep 1
run_probe send_plan send --hold 1 waypoints || fail "send plan"
wait $UP || { cat "$work/up.txt"; tail -n 20 "$work"/up/logs/*.log; fail "nadc up failed"; }
grep -q "robot 1: disturbance 1 (payload) queued" "$work/up/logs/nadc-plant.log" || fail "plant did not take the disturbance"
grep -q "robot 1: plan 1 accepted" "$work/up/logs/nadc-planner.log" || fail "planner did not take the plan"
python3 - "$work/sim/trace_adaptive.csv" "$work/up/trace_adaptive.csv" <<'PY' || fail "the changes did not show"
import csv, sys
sim = {r["k"]: r for r in csv.DictReader(open(sys.argv[1]))}
up = list(csv.DictReader(open(sys.argv[2])))
# Realtime: a row whose samples did not all reach the recorder is left out (and reported).
assert len(sim) == 201 and len(up) >= 190, (len(sim), len(up))
def first_diff(col, tol):
    for b in up:
        a = sim[b["k"]]
        if abs(float(a[col]) - float(b[col])) > tol:
            return float(a["t"])
    return None
t_plant = first_diff("tau_r", 1e-6)
t_ref = first_diff("x_r", 1e-9)
print(f"torque first departs from the undisturbed run at t = {t_plant} s, reference at {t_ref} s")
# Positive control: before the first message arrived the run equals nadc sim (deterministic,
# so the realtime loop on time computes the same numbers).
assert t_plant is not None and 1.0 < t_plant < 9.0, t_plant
assert t_ref is not None and t_plant < t_ref < 9.9, t_ref
PY
ok "disturbance changed the plant, plan request changed the reference"
finish
