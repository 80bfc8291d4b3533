#!/usr/bin/env bash
# GIVEN the paper scenario in realtime mode for 10 s
# WHEN nadc up --standby runs it: a hot standby (ownership strength 50) beside the primary (100)
# THEN the robot tracks as with one controller, the standby ran in shadow and answered every
#   state, the monitor named the primary as the owner; and a standby in lockstep mode, where
#   WheelTorque is SHARED, is refused with a clear error by nadc up and by nadc-controller.
source "$(dirname "$0")/../support/lib.sh"
enter_private_netns "$@"
setup_work
timeout 60 $(weighted) "$NADC_BIN_DIR/nadc" up --standby --mode realtime --duration 10 \
  --controller adaptive --scenario "$NADC_SOURCE_DIR/deploy/scenarios/paper.yaml" --seed 3 \
  --domain "$domain" --quiet --out "$work/up" > "$work/up.txt" || {
  cat "$work/up.txt"; tail -n 20 "$work"/up/logs/*.log; fail "nadc up --standby failed"; }
cat "$work/up.txt"
check "the standby ran in shadow (ownership strength 50)" \
  grep -E -m1 "$work/up/logs/nadc-controller-standby.log" -e 'ownership strength 50: standby'
check "the standby answered the robot from its first state" \
  grep -E -m1 "$work/up/logs/nadc-controller-standby.log" -e 'robot 1: first step k = 0'
# The first command may come from either (the standby's writer can match first); the owner is
# then the primary, the stronger, from its first command on.
owner=$(grep -E 'robot 1: (commands from controller|its commands come from another controller)' \
  "$work/up/logs/nadc-monitor.log" | tail -1)
check "the monitor names the primary (strength 100) as the robot's owner: ${owner#*] }" \
  grep -q -E 'writer [0-9a-f]+,? \(?strength=100 ' <<<"$owner"
check "the robot tracks (error over [5, 10] s below 0.1 m)" python3 - "$work/up/trace_adaptive.csv" <<'PY'
import csv, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if float(r["t"]) >= 5.0]
assert len(rows) >= 90, f"{len(rows)} rows over [5, 10] s"
print(f"max error over [5, 10] s: {max(float(r['err_norm']) for r in rows):.4f} m")
assert max(float(r["err_norm"]) for r in rows) < 0.1
PY

code=0
"$NADC_BIN_DIR/nadc" up --standby --mode lockstep --duration 1 --domain "$domain" --quiet \
  --out "$work/lockstep" > "$work/lockstep.txt" 2>&1 || code=$?
check "nadc up --standby in lockstep is refused (exit $code, 2 expected): $(head -c 160 "$work/lockstep.txt")" \
  bash -c "[ $code -eq 2 ] && grep -q -- '--standby needs --mode realtime' '$work/lockstep.txt'"
code=0
timeout 20 "$NADC_BIN_DIR/nadc-controller" --standby --mode lockstep --domain "$domain" \
  > "$work/controller.txt" 2>&1 || code=$?
check "nadc-controller --standby in lockstep is refused (exit $code, 2 expected)" \
  bash -c "[ $code -eq 2 ] && grep -q 'need timing.mode realtime' '$work/controller.txt'"
finish
