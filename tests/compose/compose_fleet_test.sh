#!/usr/bin/env bash
# The fleet of the docker compose deployment (deploy/docker-compose.fleet.yml: a multi-robot
# plant, a primary and a hot-standby controller, the planner, the monitor and a Fast DDS
# Discovery Server), run for real (ctest label "compose") on the machinery of compose_test.sh
# (tests/support/lib_compose.sh: private dockerd in a loopback-only namespace; the images the
# compose test built and saved from the same sources, or, when there are none, built from
# source offline as it does). Only the discovery image is built here, offline, on its own
# Debian base (deploy/discovery/packages.txt, debootstrapped into the cache once).
#
# Checks, in realtime mode, while tcpdump records the fleet's discovery traffic (multicast and
# the server's port, inside the engine's namespace):
#   - the merged compose files say what the fleet needs (robots, wait-readers, --standby, the
#     client profile at compose.xml's path, the server's fixed address)
#   - /healthz 200: every robot of the fleet OK, its commands owned by strength 100 (the
#     primary); every robot tracks (RobotState: a torque applied, stale intervals)
#   - discovery goes through the server: every service sends to its port, and no container
#     sends a multicast packet; a participant with the plain multicast compose.xml, on the
#     same network, discovers no publisher
#   - failover, twice (`docker stop` of the primary: its writers unmatch at once; then
#     `docker kill`: ownership passes at the readers' 200 ms deadline): within 3 s every robot's
#     owner is the standby (strength 50) with an owner change counted; in the 2 s from the
#     signal the switch costs each robot at most 5 braked steps in a row (the deadline is 4
#     periods of T = 50 ms; one more for the phase of the deadline against the plant's period),
#     besides them it tracks as over 8 s (a torque applied in 90 % of the steps: on CI's loaded
#     machine two more braked steps came about 0.4 s after the signal, in 2 of 2 failing runs,
#     likely the engine's teardown of the container), and over 8 s it tracks; its stale
#     intervals grow by at most 5 + 10 %; then the primary starts again, resumes
#     every robot from a checkpoint the standby wrote after the switch (a later k), and takes
#     every robot back (strength 100). A switch is judged only when the machine lets the fleet
#     run: the signal waits (up to 30 s) for 2 s in which no robot ran a stale interval
# Prints the failover and return times, the stale intervals during each switch and the
# tracking error before and after. Then `down`, engine stopped; cleans up on every exit path.
#
# Usage: tests/compose/compose_fleet_test.sh BIN_DIR   (environment: tests/support/lib_compose.sh;
#        NADC_FLEET_ROBOTS, default 1-10)
# shellcheck source=tests/compose/compose_entry.sh
source "$(dirname "${BASH_SOURCE[0]}")/compose_entry.sh" "$@"
compose_init "compose fleet test" 2400 # (a build from nothing included; the fleet: below)
reuse_images=true # the service images are the compose test's: here the fleet is new
export NADC_FLEET_ROBOTS=${NADC_FLEET_ROBOTS:-1-10}
fleet_file=$repo/deploy/docker-compose.fleet.yml
server_address=10.213.77.2 server_port=11811 # as deploy/docker/compose-profile.py writes them
switch_limit_s=3  # failover and return: "within a few seconds"
stale_bound=5     # braked steps in a row per robot per switch (header)
robots_n=$(python3 -c 'import sys; sys.path.insert(0, sys.argv[1]); import check_samples as c
print(len(c.robot_set(sys.argv[2])))' "$repo/tests/compose" "$NADC_FLEET_ROBOTS") \
  || fail "NADC_FLEET_ROBOTS=$NADC_FLEET_ROBOTS is not a robot set"
rate_hz=20        # RobotState per robot (T = 50 ms)

# On a failure: every container's whole log, kept with the work folder.
save_container_logs() {
  ! $engine_up || timeout 30 docker-compose "${compose_files[@]}" logs --no-color -t \
    >"$work/containers.log" 2>&1 || true
}
on_fail+=(save_container_logs)
container_of() {
  docker ps -aq --filter "label=com.docker.compose.project=$COMPOSE_PROJECT_NAME" \
    --filter "label=com.docker.compose.service=$1" --filter "label=com.docker.compose.oneoff=False"
}
now() { date +%s.%N; }
since() { awk -v a="$1" -v b="${2:-$(now)}" 'BEGIN {printf "%.2f", b - a}'; }
owners() { "$check_samples" owners "$@" --robots "$NADC_FLEET_ROBOTS"; }

# owner_watch: /healthz every 0.2 s in the background, a line of $work/owners.log per answer:
# "EPOCH CODE N100 N50" (how many robots are owned by strength 100 and 50).
owner_watch() {
  : >"$work/owners.log"
  (
    while :; do
      code=$(http_get /healthz "$work/owner_watch.json")
      printf '%s %s %s %s\n' "$(now)" "$code" \
        "$(grep -o '"strength":100' "$work/owner_watch.json" 2>/dev/null | wc -l)" \
        "$(grep -o '"strength":50' "$work/owner_watch.json" 2>/dev/null | wc -l)" \
        >>"$work/owners.log"
      sleep 0.2
    done
  ) &
  owner_watch_pid=$!
  background "$owner_watch_pid"
}
# owned_by STRENGTH AFTER_EPOCH: the epoch of the first watched answer after AFTER_EPOCH in
# which every robot of the fleet is owned by STRENGTH (100 or 50); fails if none yet.
owned_by() {
  local column=3
  [ "$1" = 100 ] || column=4
  awk -v c="$column" -v after="$2" -v n="$robots_n" '$1 > after && $c == n { print $1; f = 1; exit }
    END { exit !f }' "$work/owners.log"
}

# states_window FILE SECONDS: RobotState of SECONDS seconds from a client container into FILE.
states_window() {
  nadc_client 90 echo RobotState --count $(($2 * robots_n * rate_hz)) --json --timeout 60 \
    >"$1" 2>"$1.err" || { tail -20 "$1.err" >&2; fail "nadc echo RobotState failed"; }
}

# states_start FILE: a background client container reading RobotState into FILE until
# states_stop; states_snapshot FILE: its complete samples so far, in FILE.snap; states_recent
# FILE: those of its last 5 s (what the polls below read: parsing the whole record twice a
# second grew to a good part of a core on a 2-core machine, load of the test's own).
states_start() {
  nadc_client 120 echo RobotState --count $((120 * robots_n * rate_hz)) --json --timeout 60 \
    >"$1" 2>"$1.err" &
  states_pid=$!
  background "$states_pid"
}
states_snapshot() { grep -a '^{.*}$' "$1" >"$1.snap" || true; }
states_recent() { tail -n $((5 * rate_hz * robots_n)) "$1" | grep -a '^{.*}$' >"$1.snap" || true; }
states_stop() {
  local client
  client=$(docker ps -q --filter "label=com.docker.compose.project=$COMPOSE_PROJECT_NAME" \
    --filter label=com.docker.compose.oneoff=True --filter label=com.docker.compose.service=cli)
  [ -z "$client" ] || docker kill -s INT "$client" >/dev/null 2>&1 || true
  wait_background "$states_pid" || true
}
# mono_ns: this host's steady clock (CLOCK_MONOTONIC, which the containers share): the clock of
# RobotState's sent_ns. The record runs behind the plant by its own delivery (the client
# container, docker-compose's stream: seconds on a loaded machine), so time is read from sent_ns.
mono_ns() { python3 -c 'import time; print(time.clock_gettime_ns(time.CLOCK_MONOTONIC))'; }
# quiet FILE: each robot's last 2 s of RobotState (40 steps) came in full, with no stale
# interval, and the record is current (its newest sample sent within the last second).
quiet() {
  local fresh_ns
  sleep 0.5
  fresh_ns=$(($(mono_ns) - 1000000000))
  states_recent "$1"
  "$check_samples" fleet "$1.snap" --robots "$NADC_FLEET_ROBOTS" --min $((2 * rate_hz)) \
    --last-k $((2 * rate_hz)) --max-stale 0 --sent-after "$fresh_ns"
}
# newest_k FILE: the step every robot's RobotState has reached in FILE.snap.
newest_k() {
  python3 -c 'import json, sys
newest = {}
for line in open(sys.argv[1]):
    s = json.loads(line)
    newest[s["robot_id"]] = max(newest.get(s["robot_id"], -1), s["k"])
print(min(newest.values()) if newest else -1)' "$1.snap"
}
# reached FILE K: every robot's RobotState in FILE has reached step K.
reached() {
  sleep 0.5
  states_recent "$1"
  [ "$(newest_k "$1")" -ge "$2" ]
}
# sent_since FILE NS: the record holds a state the plant sent at NS or later.
sent_since() {
  sleep 0.5
  states_recent "$1"
  "$check_samples" step-at "$1.snap" --sent-ns "$2" >/dev/null 2>&1
}

install_tools tcpdump
prepare_images
# From here the fleet's own steps: at most 600 s more (they took 95-105 s here).
budget_s=$(awk -v t="$(elapsed "$t_start")" 'BEGIN {printf "%d", t + 600}')

# --- the fleet's compose files and discovery image ----------------------------------------------
step "fleet compose file: merged as the fleet needs"
compose_files+=(-f "$fleet_file")
docker-compose "${compose_files[@]}" "${all_profiles[@]}" config >"$work/fleet-config.yml" \
  || fail "docker-compose config rejects ${compose_files[*]}"
python3 - "$work/fleet-config.yml" "$NADC_FLEET_ROBOTS" "$server_address" <<'EOF' \
  || fail "the merged fleet configuration"
import sys, yaml
config, robots, server = yaml.safe_load(open(sys.argv[1])), sys.argv[2], sys.argv[3]
s = config["services"]
def check(ok, what):
    if not ok:
        sys.exit(f"merged fleet configuration: {what}")
def has(service, *words):
    command = s[service]["command"]
    return any(command[i:i + len(words)] == list(words) for i in range(len(command)))
check(has("plant", "--robots", robots) and has("plant", "--wait-readers", "4"), "plant command")
check(has("planner", "--robots", robots) and has("planner", "--wait-readers", "3"),
      "planner command")
check(has("standby", "--standby") and not has("controller", "--standby"), "--standby")
for c in ("controller", "standby"):
    check(any(v.startswith("checkpoints:/var/lib/nadc") for v in s[c]["volumes"]),
          f"{c} checkpoints")
for name in ("plant", "controller", "standby", "planner", "monitor", "recorder", "cli"):
    mounts = [v for v in s[name]["volumes"] if ":/etc/nadc/profiles/compose.xml" in v]
    check(len(mounts) == 1 and "compose-ds-client.xml" in mounts[0], f"{name} profile {mounts}")
    check("discovery" in s[name].get("depends_on", {}), f"{name} depends on discovery")
check(s["discovery"]["networks"]["nadc"]["ipv4_address"] == server, "discovery address")
ipam = config["networks"]["nadc"]["ipam"]["config"][0]
check(ipam["subnet"] == "10.213.77.0/24" and server not in ipam.get("ip_range", ""), "subnet")
print(f"  plant and planner: robots {robots}; standby: --standby; every service: "
      f"compose-ds-client.xml; discovery at {server} ({ipam})")
EOF

step "discovery image: its own base, offline"
mapfile -t packages < <("$repo/scripts/packages.sh" "$repo/deploy/discovery/packages.txt")
cached_base discovery "${packages[@]}"
docker import - nadc/discovery-base:bookworm <"$base_tar" >/dev/null || fail "docker import (discovery) failed"
# --network none: were the base to lack a package, apt would fail at once (and say installing:).
docker build --network none -f "$repo/deploy/discovery/Dockerfile" \
  --build-arg DISCOVERY_BASE=nadc/discovery-base:bookworm -t "nadc/discovery:$NADC_TAG" "$repo" \
  >"$work/build-discovery.log" 2>&1 \
  || { tail -20 "$work/build-discovery.log" >&2; fail "the discovery image does not build offline"; }
! grep -q 'installing:' "$work/build-discovery.log" || fail "the discovery base lacked packages (apt ran)"
user=$(docker run --rm --network none --entrypoint /bin/sh "nadc/discovery:$NADC_TAG" -c 'id -u; id -un' \
  | tr '\n' ' ')
[ "${user%% *}" != 0 ] || fail "nadc/discovery runs as root"
echo "  nadc/discovery:$NADC_TAG: user $user$(($(docker image inspect -f '{{.Size}}' \
  "nadc/discovery:$NADC_TAG") / 1000000)) MB"

# --- up ---------------------------------------------------------------------------------------
step "up the fleet (robots $NADC_FLEET_ROBOTS), discovery capture"
nsenter --net="$engine/netns" tcpdump -i any -U -n -s 128 -Z root -w "$work/discovery.pcap" \
  "udp and (dst net 224.0.0.0/4 or port $server_port)" >"$work/tcpdump.log" 2>&1 &
tcpdump_pid=$!
background "$tcpdump_pid"
for _ in $(seq 1 50); do grep -q 'listening on' "$work/tcpdump.log" && break; sleep 0.1; done
grep -q 'listening on' "$work/tcpdump.log" || fail "tcpdump did not start: $(cat "$work/tcpdump.log")"
compose up -d >"$work/up.log" 2>&1 || { cat "$work/up.log" >&2; fail "docker-compose up failed"; }
t_up=$(now)

step "every robot OK, owned by the primary (strength 100)"
# fleet_ok: /healthz 200 with every robot OK and owned by the primary (polled every 0.5 s).
fleet_ok() {
  sleep 0.5
  [ "$(http_get /healthz "$work/healthz.json")" = 200 ] \
    && owners "$work/healthz.json" --strength 100 --level OK >/dev/null 2>&1
}
wait_until 120 fleet_ok \
  || { owners "$work/healthz.json" --strength 100 --level OK || true
       fail "the fleet is not OK under the primary"; }
echo "  after $(since "$t_up") s of up"
owners "$work/healthz.json" --strength 100 --level OK || fail "owners"
owner_watch

step "every robot tracks (RobotState, client container)"
states_window "$work/states_base.jsonl" 10
"$check_samples" fleet "$work/states_base.jsonl" --robots "$NADC_FLEET_ROBOTS" \
  --min $((8 * rate_hz)) || fail "the fleet does not track"

step "discovery goes through the server"
sleep 1
kill -INT "$tcpdump_pid"
wait_background "$tcpdump_pid" || true
grep -E 'packets (captured|dropped by kernel)' "$work/tcpdump.log" | sed 's/^/  /'
multicast=$(tcpdump -r "$work/discovery.pcap" -n 'dst net 224.0.0.0/4' 2>/dev/null | wc -l)
to_server=$(tcpdump -r "$work/discovery.pcap" -n "dst host $server_address and dst port $server_port" \
  2>/dev/null | awk '{for (i = 1; i <= NF; i++) if ($i == ">") print $(i - 1)}' \
  | sed -E 's/\.[0-9]+$//' | sort -u)
echo "  multicast packets: $multicast; clients sending to $server_address:$server_port:" \
  "$(tr '\n' ' ' <<<"$to_server")"
[ "$multicast" -eq 0 ] || fail "$multicast multicast packets on the fleet's network"
# plant, controller, standby, planner, monitor and the client containers so far
[ "$(wc -w <<<"$to_server")" -ge 5 ] || fail "fewer than 5 participants talked to the discovery server"
# A participant with the plain compose.xml (multicast discovery: the image's own copy) on the
# same network finds none of the fleet's publishers; control, in the same container: with the
# fleet's client profile it receives RobotState.
network=${COMPOSE_PROJECT_NAME}_nadc
timeout 60 docker run --rm --network "$network" -v "$NADC_SCENARIO:/etc/nadc/scenario.yaml:ro" \
  -v "$repo/deploy/profiles/compose-ds-client.xml:/tmp/client.xml:ro" --entrypoint /bin/sh \
  "nadc/cli:$NADC_TAG" -c "
  nadc echo RobotState --count 1 --json --timeout 8 $dds_options >/tmp/plain.json 2>/tmp/plain.err
  echo \"plain exit=\$? samples=\$(grep -c '^{' /tmp/plain.json) \$(tail -1 /tmp/plain.err)\"
  nadc echo RobotState --count 1 --json --timeout 20 --profile /tmp/client.xml --domain $domain \
    >/tmp/client.json 2>/tmp/client.err
  echo \"client exit=\$? samples=\$(grep -c '^{' /tmp/client.json) \$(tail -1 /tmp/client.err)\"" \
  >"$work/plain.txt" 2>&1 || { cat "$work/plain.txt" >&2; fail "the plain participant's container failed"; }
sed 's/^/  /' "$work/plain.txt"
grep -Eq '^plain exit=[1-9][0-9]* samples=0 .*publishers matched: 0\)' "$work/plain.txt" \
  || fail "a participant with multicast discovery found the fleet (or failed otherwise)"
grep -Eq '^client exit=0 samples=1 ' "$work/plain.txt" \
  || fail "control: a client of the discovery server in the same container received no RobotState"

# --- failover ---------------------------------------------------------------------------------
# failover HOW: HOW (stop or kill) the primary while RobotState is recorded; the standby owns
# every robot within switch_limit_s; the robots keep tracking; then the primary comes back from
# the shared checkpoints and takes every robot back.
primary=$(container_of controller)
[ -n "$primary" ] || fail "no controller container"
failover() {
  local how=$1 t_off t_off_ns t_switch t_on t_back resumed k_off
  step "failover: docker $how the primary"
  http_get /healthz "$work/healthz_before_$how.json" >/dev/null
  owners "$work/healthz_before_$how.json" --strength 100 >"$work/owners_before_$how.txt" \
    || { cat "$work/owners_before_$how.txt"; fail "the primary does not own every robot"; }
  sed 's/^/  before: /' "$work/owners_before_$how.txt"
  # The switch is judged only when the machine lets the fleet run: its last 2 s came in full
  # with no stale interval (a loaded machine stalls the 50 ms loop: stale intervals of its own).
  states_start "$work/states_$how.jsonl"
  wait_until 30 quiet "$work/states_$how.jsonl" \
    || { quiet "$work/states_$how.jsonl" || true
         fail "the fleet did not run 2 s without a stale interval (machine load) within 30 s"; }
  t_off=$(now)
  t_off_ns=$(mono_ns)
  if [ "$how" = stop ]; then
    docker stop -t 5 "$primary" >/dev/null || fail "docker stop of the primary failed"
  else
    docker kill "$primary" >/dev/null || fail "docker kill of the primary failed"
  fi
  wait_until "$switch_limit_s" owned_by 50 "$t_off" \
    || fail "not every robot owned by the standby within $switch_limit_s s: $(tail -1 "$work/owners.log")"
  t_switch=$(owned_by 50 "$t_off")
  echo "  every robot owned by the standby $(since "$t_off" "$t_switch") s after docker $how" \
    "(/healthz polled every 0.2 s)"
  # Each robot's step then: the primary is gone, any checkpoint it wrote is of an earlier k.
  http_get /healthz "$work/healthz_switch_$how.json" >/dev/null
  [ "$(docker inspect -f '{{.State.Running}}' "$primary")" = false ] || fail "the primary still runs"
  # The robots across the switch: 2 s from the stop (ownership passed within the bound), and
  # 8 s (they track under the standby).
  # k_off: the step the plant was at when the signal went out (not the record's newest then).
  wait_until 30 sent_since "$work/states_$how.jsonl" "$t_off_ns" \
    || { tail -20 "$work/states_$how.jsonl.err" >&2; fail "no RobotState after docker $how"; }
  states_snapshot "$work/states_$how.jsonl"
  k_off=$("$check_samples" step-at "$work/states_$how.jsonl.snap" --sent-ns "$t_off_ns")
  wait_until 30 reached "$work/states_$how.jsonl" $((k_off + 8 * rate_hz)) \
    || { tail -20 "$work/states_$how.jsonl.err" >&2; fail "no RobotState 8 s after docker $how"; }
  states_stop
  states_snapshot "$work/states_$how.jsonl"
  echo "  RobotState from docker $how (k = $k_off) on:"
  "$check_samples" fleet "$work/states_$how.jsonl.snap" --robots "$NADC_FLEET_ROBOTS" \
    --min $((2 * rate_hz)) --from-k "$k_off" --to-k $((k_off + 2 * rate_hz)) \
    --switch "$stale_bound" >"$work/fleet_$how.txt" 2>&1 \
    || { cat "$work/fleet_$how.txt"
         fail "the switch cost more than $stale_bound braked steps in a row, or the robots" \
              "braked too often besides it"; }
  "$check_samples" fleet "$work/states_$how.jsonl.snap" --robots "$NADC_FLEET_ROBOTS" \
    --min $((8 * rate_hz - 8)) --from-k "$k_off" --to-k $((k_off + 8 * rate_hz)) \
    >>"$work/fleet_$how.txt" 2>&1 \
    || { cat "$work/fleet_$how.txt"; fail "the robots did not keep tracking under the standby"; }
  sed 's/^/  /' "$work/fleet_$how.txt"
  http_get /healthz "$work/healthz_standby_$how.json" >/dev/null
  owners "$work/healthz_standby_$how.json" --strength 50 \
    --more-changes-than "$work/healthz_before_$how.json" >"$work/owners_standby_$how.txt" \
    || { cat "$work/owners_standby_$how.txt"
         fail "/healthz does not name the standby with an owner change"; }
  sed 's/^/  standby: /' "$work/owners_standby_$how.txt"

  step "failover: the primary again ($how)"
  t_on=$(now)
  docker start "$primary" >/dev/null || fail "docker start of the primary failed"
  wait_until 30 owned_by 100 "$t_on" \
    || fail "the primary did not take every robot back: $(tail -1 "$work/owners.log")"
  t_back=$(owned_by 100 "$t_on")
  echo "  every robot owned by the primary again $(since "$t_on" "$t_back") s after docker start"
  # Resumed from the checkpoints the standby kept writing: each robot's is of a later step than
  # the robot's at the switch.
  docker logs --since "${t_on%.*}" "$primary" >"$work/primary_$how.log" 2>&1
  resumed=$(grep -c 'resumed from checkpoint at k = ' "$work/primary_$how.log")
  python3 - "$work/primary_$how.log" "$work/healthz_switch_$how.json" "$robots_n" <<'EOF' \
    || fail "the primary did not resume from the standby's checkpoints"
import json, re, sys
ks = {int(r): int(k) for r, k in
      re.findall(r"robot (\d+): resumed from checkpoint at k = (\d+)", open(sys.argv[1]).read())}
at_switch = {r["robot"]: r["k"] for r in json.load(open(sys.argv[2]))["robots"]}
n = int(sys.argv[3])
if len(ks) != n:
    sys.exit(f"{len(ks)} robots resumed from a checkpoint, not {n}")
early = {r: (k, at_switch.get(r)) for r, k in ks.items() if not k > at_switch.get(r, k)}
if early:
    sys.exit(f"checkpoints (k, k at the switch) not later than the switch: {early}")
print(f"  the primary resumed {n} robots from checkpoints at k = {min(ks.values())}.."
      f"{max(ks.values())}, written by the standby after the switch (k = "
      f"{min(at_switch.values())}..{max(at_switch.values())})")
EOF
  [ "$resumed" -ge "$robots_n" ] || fail "resumed $resumed robots"
  sleep 2
  http_get /healthz "$work/healthz_back_$how.json" >/dev/null
  owners "$work/healthz_back_$how.json" --strength 100 \
    --more-changes-than "$work/healthz_standby_$how.json" >"$work/owners_back_$how.txt" \
    || { cat "$work/owners_back_$how.txt"; fail "/healthz does not name the primary again"; }
  sed 's/^/  back: /' "$work/owners_back_$how.txt"
  local stale mean_before mean_standby
  stale=$(sed -n '1s/.*grew by \([0-9]*\) at most.*/\1/p' "$work/fleet_$how.txt")
  mean_before=$(sed -n 's/.*mean \([0-9.]*\) max.*/\1/p' "$work/owners_before_$how.txt")
  mean_standby=$(sed -n 's/.*mean \([0-9.]*\) max.*/\1/p' "$work/owners_standby_$how.txt")
  figures+=("docker $how: standby owns every robot after $(since "$t_off" "$t_switch") s, primary
    again after $(since "$t_on" "$t_back") s; stale intervals per robot in the 2 s from the
    signal: $stale at most; tracking error norm (mean of the robots) before $mean_before,
    under the standby $mean_standby")
}
figures=()
failover stop
failover kill

step "the fleet tracks under the primary again"
# Owned by the primary, and every robot OK again. Both controllers publish each robot's
# EstimatorDiagnostics, with counters of their own (missing_reference 0 from one and 1 from
# the other); the monitor takes the owner's only. (Before it did, every flip of a counter
# between the two was a new event, and robots stayed DEGRADED with reference_missing for
# more than 60 s after the primary's return.)
http_get /healthz "$work/healthz_after.json" >/dev/null
owners "$work/healthz_after.json" --strength 100 --no-fault | sed 's/^/  /'
[ "${PIPESTATUS[0]}" -eq 0 ] || fail "the fleet is not owned by the primary, or a robot is FAULT"
# The event hold (health.event_hold_s, 5 s) after the last counter step, and a margin.
wait_healthz 200 30 || fail "not every robot OK within 30 s of the primary's return"
nadc_client 60 echo EstimatorDiagnostics --count $((2 * robots_n * rate_hz)) --json --timeout 30 \
  >"$work/diagnostics_after.jsonl" 2>"$work/diagnostics_after.err" \
  || { tail -20 "$work/diagnostics_after.err" >&2; fail "nadc echo EstimatorDiagnostics failed"; }
python3 - "$work/diagnostics_after.jsonl" <<'EOF'
import json, sys
seen = {}
for line in open(sys.argv[1]):
    if line.startswith("{"):
        d = json.loads(line)
        seen.setdefault(d["robot_id"], set()).add(d["missing_reference"])
two = {r: sorted(v) for r, v in seen.items() if len(v) > 1}
print(f"  EstimatorDiagnostics' missing_reference over 2 s (primary and standby publish it; the "
      f"monitor reads the owner's): "
      f"{len(two)} of {len(seen)} robots with more than one value {dict(list(two.items())[:3])}")
EOF
states_window "$work/states_after.jsonl" 10
"$check_samples" fleet "$work/states_after.jsonl" --robots "$NADC_FLEET_ROBOTS" \
  --min $((8 * rate_hz)) || fail "the fleet does not track after the failovers"
printf '  %s\n' "${figures[@]}"
docker stats --no-stream --format '  {{.Name}}: CPU {{.CPUPerc}}, memory {{.MemUsage}}' || true
kill "$owner_watch_pid" && { wait_background "$owner_watch_pid" || true; } # (ended: 143)

compose_down_and_stop
