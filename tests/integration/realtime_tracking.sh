#!/usr/bin/env bash
# GIVEN the paper scenario in realtime mode, T = 50 ms, for 10 s
# WHEN nadc up --mode realtime runs on an idle machine
# THEN the robot keeps tracking (error bounded) and no interval ran on a stale command.
source "$(dirname "$0")/../support/lib.sh"
enter_private_netns "$@"
setup_work
timeout 60 $(weighted) "$NADC_BIN_DIR/nadc" up --mode realtime --duration 10 --controller adaptive --seed 3 \
  --domain "$domain" --quiet --out "$work/up" > "$work/up.txt" || {
  cat "$work/up.txt"; tail -n 20 "$work"/up/logs/*.log; fail "nadc up failed"; }
cat "$work/up.txt"
# No missed deadline on an idle machine. On a loaded one (load average above the core count,
# e.g. a parallel build) a few late intervals are scheduling, not nadc: tolerate up to 2 %.
stale=$(sed -n 's/^robot 1: \([0-9]*\) stale intervals.*/\1/p' "$work/up.txt")
stale=${stale:-0}
load=$(cut -d' ' -f1 /proc/loadavg)
if python3 -c "import os,sys; sys.exit(0 if $load < os.cpu_count() else 1)"; then allowed=0; else allowed=4; fi
[ "$stale" -le "$allowed" ] || fail "missed deadlines: $stale stale intervals (allowed $allowed at load $load)"
echo "stale intervals: $stale (allowed $allowed at load average $load)"
grep -q "x real time" "$work/up.txt" || fail "no run summary"
python3 - "$work/up/trace_adaptive.csv" <<'PY' || fail "tracking not bounded"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
# Realtime: a row whose samples did not all reach the recorder is left out (nadc up reports
# it); a loaded machine may lose a few, never most.
assert len(rows) >= 190, f"{len(rows)} rows, expected 201"
t = [float(r["t"]) for r in rows]
assert abs(t[-1] - 10.0) < 0.2
late = [float(r["err_norm"]) for r in rows if float(r["t"]) >= 5.0]
start = float(rows[0]["err_norm"])
print(f"ok: error at t=0 {start:.3f}, max over [5,10] s {max(late):.4f}")
assert start > 0.2, "positive control: the robot starts off the reference"
assert max(late) < 0.1, "error over [5, 10] s should stay small"
PY
ok "realtime tracking bounded, stale intervals within the limit"
finish
