#!/usr/bin/env bash
# GIVEN three test hosts on one bridge (tests/multihost/lib_hosts.sh): A = the robot (plant),
#       B = the edge box (controller), C = the control room (planner, monitor, `nadc record`),
#       each service with its host's profile of deploy/profiles/multihost/, in realtime
#       (T = 50 ms) for run_s seconds; the bridge captured from before the first participant
# WHEN  MODE is
#   unicast  discovery by unicast initial peers (every host's address; no multicast)
#   ds       through a primary (on C) and a backup (on A) Fast DDS Discovery Server; the
#            primary is SIGKILLed mid-run, then a late `nadc echo` joins on B; at the end the
#            backup is killed too and another late echo must find nothing (it needs a server)
#   link     unicast; host B's link (its cable on the bridge, lib_hosts.sh host_link) is cut
#            for cut_s seconds mid-run, then plugged back: the plant brakes on stale commands
#            for about that long, then the loop resumes and the robot tracks again
#   standby  link with a hot standby (nadc-controller --standby) on C beside the primary on B:
#            while B is cut off the plant applies the standby's commands (ownership passes at
#            the plant's 200 ms deadline: stale intervals <= lease / T = 20), the robot keeps
#            tracking, the monitor on C logs the change to the standby and, once B is back,
#            to the primary again: one owner at a time, never two (EXCLUSIVE ownership); no
#            duplicated command at the plant but at a change of owner (at most one each)
#   tie      unicast; a late controller on C with the primary's strength (100) joins mid-run:
#            DDS breaks the tie by writer GUID, so the plant and the monitor keep ONE owner,
#            the writer with the lower GUID (the late one takes over only if its GUID is the
#            lower: a change of writer at the plant iff so, never back and forth)
#   secure   unicast with DDS-Security (deploy/security/make_pki.sh, each host's profile as
#            the base of its identities' secure profiles)
#   ds-secure  ds with DDS-Security (the servers with identities of their own). NOT in ctest:
#            it cannot pass on Fast DDS 2.9.1 (docs/MULTIHOST.md "Not done"): authentication
#            replaces the servers' GUID prefix (fc.b0.… instead of 44.53.00.…), so no client
#            finds its servers, and the processes abort in SecurityManager::encode_rtps_message
#            (receiving_list.size() > 0). Kept to reproduce that on a newer Fast DDS.
# THEN  the robot tracks (error at the trace's start > 0.1 m: the positive control; max over
#       [5 s, end] < 0.1 m, as tests/integration/realtime_tracking.sh), torques are applied (few stale
#       intervals), the monitor on C has the robot, and the capture holds only the hosts'
#       addresses, no multicast and no other frame; in plain modes the type names are
#       readable in it (the method works), in secure mode neither the type names nor a bare
#       topic name nor the plant's run marker.
# Prints FIGURE lines: discovery time (start of the services -> the plant's "every peer
# matched"; on the wire: the first RTPS datagram -> the last pair of hosts' first user-port
# datagram, pcap_report.py user_start_s), the join time of a late `nadc echo` on B (start -> its first RobotState) and the
# discovery traffic of the first 10 s (packets, bytes). NADC_MH_BENCH=1 NADC_MH_ROBOTS=N
# (bench/multihost_bench.sh): plant and planner of robots 1-N, no recorder, network checks only.
source "$(dirname "$0")/../support/lib.sh"
source "$(dirname "$0")/lib_hosts.sh"
mode=${1:-}
case $mode in unicast | ds | secure | link | standby | tie | ds-secure) ;; *) echo "usage: $0 unicast|ds|secure|link|standby|tie|ds-secure" >&2; exit 2 ;; esac
uses_ds=false secure=false
case $mode in ds | ds-secure) uses_ds=true ;; esac
case $mode in secure | ds-secure) secure=true ;; esac
shift
ensure_packages tcpdump iproute2 iputils-ping util-linux curl fastdds-tools openssl
enter_private_netns "$mode" "$@"
test_name="multihost_$mode"
setup_work
robots=${NADC_MH_ROBOTS:-1}
[[ "$robots" =~ ^[1-9][0-9]*$ ]] || { echo "NADC_MH_ROBOTS must be a positive integer" >&2; exit 2; }
bench=false
[ -z "${NADC_MH_BENCH:-}" ] || bench=true
run_s=${NADC_MH_RUN_S:-30}
kill_at_s=10 # ds: the primary's SIGKILL, seconds after the plant started
cut_s=3      # link: how long B's link is down [s]
# standby: the plant runs without the scenario's payload and wheel fault (t = 10 s), which the
# cut (about 10.2 s) can meet: once 0.15 s after the fault, as its innovations reset the
# estimator (NIS 11 437), the standby took the robot over with its model reset and commanded
# 239 N m (saturated at 50); the error peaked at 0.129 m (k = 211), above this test's 0.1 m for
# the switch alone (the fault alone: 0.029 m), recovered 1 s later. A clean-clone .ci/run
# failed on it, and 1 of 8 runs here. The link test keeps them (judged 10 s after the cut).
plant_disturbances=()
[ "$mode" = standby ] &&
  plant_disturbances=(--set disturbance.payload_enabled=false --set disturbance.fault_enabled=false)

