#!/usr/bin/env bash
# GIVEN a namespace with a veth pair up, an address and a default route on it
# WHEN nadc up runs (lockstep and realtime) with the default profile
# THEN a capture on the veth sees no UDP from nadc, while it does see a test datagram sent
#      through the same route (positive control: the capture works).
source "$(dirname "$0")/../support/lib.sh"
enter_private_netns "$@"
setup_work
ip link add nadc_v0 type veth peer name nadc_v1
ip addr add 10.251.0.1/24 dev nadc_v0
ip link set nadc_v0 up
ip link set nadc_v1 up
ip link set nadc_v0 multicast on
ip route add default via 10.251.0.2 dev nadc_v0
# neighbour entry so datagrams to the gateway leave without ARP failure
ip neigh add 10.251.0.2 lladdr 02:00:00:00:00:02 dev nadc_v0 nud permanent
timeout 60 tcpdump -i nadc_v0 -n -U -w "$work/cap.pcap" udp 2> "$work/tcpdump.err" &
TCPDUMP=$!
sleep 1
python3 -c "import socket; s=socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.sendto(b'positive-control', ('192.0.2.1', 7400))"
timeout 120 $(weighted) "$NADC_BIN_DIR/nadc" up --deterministic --duration 20 --controller adaptive \
  --domain "$domain" --quiet > "$work/up1.txt" || fail "nadc up (lockstep) failed"
timeout 60 $(weighted) "$NADC_BIN_DIR/nadc" up --mode realtime --duration 3 --controller adaptive \
  --domain "$domain" --quiet > "$work/up2.txt" || fail "nadc up (realtime) failed"
python3 -c "import socket; s=socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.sendto(b'positive-control', ('192.0.2.1', 7400))"
sleep 1
kill -INT $TCPDUMP; wait $TCPDUMP || true
# Positive control that the capture sees DDS: the same run with Fast DDS's default
# participant (builtin transports, multicast discovery) must show up on the veth.
python3 - "$(dirname "$0")/../../deploy/profiles/localhost.xml" "$work/leaky.xml" <<'PY'
import re, sys
s = open(sys.argv[1]).read()
s = re.sub(r'<participant profile_name="nadc_participant">.*?</participant>',
           '<participant profile_name="nadc_participant"><rtps><name>leaky</name></rtps></participant>',
           s, flags=re.S)
open(sys.argv[2], "w").write(s)
PY
timeout 30 tcpdump -i nadc_v0 -n -U -w "$work/leak.pcap" udp 2>/dev/null &
TCPDUMP=$!
sleep 1
timeout 60 $(weighted) "$NADC_BIN_DIR/nadc" up --deterministic --duration 2 --controller adaptive --profile "$work/leaky.xml" \
  --domain "$domain" --quiet > "$work/up3.txt" 2>&1 || true
sleep 1
kill -INT $TCPDUMP; wait $TCPDUMP || true
leaked=$(tcpdump -n -r "$work/leak.pcap" 2>/dev/null | wc -l)
[ "$leaked" -gt 0 ] || fail "positive control: the default Fast DDS participant showed no UDP on the veth"
ok "positive control: a default Fast DDS participant sends $leaked UDP packets on the veth"
tcpdump -n -r "$work/cap.pcap" 2>/dev/null > "$work/cap.txt" || true
cat "$work/cap.txt"
total=$(wc -l < "$work/cap.txt")
control=$(grep -c "192.0.2.1.7400" "$work/cap.txt" || true)
[ "$control" -eq 2 ] || fail "positive control: expected the 2 test datagrams, captured $control"
[ "$total" -eq "$control" ] || fail "$((total - control)) UDP packet(s) left loopback"
grep -q "x real time" "$work/up1.txt" || fail "positive control: the lockstep run did not run"
ok "no UDP on the veth during both runs; the 2 control datagrams were captured"
finish
