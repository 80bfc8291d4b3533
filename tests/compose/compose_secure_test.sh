#!/usr/bin/env bash
# The secure mode of the docker compose deployment (DDS-Security), built and run for real
# (ctest label "compose"), on the machinery of compose_test.sh (tests/support/lib_compose.sh: private
# dockerd in a loopback-only namespace; the images the compose test built and saved from the
# same sources, or, when there are none, the images built from source offline as it does).
#
# The PKI is generated at test time (deploy/security/make_pki.sh --compose) into the work
# folder and removed with it; then `up` with deploy/docker-compose.secure.yml, while tcpdump
# records every UDP packet on the compose network (inside the engine's namespace). Checks:
#   - /healthz OK and /metrics with the estimator's series: the monitor authenticated and
#     receives RobotState, Reference and EstimatorDiagnostics
#   - every container sees the CA certificates, the governance and its own identity only
#     (one key.pem, its own), and runs the secure profile
#   - a client container with the client identity receives EstimatorDiagnostics (finite
#     innovations, mean diag(P) decreasing) and publishes a Disturbance the plant queues (its
#     payload mass is the marker looked for on the wire; it applies after the test, t = 80000 s)
#   - containers WITHOUT credentials (docker-compose.yml alone: the plain compose.xml) get
#     nothing: a client receives no RobotState, Reference, EstimatorDiagnostics or
#     HealthStatus (no secure publisher matched); a rogue controller never serves the robot,
#     and with the real one stopped the plant applies zero torque (stale intervals count up);
#     control: the secure controller, started again, drives the plant
#   - the capture: RTPS from every container, yet neither the marker nor the type names of
#     the secure-only topics (Disturbance, PlanRequest) anywhere; control: the type names
#     the credential-less containers announce are readable in the same capture
# then `down`, engine stopped. Cleans up (PKI included) on every exit path.
#
# Usage: tests/compose/compose_secure_test.sh BIN_DIR   (environment: tests/support/lib_compose.sh)
# shellcheck source=tests/compose/compose_entry.sh
source "$(dirname "${BASH_SOURCE[0]}")/compose_entry.sh" "$@"
compose_init "secure compose test" 2400
reuse_images=true # the images are the compose test's: here only the secure mode is new
compose_files+=(-f "$repo/deploy/docker-compose.secure.yml")
services=(plant controller planner monitor)
marker_kg=12.3456789 # the Disturbance's payload mass: 8 bytes looked for in the capture
# The compose file alone: containers of the same project and network, without credentials.
plain_compose() { timeout "$1" docker-compose -f "$compose_file" "${@:2}"; }
# count_in FILE HEX: occurrences of the bytes HEX in FILE.
count_in() {
  python3 -c 'import sys; print(open(sys.argv[1], "rb").read().count(bytes.fromhex(sys.argv[2])))' \
    "$1" "$2"
}
# The container of a compose service.
container_of() {
  docker ps -q --filter "label=com.docker.compose.project=$COMPOSE_PROJECT_NAME" \
    --filter "label=com.docker.compose.service=$1" --filter "label=com.docker.compose.oneoff=False"
}
hex_of_text() { printf '%s' "$1" | od -An -v -tx1 | tr -d ' \n'; }

install_tools openssl tcpdump

# The PKI is generated while the images are prepared (it is needed from `up` on).
step "generate the PKI (make_pki.sh --compose)"
export NADC_PKI=$work/pki
"$repo/deploy/security/make_pki.sh" --out "$NADC_PKI" --compose >"$work/make_pki.log" 2>&1 &
pki_pid=$!
background "$pki_pid"

prepare_images

step "PKI ready"
wait_background "$pki_pid" || { cat "$work/make_pki.log" >&2; fail "make_pki.sh failed"; }
for name in "${services[@]}" client; do
  [ "$(stat -c '%u %a' "$NADC_PKI/$name/key.pem")" = "10001 600" ] \
    || fail "$name/key.pem is not mode 600 of the containers' user 10001"
done

# --- up, with the capture running -------------------------------------------------------------
step "up (secure), capture on the compose network"
# nsenter execs tcpdump: $! is tcpdump's PID.
nsenter --net="$engine/netns" tcpdump -i any -U -n -s 0 -Z root -w "$work/compose.pcap" udp \
  >"$work/tcpdump.log" 2>&1 &