make_hosts A B C
all="${host_addr[A]},${host_addr[B]},${host_addr[C]}"
mkdir -p "$work/profiles"
for h in A B C; do
  case $mode in
    ds | ds-secure) render_profile ds-client "$work/profiles/$h.xml" --host "${host_addr[$h]}" \
      --primary "${host_addr[C]}" --backup "${host_addr[A]}" ;;
    *) render_profile unicast-peer "$work/profiles/$h.xml" --host "${host_addr[$h]}" --peers "$all" ;;
  esac
done
declare -A role_profile=([plant]=A [controller]=B [standby]=C [late]=C [planner]=C [monitor]=C [client]=C [client-b]=B)
profile_for() { echo "$work/profiles/${role_profile[$1]}.xml"; } # ROLE: its host's profile
if $secure; then
  pki="$work/pki"
  make_pki_for() { # HOST IDENTITY...: that host's identities on its own base profile
    local h=$1 ids=() i
    shift
    for i in "$@"; do ids+=(--identity "$i"); done
    "$make_pki" --out "$pki" --base-profile "$work/profiles/$h.xml" "${ids[@]}" >>"$work/logs/make_pki.log"
  }
  make_pki_for A plant
  make_pki_for B controller client-b:client
  make_pki_for C planner monitor client
  profile_for() { profile_of "$1"; }
fi
# Each profile names its host's address only: in the whitelist, and never loopback.
for r in plant controller planner monitor client client-b; do
  h=${role_profile[$r]}
  check "$r's profile (host $h) whitelists ${host_addr[$h]}, no loopback" \
    bash -c "grep -A1 '<interfaceWhiteList>' '$(profile_for "$r")' | grep -q '>${host_addr[$h]}<' &&
      ! grep -q '127\.0\.0\.1' '$(profile_for "$r")'"
done

start_capture bridge
if $uses_ds; then
  render_profile ds-primary "$work/profiles/ds-primary.xml" --host "${host_addr[C]}"
  render_profile ds-backup "$work/profiles/ds-backup.xml" --host "${host_addr[A]}"
  if $secure; then
    # The servers authenticate too: an identity each (client permissions: they publish no
    # topic), its properties put into nadc_discovery_server by make_pki.sh (which adds them to
    # a profile named nadc_participant: the name is swapped there and back).
    for sv in ds-primary:C ds-backup:A; do
      sed 's/"nadc_discovery_server"/"nadc_participant"/' "$work/profiles/${sv%%:*}.xml" >"$work/profiles/${sv%%:*}-base.xml"
      "$make_pki" --out "$pki" --base-profile "$work/profiles/${sv%%:*}-base.xml" --identity "${sv%%:*}:client" >>"$work/logs/make_pki.log"
      sed 's/"nadc_participant"/"nadc_discovery_server"/' "$pki/profiles/secure-${sv%%:*}.xml" >"$work/profiles/${sv%%:*}.xml"
    done
  fi
  host=C start_discovery_server ds_primary "$work/profiles/ds-primary.xml" 0
  host=A start_discovery_server ds_backup "$work/profiles/ds-backup.xml" 1
