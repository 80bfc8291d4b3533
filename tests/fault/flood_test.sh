#!/usr/bin/env bash
# fault/dds test: a flood at 10x the nominal rate (200 Hz on RobotState, Reference and
# WheelTorque, of robot 2) for 10 s, loopback only, bounded in count and time, while robot 1's
# realtime loop runs. Asserted: the plant's period jitter during the flood stays bounded
# (p95 of |period - T| under 5 ms = T/10, or 3x the baseline's p95), the loop keeps its
# commands (stale intervals), and every service's resident memory is flat (VmRSS growth
# < 8 MiB). p95, not p99 or the max: the plant's ticks are absolute (t0 + k T), so one stall
# of the machine (a shared CI VM's steal time: one 11.7 ms stall was seen) shows as two
# deviations, which are 1 % of the flood's 200 periods; a flood that costs the loop CPU
# delays every period it overlaps, which moves the p95.
source "$(dirname "$0")/../support/lib.sh"
enter_private_netns "$@"
setup_work

start_services
start_watch 32
start_plant
wait_states 120 60  # 6 s
declare -A rss0
for s in plant controller planner monitor; do rss0[$s]=$(rss_kb "${pid[$s]}"); done
run_probe flood flood --robot-id 2 --rate-hz 200 --duration-s 10 || true
cat "$work/logs/flood.log"
grep -q '^mark end' "$work/logs/flood.log" || { echo "FATAL: no flood"; exit 1; }
sleep 2
for s in plant controller planner monitor; do
  r1=$(rss_kb "${pid[$s]}")
  check "$s VmRSS flat across the flood: ${rss0[$s]} kB -> $r1 kB" \
    test $((r1 - rss0[$s])) -lt 8192
done

t0=$(awk '$1 == "S" { print $9; exit }' "$work/logs/watch.log")
read -r fs fe < <(awk -v t0="$t0" '$1 == "mark" { printf "%.2f ", ($3 - t0) / 1e9 }' \
  "$work/logs/flood.log") || true
base=$(python3 "$analyse" period "$work/logs/watch.log" --from-s 1 --to-s 5.5)
flood=$(python3 "$analyse" period "$work/logs/watch.log" --from-s "$fs" --to-s "$fe")
echo "baseline: $base"
echo "flood:    $flood"
bp=$(sed -n 's/.*jitter_p95_ms=\([0-9.]*\).*/\1/p' <<<"$base")
fp=$(sed -n 's/.*jitter_p95_ms=\([0-9.]*\).*/\1/p' <<<"$flood")
fstale=$(sed -n 's/.* stale=\([0-9]*\).*/\1/p' <<<"$flood")
check "period jitter bounded during the flood (p95 $fp ms; baseline $bp ms)" \
  awk -v f="$fp" -v b="$bp" 'BEGIN { exit !(f <= 5 || f <= 3 * b) }'
check "the loop kept its commands during the flood (stale intervals +$fstale <= 10 of 200)" \
  test "$fstale" -le 10
check "the loop goes on after the flood" \
  python3 "$analyse" progress "$work/logs/watch.log" --after-s "$fe" --min-steps 40
for s in plant controller planner monitor; do check "$s survived the flood" alive "${pid[$s]}"; done
finish
