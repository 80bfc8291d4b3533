#!/usr/bin/env bash
# A participant whose certificate comes from another CA is refused, even when it copies
# everything public: the attacker runs make_pki.sh itself, so its CAs carry the same subject
# names as ours ("nadc Identity CA") and its certificates the same subjects (CN=nadc-controller,
# ...), only the keys differ. Cases, all at the same time in one domain, next to genuine peers
# (a plant-identity WheelTorque reader and RobotState writer that each accept exactly one
# match: the positive control's):
#   full   another CA for everything (identity, permissions, governance): created, no match
#   hybrid a foreign identity, but our genuine signed permissions and governance: no match
#   local  a foreign certificate presented under our identity CA: refused at creation
# Positive controls: the genuine controller publishes torques, the genuine client reads state.
source "$(dirname "$0")/../support/lib.sh"
ensure_packages openssl
enter_private_netns "$@"
setup_work
setup_pki

rogue="$work/rogue"
"$make_pki" --out "$rogue" >"$work/logs/make_rogue_pki.log"
hybrid_profile() { # NAME: our profile of NAME with the rogue identity CA, cert and key
  derive_profile "$(profile_of "$1")" "$work/hybrid-$1.xml" \
    "s|$pki/identity_ca.pem|$rogue/identity_ca.pem|" \
    "s|$pki/$1/cert.pem|$rogue/$1/cert.pem|" "s|$pki/$1/key.pem|$rogue/$1/key.pem|"
  echo "$work/hybrid-$1.xml"
}
hybrid_client=$(hybrid_profile client)
hybrid_controller=$(hybrid_profile controller)
derive_profile "$(profile_of controller)" "$work/local-controller.xml" \
  "s|$pki/controller/cert.pem|$rogue/controller/cert.pem|" \
  "s|$pki/controller/key.pem|$rogue/controller/key.pem|"
echo "rogue identity CA: $(openssl x509 -in "$rogue/identity_ca.pem" -noout -subject) (same name, other key)"

w=$negative_wait_s
peer=$((w + 4))
start_probe peer_torque_reader match --profile "$(profile_of plant)" --subscribe \
  --topic nadc/WheelTorque --full-duration --max-matched 1 --duration-s "$peer"
start_probe peer_state_writer match --profile "$(profile_of plant)" --publish --topic nadc/RobotState \
  --max-matched 1 --duration-s "$peer"
sleep 1
start_probe full_publishes_torque match --profile "$rogue/profiles/secure-controller.xml" --publish \
  --topic nadc/WheelTorque --duration-s "$w"
start_probe full_reads_state match --profile "$rogue/profiles/secure-client.xml" --subscribe \
  --topic nadc/RobotState --duration-s "$w"
start_probe hybrid_publishes_torque match --profile "$hybrid_controller" --publish \
  --topic nadc/WheelTorque --duration-s "$w"
start_probe hybrid_reads_state match --profile "$hybrid_client" --subscribe --topic nadc/RobotState \
  --duration-s "$w"
start_probe control_publishes_torque match --profile "$(profile_of controller)" --publish \
  --topic nadc/WheelTorque --duration-s "$w"
start_probe control_reads_state match --profile "$(profile_of client)" --subscribe \
  --topic nadc/RobotState --duration-s "$w"
expect_probe local_foreign_cert 3 "foreign certificate under our identity CA: participant refused" match \
  --profile "$work/local-controller.xml" --publish --topic nadc/WheelTorque --duration-s 1

finish_probe full_publishes_torque 5 "controller from another CA: its WheelTorque writer matched no reader"
finish_probe full_reads_state 5 "client from another CA: no RobotState, no match"
finish_probe hybrid_publishes_torque 5 \
  "foreign controller identity with our signed permissions: WheelTorque matched no reader"
finish_probe hybrid_reads_state 5 "foreign client identity with our signed permissions: no RobotState"
for p in full_publishes_torque full_reads_state hybrid_publishes_torque hybrid_reads_state; do
  check "$p: its handshakes with the genuine participants failed (unauthorized=$(probe_field "$p" unauthorized))" \
    test "$(probe_field "$p" unauthorized)" -ge 1
done
finish_probe control_publishes_torque 0 "control: the genuine controller's WheelTorque writer matched"
finish_probe control_reads_state 0 "control: the genuine client read RobotState"
finish_probe peer_torque_reader 0 "the plant's WheelTorque reader matched only the genuine controller"
finish_probe peer_state_writer 0 "the plant's RobotState writer matched only the genuine client"
finish