tcpdump_pid=$!
background "$tcpdump_pid"
for _ in $(seq 1 50); do grep -q 'listening on' "$work/tcpdump.log" && break; sleep 0.1; done
grep -q 'listening on' "$work/tcpdump.log" || fail "tcpdump did not start: $(cat "$work/tcpdump.log")"
up_and_subscribe 200

step "wait for /healthz OK (monitor authenticated)"
wait_healthz 200 120 || fail "the monitor's /healthz did not answer 200 OK"
check_metrics nadc_innovation_norm nadc_nis nadc_covariance_diag_mean nadc_tracking_error_norm

step "each service container: its own identity only"
# What a container sees: its user, the PKI folder, every key, the authentication plugin.
lister="id -u; ls -A /etc/nadc/pki | LC_ALL=C sort; find /etc/nadc -name key.pem;
  grep -c '<value>builtin.PKI-DH</value>' $profile_in_container"
# check_identity WHO NAME LISTING: the listing shows identity NAME's files and no other key.
check_identity() {
  local wanted
  wanted=$(echo 10001
    printf '%s\n' governance.p7s identity_ca.pem "$2" permissions_ca.pem | LC_ALL=C sort
    printf '%s\n' "/etc/nadc/pki/$2/key.pem" 1)
  [ "$3" = "$wanted" ] || fail "$1 sees other files than its own identity: $(tr '\n' ' ' <<<"$3")"
  echo "  $1: /etc/nadc/pki = CAs, governance, $2/ (one key: its own); secure profile"
}
for service in "${services[@]}"; do
  seen=$(docker exec "$(container_of "$service")" sh -c "$lister" 2>&1) \
    || fail "cannot list the files of $service: $seen"
  check_identity "$service" "$service" "$seen"
done

step "client identity: EstimatorDiagnostics"
check_diagnostics 200

step "client identity: its files; a Disturbance the plant queues"
timeout 60 docker-compose "${compose_files[@]}" run --rm -T --entrypoint /bin/sh cli -c "
  $lister; echo ---
  nadc inject payload --mass $marker_kg --offset 0.1 --at 80000 --robot 1 $dds_options" \
  >"$work/inject.log" 2>"$work/inject.err" \
  || { cat "$work/inject.log" "$work/inject.err" >&2; fail "the client container failed"; }
check_identity cli client "$(sed '/^---$/,$d' "$work/inject.log")"
grep -q 'queued it' "$work/inject.log" || fail "the plant did not confirm: $(cat "$work/inject.log")"
sed '1,/^---$/d; s/^/  /' "$work/inject.log"