fi

# Every service at once: discovery time is from here to the plant's "every peer matched".
plant_robots=(--robot-id 1)
$bench && plant_robots=(--robots "1-$robots")
t0=$(now_us)
host=B service_profile=$(profile_for controller) start_service controller nadc-controller
readers=3 references=2
if [ "$mode" = standby ]; then
  host=C service_profile=$(profile_for standby) start_service standby nadc-controller --standby
  readers=4 references=3
fi
host=C service_profile=$(profile_for planner) start_service planner nadc-planner "${plant_robots[@]}" --wait-readers $references
host=C service_profile=$(profile_for monitor) start_service monitor nadc-monitor --http 127.0.0.1:9464 --publish-period 0.2
if ! $bench; then
  host=C service_profile=$(profile_for client) start_client record record --out "$work/rec" --duration $((run_s + 15))
  readers=$((readers + 1))
fi
host=A service_profile=$(profile_for plant) start_service plant nadc-plant "${plant_robots[@]}" "${plant_disturbances[@]}" \
  --wait-readers $readers
wait_for_log plant "every peer matched" 60 || fail "the plant never matched its peers"
t1=$(now_us)
discovery_s=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", (b - a) / 1e6 }')
echo "FIGURE mode=$mode robots=$robots discovery_s=$discovery_s (services started -> plant: every peer matched; includes the plant's settle of one announcement period + 0.2 s after its creation)"

# late_join NAME HOST: a new participant (nadc echo RobotState, identity client-b) on HOST; prints the time from its
# start to its first sample [s] (its discovery of the running system + one period at most).
late_join() { # (on B: its client identity client-b)
  local name=$1 h=$2 t code=0
  t=$(now_us)
  host=$h service_profile=$(profile_for client-b) start_client "$name" echo RobotState --count 20 --timeout 15
  wait_for_log "$name" "^robot_id:" 15 && join_s=$(awk -v a="$t" -v b="$(now_us)" 'BEGIN { printf "%.2f", (b - a) / 1e6 }')
  wait "${wrapper[$name]}" || code=$?
  join_lines=$(grep -c '^robot_id:' "$work/logs/$name.log" || true)
  join_code=$code
}
nap 3
join_s=none
late_join join_B B
echo "FIGURE mode=$mode robots=$robots join_s=$join_s (a late nadc echo on B: start -> first RobotState)"
check "a late nadc echo on B gets 20 RobotState (exit $join_code)" test "$join_code" -eq 0 -a "$join_lines" -ge 20
if [ "$mode" = tie ]; then
  host=C service_profile=$(profile_for late) start_service late nadc-controller --ownership-strength 100
  wait_for_log late "WheelTorque writer" 30 || fail "the late controller did not start"
  late_after_s=$(awk -v a="$t1" -v b="$(now_us)" 'BEGIN { printf "%.2f", (b - a) / 1e6 }')
  echo "a late controller with the primary's strength (100) on C, $late_after_s s after the plant started"
fi

if $uses_ds; then
  nap $((kill_at_s - 3))
  kill -KILL "${pid[ds_primary]}"
  t_kill=$(now_us)
  { wait "${wrapper[ds_primary]}"; } 2>/dev/null || true
  kill_after_s=$(awk -v a="$t1" -v b="$t_kill" 'BEGIN { printf "%.2f", (b - a) / 1e6 }')
  echo "primary discovery server SIGKILLed $kill_after_s s after the plant started"
  # A NEW join after the kill: only the backup can introduce it.
  join_s=none
  late_join late_echo B
  check "after the primary's kill, a late nadc echo on B gets 20 RobotState (the backup served its join)" \
    test "$join_code" -eq 0 -a "$join_lines" -ge 20
  echo "FIGURE mode=$mode robots=$robots join_after_primary_kill_s=$join_s"
