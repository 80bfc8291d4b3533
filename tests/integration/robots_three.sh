#!/usr/bin/env bash
# GIVEN three robots in lockstep, deterministic mode
# WHEN nadc up --robots 3 runs
# THEN there are three traces, robot 1's equals nadc sim's, robots 2 and 3 are the same
#      motion translated by the fleet spacing (independent estimator states, no crosstalk).
source "$(dirname "$0")/../support/lib.sh"
enter_private_netns "$@"
setup_work
"$NADC_BIN_DIR/nadc" sim --deterministic --duration 10 --controller adaptive --out "$work/sim" > /dev/null
timeout 120 $(weighted) "$NADC_BIN_DIR/nadc" up --deterministic --duration 10 --controller adaptive --robots 3 \
  --domain "$domain" --quiet --out "$work/up" > "$work/up.txt" || {
  cat "$work/up.txt"; tail -n 20 "$work"/up/logs/*.log; fail "nadc up failed"; }
for i in 1 2 3; do
  f="$work/up/robot_$i/trace_adaptive.csv"
  [ -f "$f" ] || fail "no trace for robot $i"
  [ "$(wc -l < "$f")" -eq 202 ] || fail "robot $i: $(wc -l < "$f") lines, expected 202"
done
cmp "$work/sim/trace_adaptive.csv" "$work/up/robot_1/trace_adaptive.csv" || fail "robot 1 differs from nadc sim"
ok "robot 1 identical to nadc sim"
python3 - "$work/up" <<'PY' || fail "robots 2 and 3 are not robot 1 translated"
import csv, sys
def load(i):
    with open(f"{sys.argv[1]}/robot_{i}/trace_adaptive.csv") as f:
        return list(csv.DictReader(f))
r = {i: load(i) for i in (1, 2, 3)}
for i in (2, 3):
    dx = float(r[i][0]["x"]) - float(r[1][0]["x"])
    assert abs(dx - 10.0 * (i - 1)) < 1e-9, f"robot {i} start offset {dx}"
    worst = max(abs((float(b["x"]) - float(a["x"])) - dx) + abs(float(a["y"]) - float(b["y"]))
                for a, b in zip(r[1], r[i]))
    errs = max(abs(float(a["err_norm"]) - float(b["err_norm"])) for a, b in zip(r[1], r[i]))
    assert worst < 1e-6 and errs < 1e-6, f"robot {i}: motion differs by {worst}, error by {errs}"
    print(f"ok: robot {i} = robot 1 shifted by {dx} m (max deviation {worst:.2e} m)")
PY
finish
