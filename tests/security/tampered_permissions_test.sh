#!/usr/bin/env bash
# Permissions cannot be edited, forged or borrowed. The planner (genuine certificate and key)
# wants to publish torques:
#   tampered  it adds nadc/WheelTorque to the publish list inside its signed permissions
#             file: the signature no longer verifies, the participant is refused at creation
#   forged    it re-signs the edited permissions (and the governance) with a permissions CA
#             of its own and trusts that CA locally: it is created and may create the writer,
#             but every genuine participant validates the permissions against the real
#             permissions CA and refuses it: no match, neither for torques nor for state
#   borrowed  it presents the controller's genuine signed permissions: they name another
#             subject, the participant is refused at creation
# Genuine peers (plant identity) accept exactly one match each: the positive control's.
source "$(dirname "$0")/../support/lib.sh"
ensure_packages openssl
enter_private_netns "$@"
setup_work
setup_pki

planner="$pki/planner"
edited="$work/edited-permissions"
mkdir -p "$edited"
add_torque='s|<topic>nadc/Reference</topic>|<topic>nadc/Reference</topic><topic>nadc/WheelTorque</topic>|'
sed "$add_torque" "$planner/permissions.p7s" >"$edited/tampered.p7s"
cmp -s "$planner/permissions.p7s" "$edited/tampered.p7s" && { echo "FATAL: nothing tampered"; exit 1; }
derive_profile "$(profile_of planner)" "$work/tampered.xml" \
  "s|$planner/permissions.p7s|$edited/tampered.p7s|"

rogue="$work/rogue"
"$make_pki" --out "$rogue" --identity planner >"$work/logs/make_rogue_pki.log"
sed "$add_torque" "$planner/permissions.xml" >"$edited/forged.xml"
openssl smime -sign -in "$edited/forged.xml" -text -out "$edited/forged.p7s" \
  -signer "$rogue/permissions_ca.pem" -inkey "$rogue/ca-private/permissions_ca.key"
derive_profile "$(profile_of planner)" "$work/forged.xml" \
  "s|$pki/permissions_ca.pem|$rogue/permissions_ca.pem|" \
  "s|$pki/governance.p7s|$rogue/governance.p7s|" \
  "s|$planner/permissions.p7s|$edited/forged.p7s|"
derive_profile "$(profile_of planner)" "$work/borrowed.xml" \
  "s|$planner/permissions.p7s|$pki/controller/permissions.p7s|"

w=$negative_wait_s
peer=$((w + 4))
start_probe peer_torque_reader match --profile "$(profile_of plant)" --subscribe \
  --topic nadc/WheelTorque --full-duration --max-matched 1 --duration-s "$peer"
start_probe peer_state_writer match --profile "$(profile_of plant)" --publish --topic nadc/RobotState \
  --max-matched 1 --duration-s "$peer"
sleep 1
start_probe forged_publishes_torque match --profile "$work/forged.xml" --publish \
  --topic nadc/WheelTorque --duration-s "$w"
start_probe forged_reads_state match --profile "$work/forged.xml" --subscribe --topic nadc/RobotState \
  --duration-s "$w"
start_probe control_publishes_torque match --profile "$(profile_of controller)" --publish \
  --topic nadc/WheelTorque --duration-s "$w"
start_probe control_reads_state match --profile "$(profile_of planner)" --subscribe \
  --topic nadc/RobotState --duration-s "$w"
expect_probe tampered 3 "tampered permissions file: participant refused" match \
  --profile "$work/tampered.xml" --publish --topic nadc/WheelTorque --duration-s 1
verify_doc() { openssl smime -verify -in "$1" -CAfile "$pki/permissions_ca.pem" -text -out /dev/null; }
check "cause: openssl finds the tampered file's signature invalid" fails verify_doc "$edited/tampered.p7s"
check "cause: ... and the original file's signature valid (the edit is the only difference)" \
  verify_doc "$planner/permissions.p7s"
expect_probe borrowed 3 "the controller's permissions presented by the planner: participant refused" match \
  --profile "$work/borrowed.xml" --publish --topic nadc/WheelTorque --duration-s 1
check "neither refusal came from authentication (the planner's identity is valid)" \
  fails grep -q validate_local_identity "$work/logs/tampered.log" "$work/logs/borrowed.log"

finish_probe forged_publishes_torque 5 \
  "forged permissions (own permissions CA): WheelTorque writer matched no reader"
check_log forged_publishes_torque "entity=created" \
  "... although its own plugin let it create the writer (the refusal is remote)"
finish_probe forged_reads_state 5 "forged permissions: the whole participant is refused (no RobotState)"
finish_probe control_publishes_torque 0 "control: the genuine controller's WheelTorque writer matched"
finish_probe control_reads_state 0 "control: the genuine planner reads RobotState"
finish_probe peer_torque_reader 0 "the plant's WheelTorque reader matched only the genuine controller"
finish_probe peer_state_writer 0 "the plant's RobotState writer matched only the genuine planner"
finish