# --- no credentials -----------------------------------------------------------------------------
step "no credentials: client and rogue controller"
# Readers in one plain client container while the secure system runs; each reports its exit
# code, sample count and matched publishers.
plain_topics=(RobotState Reference EstimatorDiagnostics HealthStatus)
plain_compose 90 run --rm -T --entrypoint /bin/sh cli -c "
  for t in ${plain_topics[*]}; do
    (nadc echo \$t --count 1 --json --timeout 8 $dds_options >/tmp/\$t.json 2>/tmp/\$t.err
     echo \"\$t exit=\$? samples=\$(grep -c '^{' /tmp/\$t.json) \$(tail -1 /tmp/\$t.err)\") &
  done
  wait" >"$work/plain_client.txt" 2>"$work/plain_client.err" &
plain_pid=$!
background "$plain_pid"
# Meanwhile a rogue controller (the same compose file alone): the two plain participants see
# each other (so the refusal is the security's, not a broken profile).
rogue=${COMPOSE_PROJECT_NAME}_rogue_controller
plain_compose 60 run -d --name "$rogue" controller >/dev/null 2>"$work/rogue.err" \
  || { cat "$work/rogue.err" >&2; fail "cannot start the rogue controller"; }
wait_background "$plain_pid" || { cat "$work/plain_client.err" >&2; fail "the plain client failed"; }
sed 's/^/  /' "$work/plain_client.txt"
for topic in "${plain_topics[@]}"; do
  # Only the rogue's own EstimatorDiagnostics writer may match (it has nothing to publish).
  matched=0
  [ "$topic" != EstimatorDiagnostics ] || matched="[01]"
  grep -Eq "^$topic exit=[1-9][0-9]* samples=0 .*publishers matched: $matched\)" \
    "$work/plain_client.txt" || fail "the client without credentials got $topic (or failed otherwise)"
done
# The secure controller stopped, the rogue still running: through the client identity, the
# plant applies no torque.
controller=$(container_of controller)
docker stop -t 2 "$controller" >/dev/null || fail "docker stop controller failed"
nadc_client 60 echo RobotState --count 40 --json --timeout 30 >"$work/state_rogue.jsonl" \
  2>"$work/state.err" || { tail -20 "$work/state.err" >&2; fail "no RobotState (client identity)"; }
"$check_samples" stopped "$work/state_rogue.jsonl" --min 40 || fail "the plant applies a torque"
[ "$(docker inspect -f '{{.State.Running}}' "$rogue")" = true ] \
  || fail "the rogue controller did not keep running: $(docker logs --tail 20 "$rogue" 2>&1)"
docker logs "$rogue" >"$work/rogue.log" 2>&1
if grep -q 'serving robot' "$work/rogue.log"; then
  fail "the rogue controller served a robot: $(grep 'serving robot' "$work/rogue.log")"
fi
echo "  rogue controller: running, served no robot"
docker rm -f "$rogue" >/dev/null

step "control: the secure controller drives the plant again"
docker start "$controller" >/dev/null || fail "docker start controller failed"
for _ in $(seq 1 60); do # its second "serving robot 1" since the container was created
  [ "$(docker logs "$controller" 2>&1 | grep -c 'serving robot 1')" -ge 2 ] && break
  sleep 0.5
done
nadc_client 60 echo RobotState --count 20 --json --timeout 30 >"$work/state_back.jsonl" \
  2>"$work/state.err" || { tail -20 "$work/state.err" >&2; fail "no RobotState (client identity)"; }
"$check_samples" applied "$work/state_back.jsonl" --min 20 || fail "the plant does not apply the torques"

# --- what was on the wire ---------------------------------------------------------------------
step "capture: nothing in the clear"
kill -INT "$tcpdump_pid"
wait_background "$tcpdump_pid" || true
grep -E 'packets (captured|dropped by kernel)' "$work/tcpdump.log" | sed 's/^/  /'
sources=$(tcpdump -r "$work/compose.pcap" -n -q 2>/dev/null \
  | awk '{for (i = 1; i <= NF; i++) if ($i == ">") print $(i - 1)}' \
  | sed -E 's/^([0-9]+\.[0-9]+\.[0-9]+\.[0-9]+).*/\1/' | sort -u | tr '\n' ' ')
rtps=$(count_in "$work/compose.pcap" "$(hex_of_text RTPS)")
echo "  $(stat -c %s "$work/compose.pcap") bytes, $rtps RTPS messages, from: $sources"
[ "$(wc -w <<<"$sources")" -ge 5 ] || fail "the capture has UDP from fewer than 5 containers"
[ "$rtps" -gt 1000 ] || fail "only $rtps RTPS messages captured"
marker_hex=$(python3 -c 'import struct, sys; print(struct.pack("<d", float(sys.argv[1])).hex())' \
  "$marker_kg")
n=$(count_in "$work/compose.pcap" "$marker_hex")
[ "$n" -eq 0 ] || fail "the Disturbance's payload mass is readable on the wire ($n times)"
echo "  the Disturbance marker ($marker_kg kg, $marker_hex): not on the wire"
for type in nadc::msg::Disturbance nadc::msg::PlanRequest; do
  n=$(count_in "$work/compose.pcap" "$(hex_of_text "$type")")
  [ "$n" -eq 0 ] || fail "$type is readable on the wire ($n times): discovery not encrypted"
done
echo "  the type names of the secure-only topics: not on the wire (discovery encrypted)"
n=$(count_in "$work/compose.pcap" "$(hex_of_text nadc::msg::RobotState)")
[ "$n" -gt 0 ] || fail "control: the plain containers' discovery is not in the capture"
echo "  control: nadc::msg::RobotState readable $n times (the credential-less containers)"

compose_down_and_stop
