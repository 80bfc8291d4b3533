#!/usr/bin/env bash
# What the secure mode puts on the wire is encrypted. Both phases run a WheelTorque writer and
# reader over UDP on loopback only (shared memory removed from the profiles so that tcpdump
# sees every byte), the writer stamping a marker robot_id 0x5EC0DE42 into every sample:
#   plain   localhost.xml: the capture shows the marker and the topic name in the clear (the
#           method works)
#   secure  the secure profiles: samples still arrive, but neither the marker nor the type
#           name appears anywhere in the capture, and the topic name only inside the signed
#           permissions documents that the authentication handshake carries in the clear
#           (DDS-Security sends permissions signed, not encrypted); discovery data is encrypted
source "$(dirname "$0")/../support/lib.sh"
ensure_packages openssl tcpdump
enter_private_netns "$@"
setup_work
setup_pki

marker_id=1589698114     # 0x5EC0DE42
marker_bytes=" 42 de c0 5e" # little-endian CDR, as od prints it
udp_only() { # SRC DEST: the profile without the shared-memory transport
  awk '/<userTransports>/ {u = 1} u && /nadc_shm/ {next} /<\/userTransports>/ {u = 0} {print}' \
    "$1" >"$2"
  ! grep -q nadc_shm <<<"$(grep -A3 '<userTransports>' "$2")"
}
for p in "$localhost_profile:plain" "$(profile_of controller):controller" "$(profile_of plant):plant"; do
  udp_only "${p%:*}" "$work/${p##*:}-udp.xml" || { echo "FATAL: shared memory still in ${p%:*}"; exit 1; }
done

# capture PHASE WRITER-PROFILE READER-PROFILE: a writer/reader pair under tcpdump.
capture() {
  local pcap="$work/$1.pcap"
  tcpdump -i lo -U -n -w "$pcap" udp >"$work/logs/tcpdump_$1.log" 2>&1 &
  local dump=$!
  children+=($dump)
  wait_for_log "tcpdump_$1" "listening on" 10 || { echo "FATAL: tcpdump did not start"; exit 1; }
  start_probe "$1_writer" match --profile "$2" --publish --topic nadc/WheelTorque \
    --robot-id "$marker_id" --duration-s 4
  expect_probe "$1_reader" 0 "$1: the reader received 20 torques over UDP" match --profile "$3" \
    --subscribe --topic nadc/WheelTorque --min-received 20 --duration-s 10
  finish_probe "$1_writer" 0 "$1: the writer matched the reader"
  sleep 0.5
  kill -INT "$dump"
  wait "$dump" || true
  echo "      $1 capture: $(stat -c %s "$pcap") bytes"
}
hex_of() { od -An -v -tx1 "$1" | tr -d '\n'; }
seen() { # DESCRIPTION EXPECTED(yes|no) COMMAND...
  local what=$1 expected=$2 got=no
  shift 2
  "$@" && got=yes
  if [ "$got" = "$expected" ]; then pass "$what"; else failed "$what"; fi
}
has_marker() { hex_of "$1" | grep -c -F "$marker_bytes" >/dev/null; } # -c: reads all (pipefail)
has_text() { grep -q -a -F "$2" "$1"; }

capture plain "$work/plain-udp.xml" "$work/plain-udp.xml"
capture secure "$work/controller-udp.xml" "$work/plant-udp.xml"
seen "plain: RTPS traffic captured" yes has_text "$work/plain.pcap" RTPS
seen "plain: the sample marker is readable on the wire" yes has_marker "$work/plain.pcap"
type_name=nadc::msg::WheelTorque
# Occurrences of the topic name (or of its lockstep batch and log topics', nadc/WheelTorqueBatch
# and nadc/WheelTorqueLog, which the permissions grant beside it) outside a <topic> element of a
# permissions document.
bare_topic() { [ "$(grep -a -o -E 'nadc/WheelTorque(Batch|Log)?' "$1" | wc -l)" -gt \
  "$(grep -a -o -E '<topic>nadc/WheelTorque(Batch|Log)?</topic>' "$1" | wc -l)" ]; }
seen "plain: the type name is readable on the wire (discovery)" yes has_text "$work/plain.pcap" "$type_name"
seen "plain: the topic name is readable on the wire (discovery)" yes bare_topic "$work/plain.pcap"
seen "secure: RTPS traffic captured" yes has_text "$work/secure.pcap" RTPS
seen "secure: the handshake carried the signed permissions" yes has_text "$work/secure.pcap" \
  "<topic>nadc/WheelTorque</topic>"
seen "secure: the sample marker is not on the wire" no has_marker "$work/secure.pcap"
seen "secure: the type name is not on the wire (discovery encrypted)" no has_text \
  "$work/secure.pcap" "$type_name"
seen "secure: the topic name is on the wire only inside permissions documents" no bare_topic \
  "$work/secure.pcap"
finish