fi

if [ "$mode" = link ] || [ "$mode" = standby ]; then
  nap 5
  t_down0=$(now_us)
  host_link B down
  t_cut=$(now_us)
  nap "$cut_s"
  t_up0=$(now_us)
  host_link B up
  t_up=$(now_us)
  cut_after_s=$(awk -v a="$t1" -v b="$t_cut" 'BEGIN { printf "%.2f", (b - a) / 1e6 }')
  # The cut as it really was (a loaded script may sleep longer than cut_s): at least from the
  # end of `down` to the start of `up`, at most from the start of one to the end of the other.
  cut_min_s=$(awk -v a="$t_cut" -v b="$t_up0" 'BEGIN { printf "%.3f", (b - a) / 1e6 }')
  cut_max_s=$(awk -v a="$t_down0" -v b="$t_up" 'BEGIN { printf "%.3f", (b - a) / 1e6 }')
  echo "host B's link down for $cut_min_s..$cut_max_s s (asked $cut_s s) from $cut_after_s s after the plant started"
fi

if ! $bench; then
  wait_for_log plant "run finished" $((run_s + 30)) || fail "the plant's run did not finish"
else
  nap 12
fi
curl_c() { on_host C curl -s --max-time 5 "$@"; }
if ! $bench; then
  curl_c -o "$work/logs/healthz.json" http://127.0.0.1:9464/healthz || true
  curl_c -o "$work/logs/metrics.txt" http://127.0.0.1:9464/metrics || true
  samples=$(awk '$1 == "nadc_diagnostics_samples_total{robot=\"1\"}" { print $2 }' "$work/logs/metrics.txt")
  # 20 samples a second for run_s seconds; half of them is the bound (a monitor that saw the
  # robot for a moment only fails it).
  check "the monitor on C has robot 1's diagnostics (/metrics: ${samples:-none}, at least $((run_s * 10)))" \
    awk -v s="${samples:-0}" -v m=$((run_s * 10)) 'BEGIN { exit !(s + 0 >= m) }'
  check "the monitor on C reports robot 1 on /healthz" python3 -c '
import json, sys
robots = {r["robot"]: r for r in json.load(open(sys.argv[1]))["robots"]}
print({k: robots[1][k] for k in ("state", "condition") if k in robots[1]})' "$work/logs/healthz.json"
fi

if $uses_ds; then
  # The backup gone too: a new participant has nobody to introduce it (the negative control
  # of the late join above: discovery really goes through the servers).
  kill -KILL "${pid[ds_backup]}"
  { wait "${wrapper[ds_backup]}"; } 2>/dev/null || true
  host=B service_profile=$(profile_for client-b) start_client orphan_echo echo RobotState --count 1 --timeout 6
  code=0
  wait "${wrapper[orphan_echo]}" || code=$?
  check "with both servers killed a late nadc echo gets nothing (exit $code)" test "$code" -ne 0
fi

