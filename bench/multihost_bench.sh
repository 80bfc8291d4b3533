#!/usr/bin/env bash
# Discovery figures on three test hosts (tests/multihost/multihost_test.sh in bench mode: plant
# of robots 1-N on A, controller on B, planner and monitor on C, realtime, the bridge captured
# from before the first participant), for each discovery mode and fleet size:
#   discovery_s   every service started -> the plant's "every peer matched" (its floor is the
#                 plant's own settle: one announcement period + 0.2 s after its creation)
#   wire_s        the same on the capture: the first RTPS datagram -> the first user-port datagram
#                 of the last pair of hosts (a writer's heartbeat or a reader's acknack: they
#                 begin when two endpoints matched); includes the 0.1-0.3 s between the first
#                 and the last service's start
#   join_s        a late `nadc echo RobotState` on B: its start -> its first sample
#   first 10 s    RTPS datagrams and UDP payload bytes to metatraffic ports (discovery: SPDP,
#                 SEDP, builtin liveliness; the servers' port 11811) and to user ports, from
#                 the first RTPS datagram on
# Root (network namespaces). Usage: bench/multihost_bench.sh [BIN_DIR] [ROBOTS...]
# (default build/bin, robots 1 and 100). Each run takes about 30 s.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$here/build/bin}
shift || true
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(1 100)
[ -x "$bin/nadc-plant" ] || { echo "multihost_bench: no $bin/nadc-plant (build first)" >&2; exit 1; }
out=$(mktemp -d /tmp/nadc_multihost_bench.XXXXXX)
trap 'rm -rf "$out"' EXIT
printf '%-8s %7s %12s %7s %7s %14s %14s %12s %12s\n' mode robots discovery_s wire_s join_s disc_packets disc_bytes user_packets user_bytes
for mode in unicast ds; do
  for n in "${sizes[@]}"; do
    log="$out/$mode-$n.log"
    if ! NADC_BIN_DIR=$bin NADC_SOURCE_DIR=$here NADC_MH_BENCH=1 NADC_MH_ROBOTS=$n \
      timeout 300 "$here/tests/support/netns_run.sh" bash "$here/tests/multihost/multihost_test.sh" "$mode" \
      >"$log" 2>&1; then
      echo "multihost_bench: $mode with $n robots failed:" >&2
      grep -E 'FAIL|FATAL' "$log" >&2 || tail -20 "$log" >&2
      exit 1
    fi
    get() { grep '^FIGURE' "$log" | grep -o "$1=[0-9.a-z]*" | head -1 | cut -d= -f2; }
    printf '%-8s %7s %12s %7s %7s %14s %14s %12s %12s\n' "$mode" "$n" "$(get discovery_s)" "$(get wire_discovery_s)" "$(get join_s)" \
      "$(get discovery_packets)" "$(get discovery_bytes)" "$(get user_packets)" "$(get user_bytes)"
  done
done
