#!/usr/bin/env bash
# `nadc mc` end to end, in process (no DDS): bad input is refused naming it with exit 2; a
# small paired study writes its files; --run I reproduces run I's row; --jobs changes nothing.
# Usage: mc_cli_test.sh NADC
set -u
nadc=${1:?usage: $0 NADC}
work=$(mktemp -d /tmp/nadc_mc_cli.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail=0
refused() {  # refused "WHAT THE MESSAGE NAMES" ARGS...
  local want=$1
  shift
  "$nadc" mc "$@" >/dev/null 2>"$work/err"
  local rc=$?
  if [ "$rc" -ne 2 ] || ! grep -qF -- "$want" "$work/err"; then
    echo "FAIL: nadc mc $* -> exit $rc, wanted 2 naming '$want': $(cat "$work/err")"
    fail=1
  fi
}
refused "--runs 0" --runs 0
refused "unknown key 'disturbance.nope'" --runs 2 --vary 'disturbance.nope=uniform(1,2)'
refused "unknown distribution 'gamma'" --runs 2 --vary 'disturbance.fault_factor=gamma(1,2)'
refused "disturbance.fault_wheel" --runs 2 --vary 'disturbance.fault_wheel=uniform(0,1)'
refused "disturbance.fault_factor = -" --runs 20 --vary 'disturbance.fault_factor=normal(0,1)'
refused "--run 5" --runs 5 --run 5
refused "robot.b_m" --runs 2 --set robot.b_m=-1

short=(--set timing.duration_s=20 --vary 'disturbance.fault_time_s=uniform(8,12)'
       --vary 'disturbance.fault_factor=uniform(2,10)' --controller both)
"$nadc" mc --runs 4 "${short[@]}" --jobs 1 --out "$work/a" >"$work/a.txt" || { cat "$work/a.txt"; exit 1; }
"$nadc" mc --runs 4 "${short[@]}" --jobs 3 --out "$work/b" >/dev/null || exit 1
"$nadc" mc --runs 4 "${short[@]}" --run 2 --out "$work/c" >/dev/null || exit 1
for f in a/runs.csv a/summary.csv a/paired.csv a/summary.txt a/boxplots.png \
  c/run_2_nadc/trace_adaptive.csv c/run_2_nadc/fig4.png; do
  [ -s "$work/$f" ] || { echo "FAIL: no $f"; fail=1; }
done
cmp -s "$work/a/runs.csv" "$work/b/runs.csv" || { echo "FAIL: --jobs 1 and 3 differ"; fail=1; }
[ "$(sed -n 4p "$work/a/runs.csv")" = "$(sed -n 2p "$work/c/runs.csv")" ] ||
  { echo "FAIL: --run 2 is not run 2's row"; fail=1; }
[ "$fail" -eq 0 ] && echo "nadc mc: bad input refused with exit 2; outputs written; --jobs and --run reproduce"
exit "$fail"
