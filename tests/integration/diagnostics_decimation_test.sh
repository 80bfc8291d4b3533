#!/usr/bin/env bash
# fleet test (lockstep): diagnostics.every_n_steps = 10. The controller publishes each robot's
# EstimatorDiagnostics of steps k = 0, 10, 20, ... only; the loop itself is unchanged: every
# robot's trace equals its in-process run bit for bit in every column but the estimator's,
# which hold the in-process values on the steps with diagnostics and NaN on the others; the
# monitor judged exactly those diagnostics. Positive control: the same run with n = 1 has
# every row's estimator columns.
# Usage: diagnostics_decimation_test.sh BIN_DIR
source "$(dirname "$0")/../support/lib.sh"
enter_private_netns "$@"
setup_work
robots=3 duration=10 n=10
steps=$(awk -v d="$duration" 'BEGIN { printf "%d", d / 0.05 + 0.5 }')
"$NADC_BIN_DIR/nadc" sim --robots "$robots" --duration "$duration" --controller adaptive \
  --out "$work/sim" --no-robot-figures >"$work/sim.txt" || { cat "$work/sim.txt"; fail "nadc sim failed"; }
for every in 1 "$n"; do
  timeout 300 $(weighted) "$NADC_BIN_DIR/nadc" up --robots "$robots" --duration "$duration" \
    --controller adaptive --domain "$domain" --quiet --no-robot-figures \
    --set diagnostics.every_n_steps="$every" --out "$work/up$every" >"$work/up$every.txt" 2>&1 || {
    cat "$work/up$every.txt"; tail -n 20 "$work/up$every"/logs/*.log; fail "nadc up (n = $every) failed"; }
done
# Columns 14-24 (innov_r … tau_cmd_l) come from the diagnostics; the others from the plant, the
# planner and the torque.
compare() {  # compare SIM_CSV UP_CSV N: prints what differs, nothing if all is as expected
  awk -F, -v n="$3" 'NR == FNR { sim[FNR] = $0; next }
    { split(sim[FNR], s, ","); k = $1
      for (c = 1; c <= NF; ++c) {
        estimator = c >= 14 && c <= 24
        if (FNR == 1 || !estimator || k % n == 0) { if ($c != s[c]) bad = bad " row " FNR " column " c ": " $c " vs " s[c] ";" }
        else if ($c != "nan") bad = bad " row " FNR " column " c ": " $c ", not nan;"
        if (length(bad) > 300) { print bad; exit } } }
    END { if (bad != "") print bad }' "$1" "$2"
}
for every in 1 "$n"; do
  for r in $(seq 1 "$robots"); do
    f="$work/up$every/robot_$r/trace_adaptive.csv"
    check "n = $every, robot $r: $((steps + 1)) rows" test "$(($(wc -l <"$f") - 1))" -eq $((steps + 1))
    diff=$(compare "$work/sim/robot_$r/trace_adaptive.csv" "$f" "$every")
    check "n = $every, robot $r: the trace is the in-process run's${diff:+ ($diff)}" test -z "$diff"
  done
done
with=$(((steps + n) / n))  # k = 0, n, 2n, ... <= steps
for r in $(seq 1 "$robots"); do
  check "the monitor judged $with diagnostics of robot $r (n = $n)" \
    grep -q "robot $r: $((steps + 1)) RobotState, $with diagnostics" "$work/up$n/logs/nadc-monitor.log"
done
finish