if ! $bench; then
  stale=$(sed -n 's/.*run finished at step \([0-9]*\) (stale intervals \([0-9]*\),.*/\2/p' "$work/logs/plant.log" | head -1)
  steps=$(sed -n 's/.*run finished at step \([0-9]*\) .*/\1/p' "$work/logs/plant.log" | head -1)
  # As realtime_tracking.sh: none on an idle machine; at a load above the core count a few
  # late intervals are scheduling: 2 % of the run.
  load=$(cut -d' ' -f1 /proc/loadavg)
  allowed=0
  awk -v l="$load" -v c="$(nproc)" 'BEGIN { exit !(l >= c) }' && allowed=$((run_s * 20 / 50))
  wait_for_log plant "commands received" 10 || fail "the plant did not log what it received"
  read -r plant_dups plant_changes < <(sed -n \
    's/.*commands received [0-9]*, for a step already commanded \([0-9]*\), changes of writer \([0-9]*\)$/\1 \2/p' \
    "$work/logs/plant.log" | head -1)
  # A command for a step already commanded comes at a change of owner only: the old owner's
  # and the new one's for the same step (EXCLUSIVE ownership), and one more when the returning
  # owner's backlog reaches it over two of its passes (a controller sends only its answer to
  # the newest state it has, but cannot know of a state still on the way): at most 2 per
  # change. Measured: 2 for 2 changes idle, 4 for 3 under stress-ng --cpu 2; 64 for 3 before
  # the newest-state rule.
  check "no duplicated command: $plant_dups for a step already commanded, <= 2 x $plant_changes change(s) of writer at the plant" \
    test "${plant_dups:-x}" -le $((2 * ${plant_changes:-0}))
  guid_of() { sed -n 's/.*WheelTorque writer \([0-9a-f]*\) .*/\1/p' "$work/logs/$1.log" | head -1; }
  # The plant's writers of robot 1 in order, a line "T GUID" each (T: when its first command came).
  plant_writers=$(sed -n 's/.*commands from writer \([0-9a-f]*\) at t = \([0-9.]*\) s.*/\2 \1/p' \
    "$work/logs/plant.log")
  if [ "$mode" = standby ]; then
    # (At the start the standby's first command may come before the primary matched the plant:
    # a change at t = 0.05 s. From t = 1 s on, the cut alone changes the writer.)
    after_start=$(awk '$1 >= 1.0 { printf "%s ", $2 }' <<<"$plant_writers")
    echo "      the plant's writers from t = 1 s on: $after_start"
    check "standby: from t = 1 s on the plant's writer changed twice: to the standby, back to the primary" \
      test "$after_start" = "$(guid_of standby) $(guid_of controller) "
    # The standby's commands own the robot from the plant's deadline (200 ms) after the cut on;
    # back from the cut, the primary's next command takes it back at once.
    check "link cut with a standby: $stale stale intervals <= lease / T = 20 (+ $allowed at load $load) of $steps steps" \
      test "${stale:-999999}" -le $((20 + allowed)) -a "${steps:-0}" -ge $((run_s * 20))
    changes=$(grep 'robot 1: its commands come from another controller' "$work/logs/monitor.log" || true)
    echo "$changes" | sed 's/^/      /'
    check "the monitor on C logged the change to the standby (strength 50) during the cut" \
      grep -q 'strength=50 ' <<<"$changes"
    check "and back to the primary (strength 100) after it: one owner at a time" \
      grep -q 'strength=100 ' <<<"$(tail -1 <<<"$changes")"
  elif [ "$mode" = tie ]; then
    g_primary=$(guid_of controller) g_late=$(guid_of late)
    # Both writers have the same entity id (same creation order): the prefixes decide, and
    # Fast DDS compares them byte by byte (memcmp), as a comparison of the hex strings does.
    if [[ "$g_late" < "$g_primary" ]]; then winner=$g_late want_changes=1; else winner=$g_primary want_changes=0; fi
    echo "      writers: primary $g_primary, late $g_late: the lower is the $([ "$winner" = "$g_late" ] && echo late || echo primary) controller's"
    writers=$(awk '{ printf "%s ", $2 }' <<<"$plant_writers")
    echo "      the plant's writers in order: $writers"
    check "tie: the plant applies the lower GUID's commands at the end ($winner)" \
      test "$(awk '{ print $NF }' <<<"$writers")" = "$winner"
    check "tie: $plant_changes change(s) of writer at the plant, $want_changes expected (never back and forth)" \
      test "${plant_changes:-x}" = "$want_changes"
    check "tie: the monitor on C names the same owner" \
      grep -q "\"writer\":\"$winner\"" "$work/logs/healthz.json"
    check "tie: stale intervals $stale (allowed $allowed at load $load) of $steps steps" \
      test "${stale:-999999}" -le "$allowed" -a "${steps:-0}" -ge $((run_s * 20))
  elif [ "$mode" = link ]; then
    # Every interval of the cut but the first deadline (100 ms = 2 intervals) is stale; the
    # plant resumes once B's commands reach it again: within 1 s of the repair (20 intervals;
    # measured 0.3 s, 64 stale intervals for a 3.0 s cut on an idle machine). The bounds come
    # from the cut as measured (a loaded script sleeps longer than cut_s; CI failed once here).
    lo=$(awk -v c="$cut_min_s" 'BEGIN { printf "%d", int(c * 20) - 2 - 4 }')
    hi=$(awk -v c="$cut_max_s" -v a="$allowed" 'BEGIN { printf "%d", int(c * 20 + 0.999) + 20 + a }')
    check "link cut: $stale stale intervals (the cut is $cut_min_s..$cut_max_s s: $lo..$hi intervals) of $steps steps" \
      test "${stale:-0}" -ge "$lo" -a "${stale:-999999}" -le "$hi" -a "${steps:-0}" -ge $((run_s * 20))
  else
    check "torques applied: $stale stale intervals of $steps steps (allowed $allowed at load $load)" \
      test "${stale:-999999}" -le "$allowed" -a "${steps:-0}" -ge $((run_s * 20))
  fi
