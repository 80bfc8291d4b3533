#!/usr/bin/env bash
# Shutdown statistics of lockstep `nadc up` (issue 9, defect 1): runs `nadc up --mode lockstep
# --duration 2` N times, each inside its own private network namespace
# (tests/support/netns_run.sh), and reports per service the SIGTERM -> exit time distribution
# (from each service's log: the line "signal 15: stopping" to the line "exit C", both stamped
# to the millisecond by the service's own clock), the number of services SIGKILLed by
# `nadc up` (no "exit" line; nadc up names them) and the number that left through the
# teardown watchdog (a DDS teardown stall that the Fast DDS workaround did not prevent).
#
# One controller (adaptive) per run: `--controller both` starts two systems one after the
# other and the second one's logs replace the first one's.
# Usage: shutdown_stats.sh BIN_DIR [N] [extra nadc up options...]
# Environment: NADC_STOP_LIMIT_MS (default 500): the bound each stop must meet.
# Exit status 0 when every run succeeded, no service was SIGKILLed or left through the
# watchdog, and every stop took < NADC_STOP_LIMIT_MS; 1 otherwise (the reason is printed).
set -euo pipefail

bin=${1:?usage: shutdown_stats.sh BIN_DIR [N] [nadc up options...]}
runs=${2:-100}
shift $(($# >= 2 ? 2 : 1))
limit_ms=${NADC_STOP_LIMIT_MS:-500}
here=$(cd "$(dirname "$0")" && pwd)
netns_run="$here/../support/netns_run.sh"
work=$(mktemp -d /tmp/nadc_shutdown_stats.XXXXXX)
keep=0
cleanup() { if [ "$keep" -eq 0 ]; then rm -rf "$work"; else echo "logs kept in $work"; fi; }
trap cleanup EXIT

failed_runs=0
for i in $(seq 1 "$runs"); do
  out="$work/run$i"
  # A lockstep 2 s run takes ~2 s of wall time plus start-up; 120 s bounds a hung run.
  if ! timeout --kill-after=5 120 "$netns_run" "$bin/nadc" up --mode lockstep --duration 2 \
      --controller adaptive --quiet --out "$out" "$@" >"$work/up$i.out" 2>&1; then
    failed_runs=$((failed_runs + 1))
    echo "run $i: nadc up failed:" >&2
    tail -n 5 "$work/up$i.out" >&2
  fi
done

# One line per service stop: "run service stop_ms|killed|watchdog".
for i in $(seq 1 "$runs"); do
  for log in "$work/run$i"/logs/*.log; do
    [ -e "$log" ] || continue
    name=$(basename "$log" .log)
    grep -q $'\x1b\\[' "$log" && echo "$i $log" >>"$work/ansi.txt"
    name=${name%-[0-9]*}  # nadc-plant-1 -> nadc-plant
    awk -v run="$i" -v name="$name" '
      function ms(stamp,   p) { split(stamp, p, /[:.]/); return ((p[1] * 60 + p[2]) * 60 + p[3]) * 1000 + p[4] }
      /signal 15: stopping/ && !sig { sig = ms(substr($1, 2, 12)) }
      /DDS teardown did not finish/ { watchdog = 1 }
      /\] exit [0-9]+$/ { done = ms(substr($1, 2, 12)) }
      END {
        if (!sig) exit  # stopped before any signal (e.g. a failed start): not a stop
        if (watchdog) print run, name, "watchdog"
        else if (!done) print run, name, "killed"
        else { d = done - sig; if (d < 0) d += 86400000; print run, name, d }
      }' "$log"
  done
done >"$work/stops.txt"

echo "shutdown statistics: $runs lockstep runs of nadc up --duration 2 $*"
awk -v limit="$limit_ms" '
  { n[$2]++
    if ($3 == "killed") killed[$2]++
    else if ($3 == "watchdog") watchdog[$2]++
    else { v[$2, ++m[$2]] = $3; if ($3 >= limit) slow[$2]++ } }
  END {
    printf "%-16s %5s %7s %7s %7s %7s %7s %8s %9s %6s\n", "service", "stops", "min", "p50", "p90", "p99", "max", "SIGKILL", "watchdog", ">=lim"
    for (s in n) {
      k = m[s]
      for (i = 1; i <= k; i++) a[i] = v[s, i]
      # insertion sort (k <= a few hundred)
      for (i = 2; i <= k; i++) { x = a[i]; j = i - 1; while (j > 0 && a[j] > x) { a[j + 1] = a[j]; j-- } a[j + 1] = x }
      if (k > 0) printf "%-16s %5d %5d ms %4d ms %4d ms %4d ms %4d ms %8d %9d %6d\n", s, n[s], a[1], a[int((k - 1) * 0.5) + 1], a[int((k - 1) * 0.9) + 1], a[int((k - 1) * 0.99) + 1], a[k], killed[s], watchdog[s], slow[s]
      else printf "%-16s %5d %7s %7s %7s %7s %7s %8d %9d %6d\n", s, n[s], "-", "-", "-", "-", "-", killed[s], watchdog[s], slow[s]
      tk += killed[s]; tw += watchdog[s]; ts += slow[s]
    }
    printf "total: %d stops, %d SIGKILLed, %d watchdog exits, %d at or above %d ms\n", NR, tk, tw, ts, limit
    bad = tk + tw + ts
    exit bad > 0 ? 1 : 0
  }' "$work/stops.txt" || { keep=1; echo "FAIL: a service was SIGKILLed, left through the watchdog or stopped in >= $limit_ms ms"; exit 1; }
killed_msgs=$({ grep -l "SIGKILL\|killed by signal 9" "$work"/up*.out 2>/dev/null || true; } | wc -l)
echo "nadc up outputs naming a SIGKILLed service: $killed_msgs"
echo "service logs with ANSI escape sequences: $(cat "$work/ansi.txt" 2>/dev/null | wc -l)"
if [ "$failed_runs" -ne 0 ] || [ "$killed_msgs" -ne 0 ]; then
  keep=1
  echo "FAIL: $failed_runs of $runs runs of nadc up failed"
  exit 1
fi
stops=$(wc -l <"$work/stops.txt")
if [ "$stops" -lt $((runs * 4)) ]; then  # monitor, controller, planner, plant per run
  keep=1
  echo "FAIL: only $stops service stops found in the logs of $runs runs (expected $((runs * 4)))"
  exit 1
fi
echo "PASS"