fi
for s in $(printf '%s\n' "${!pid[@]}" | grep -v -E '^(ds_|late_echo|orphan_echo|join_B)'); do
  stop_and_check "$s"
done
stop_capture bridge

if ! $bench; then
  trace="$work/rec/trace_robot1.csv"
  check "tracking across the hosts: error at the start > 0.1 m, max over [5 s, end] < 0.1 m, |tau| > 0" \
    python3 - "$trace" "$run_s" "${kill_after_s:-}" "$(case $mode in link) echo "${cut_after_s:-}" ;; tie) echo "${late_after_s:-}" ;; esac)" \
    "$(case $mode in link) echo "${cut_max_s:-$cut_s}" ;; *) echo 0 ;; esac)" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
run_s = float(sys.argv[2])
# link: B cut off from cut_at for argv[5] s; tie: a cold controller took the robot at cut_at
# (its GUID the lower), relearning for seconds, as a restarted cold controller does.
cut_at = float(sys.argv[4]) if sys.argv[4] else None
expected = int(run_s / 0.05) + 1
if cut_at is not None:  # no torque reached C during the cut: no trace row
    expected -= int(float(sys.argv[5]) / 0.05)
# Realtime: a row whose samples did not all reach the recorder is left out; a few, never most.
assert len(rows) >= 0.95 * expected, f"{len(rows)} rows, expected {expected}"
t = [float(r["t"]) for r in rows]
# link: the robot braked during the cut and lags; it must be back on track 10 s after it
late_from = 5.0 if cut_at is None else cut_at + float(sys.argv[5]) + 10
late = [float(r["err_norm"]) for r in rows if float(r["t"]) >= late_from]
if cut_at is not None:
    worst = max(float(r["err_norm"]) for r in rows if cut_at <= float(r["t"]) < late_from)
    print(f"disturbed (link cut, or a cold controller's takeover) at t = {cut_at:.2f} s: error up to "
          f"{worst:.3f} m; back over [{late_from:.1f}, end]")
start = float(rows[0]["err_norm"])
tau = max(abs(float(r["tau_r"])) + abs(float(r["tau_l"])) for r in rows if float(r["t"]) >= late_from)
print(f"{len(rows)} rows from t = {t[0]:.2f} to {t[-1]:.2f} s; error at t = {t[0]:.2f} s {start:.3f} m, max over [{late_from:.1f}, end] {max(late):.4f} m; max |tau_r|+|tau_l| {tau:.3f} N m")
# Positive control: the robot starts 0.276 m off its reference (the scenario's initial pose)
# and the loop takes seconds to close that gap. A loaded recorder may miss the first rows (its
# torque reader matches the controller's writer late, in secure mode above all): the first
# row is within 1.5 s and still > 0.1 m off, and the error over [5, end] is below it.
assert t[0] <= 1.5, f"the trace starts at t = {t[0]} s"
assert start > 0.1, "positive control: the robot starts off the reference"
assert max(late) < start, "the error did not shrink"
assert max(late) < 0.1, "error over [5, end] should stay small"
assert tau > 0.01, "no torque applied"
if sys.argv[3]:
    # ds: states and torques kept flowing after the primary's kill (it came kill_after_s after
    # the plant's start, about t = 0 of the trace): every interval after it is in the trace
    after = [r for r in rows if float(r["t"]) > float(sys.argv[3]) + 1]
    want = int((run_s - float(sys.argv[3]) - 1) / 0.05)
    print(f"after the primary's kill: {len(after)} rows (expected {want})")
    assert len(after) >= 0.95 * want, "states or torques stopped after the kill"
PY
fi

# The wire. Addresses: the three hosts only; no multicast, no frame but ARP and IPv4.
ds_ports=()
! $uses_ds || ds_ports=(--ds-port 11811)
check "capture: only the hosts' addresses, no multicast, nothing but ARP and IPv4" \
  pcap_report "$work/logs/bridge.pcap" --allowed "$all" --domain "$domain" "${ds_ports[@]}"
report=$(pcap_report "$work/logs/bridge.pcap" --domain "$domain" "${ds_ports[@]}" --window 10 \
  --text "nadc::msg::RobotState" --text "nadc::msg::WheelTorque" --text "nadc/RobotState" \
  --text "<topic>nadc/RobotState</topic>" --text "<topic>nadc/RobotStateBatch</topic>" \
  --text "<topic>nadc/RobotStateLog</topic>" --text "nadc/WheelTorque" \
  --text "<topic>nadc/WheelTorque</topic>" --text "<topic>nadc/WheelTorqueBatch</topic>" \
  --text "<topic>nadc/WheelTorqueLog</topic>" || true)
echo "$report" | sed 's/^/      /'
echo "FIGURE mode=$mode robots=$robots first_10s $(grep -o 'discovery_packets=.*' <<<"$report")"
echo "FIGURE mode=$mode robots=$robots wire_discovery_s=$(sed -n 's/^user_start_s=.* latest=//p' <<<"$report") (the capture: first RTPS datagram -> the last pair of hosts' first user datagram)"
text_count() { awk -v k="text[$1]=" 'index($0, k) == 1 { print substr($0, length(k) + 1) }' <<<"$report"; }
if $secure; then
  check "secure: RTPS on the wire (the capture saw the system)" test "$(field rtps "$report")" -gt 100
  check "secure: no type name of the control topics on the wire" \
    test "$(text_count 'nadc::msg::RobotState')" -eq 0 -a "$(text_count 'nadc::msg::WheelTorque')" -eq 0
  # The topic name may stand only inside the signed permissions documents of the handshake (the
  # name, and those of its lockstep batch and log topics, which it begins: docs/TOPICS.md).
  in_grants() { echo $(($(text_count "<topic>$1</topic>") + $(text_count "<topic>$1Batch</topic>") +
    $(text_count "<topic>$1Log</topic>"))); }
  check "secure: the topic name only inside permissions documents" \
    test "$(text_count 'nadc/RobotState')" -eq "$(in_grants nadc/RobotState)" \
      -a "$(text_count 'nadc/WheelTorque')" -eq "$(in_grants nadc/WheelTorque)"
else
  check "plain: the type names are readable on the wire (the method works)" \
    test "$(text_count 'nadc::msg::RobotState')" -gt 0 -a "$(text_count 'nadc::msg::WheelTorque')" -gt 0
fi
finish
