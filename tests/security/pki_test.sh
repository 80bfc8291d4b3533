#!/usr/bin/env bash
# The PKI that deploy/security/make_pki.sh generates (no DDS here):
# - identity CA and permissions CA are different authorities (CVE-2023-24010), and each
#   signs only its own kind: certificates verify against the identity CA only, governance
#   and permissions against the permissions CA only; make_pki.sh refuses a one-CA PKI;
# - every grant names its own certificate's subject; only the controller may publish
#   WheelTorque; the governance protects every topic nadc uses;
# - the profiles keep localhost.xml's profile names and point at the right files;
# - no private key is tracked by git, and generated private keys are owner-only.
source "$(dirname "$0")/../support/lib.sh"
ensure_packages openssl
setup_work
setup_pki

fingerprint() { openssl x509 -in "$1" -noout -fingerprint -sha256; }
pubkey() { openssl x509 -in "$1" -noout -pubkey; }
subject() { openssl x509 -in "$1" -noout -subject -nameopt RFC2253 | sed 's/^subject=//'; }
differ() { [ "$1" != "$2" ]; }
verify_doc() { openssl smime -verify -in "$1" -CAfile "$2" -text -out /dev/null; }

id_ca="$pki/identity_ca.pem"
perm_ca="$pki/permissions_ca.pem"
echo "identity CA:    $(subject "$id_ca")  $(fingerprint "$id_ca")"
echo "permissions CA: $(subject "$perm_ca")  $(fingerprint "$perm_ca")"
check "the two CAs have different SHA-256 fingerprints" \
  differ "$(fingerprint "$id_ca")" "$(fingerprint "$perm_ca")"
check "the two CAs have different public keys" differ "$(pubkey "$id_ca")" "$(pubkey "$perm_ca")"
check "the two CAs have different subjects" differ "$(subject "$id_ca")" "$(subject "$perm_ca")"
check "the permissions CA did not sign the identity CA" fails openssl verify -CAfile "$perm_ca" "$id_ca"

check "governance verifies against the permissions CA" verify_doc "$pki/governance.p7s" "$perm_ca"
check "governance does not verify against the identity CA" \
  fails verify_doc "$pki/governance.p7s" "$id_ca"

topics=$(sed -n 's/.*inline constexpr const char\* k[A-Za-z]* = "\(nadc\/[A-Za-z]*\)";.*/\1/p' \
  "$NADC_SOURCE_DIR/services/common/include/nadc/dds/participant.hpp")
check "participant.hpp names the 9 nadc topics" test "$(wc -l <<<"$topics")" -eq 9
# The lockstep batch and log topics (docs/TOPICS.md, "Batches"; named from the per-step topics by
# batchTopicName and logTopicName, types.hpp).
batch_topics="nadc/RobotStateBatch nadc/ReferenceBatch nadc/WheelTorqueBatch"
log_topics="nadc/RobotStateLog nadc/ReferenceLog nadc/WheelTorqueLog nadc/EstimatorDiagnosticsLog"
topics=$(printf '%s\n' $topics $batch_topics $log_topics)
governance_protects() { # every topic has a rule with access control on and ENCRYPT
  local t rule
  for t in $topics; do
    rule=$(awk -v t="$t" '/<topic_rule>/ {r = ""} {r = r $0 "\n"}
      /<\/topic_rule>/ && index(r, "<topic_expression>" t "</topic_expression>") {print r}' \
      "$pki/governance.xml")
    [ -n "$rule" ] || { echo "no rule for $t"; return 1; }
    for tag in enable_read_access_control enable_write_access_control enable_discovery_protection; do
      grep -q "<$tag>true</$tag>" <<<"$rule" || { echo "$t: $tag is not true"; return 1; }
    done
    for tag in metadata_protection_kind data_protection_kind; do
      grep -q "<$tag>ENCRYPT</$tag>" <<<"$rule" || { echo "$t: $tag is not ENCRYPT"; return 1; }
    done
  done
  grep -q "<allow_unauthenticated_participants>false<" "$pki/governance.xml" &&
    grep -q "<enable_join_access_control>true<" "$pki/governance.xml" &&
    grep -q "<rtps_protection_kind>ENCRYPT<" "$pki/governance.xml"
}
check "governance: every nadc topic access-controlled and encrypted, no unauthenticated join" \
  governance_protects

published_by() { # IDENTITY: the topics its grant allows it to publish
  sed -n '/<publish>/,/<\/publish>/p' "$pki/$1/permissions.xml" | sed -n 's/.*<topic>\(.*\)<\/topic>.*/\1/p'
}
names=$(cut -f1 "$pki/identities.tsv")
for name in $names; do
  dir="$pki/$name"
  check "$name: certificate verifies against the identity CA" \
    openssl verify -CAfile "$id_ca" "$dir/cert.pem"
  check "$name: certificate does not verify against the permissions CA" \
    fails openssl verify -CAfile "$perm_ca" "$dir/cert.pem"
  check "$name: permissions verify against the permissions CA" \
    verify_doc "$dir/permissions.p7s" "$perm_ca"
  check "$name: permissions do not verify against the identity CA" \
    fails verify_doc "$dir/permissions.p7s" "$id_ca"
  check "$name: the grant names the certificate's subject ($(subject "$dir/cert.pem"))" \
    grep -q -F "<subject_name>$(subject "$dir/cert.pem")</subject_name>" "$dir/permissions.xml"
  check "$name: private key is readable by its owner only" \
    test "$(stat -c %a "$dir/key.pem")" = 600
  profile=$(profile_of "$name")
  check "$name: profile uses the identity CA for authentication" \
    grep -q -F "<name>dds.sec.auth.builtin.PKI-DH.identity_ca</name><value>file://$id_ca</value>" \
    "$profile"
  check "$name: profile uses the permissions CA for access control" grep -q -F \
    "<name>dds.sec.access.builtin.Access-Permissions.permissions_ca</name><value>file://$perm_ca</value>" \
    "$profile"
  check "$name: profile uses its own certificate, key and permissions" \
    bash -c "grep -q -F 'file://$dir/cert.pem<' '$profile' && grep -q -F 'file://$dir/key.pem<' \
      '$profile' && grep -q -F 'file://$dir/permissions.p7s<' '$profile'"
  check "$name: profile enables all three plugins" bash -c "grep -q builtin.PKI-DH '$profile' &&
    grep -q builtin.Access-Permissions '$profile' && grep -q builtin.AES-GCM-GMAC '$profile'"
  if command -v xmllint >/dev/null; then
    check "$name: profile is well-formed XML" xmllint --noout "$profile"
  fi
done
profile_names() { grep -o 'profile_name="[^"]*"' "$1" | sort; }
check "localhost.xml defines profile names at all" differ "" "$(profile_names "$localhost_profile")"
check "secure profiles define the same profile names as localhost.xml" \
  test "$(profile_names "$(profile_of plant)")" = "$(profile_names "$localhost_profile")"
without_security() { # the profile minus the block make_pki.sh inserted
  awk '/<!-- DDS-Security of this participant/ {skip = 1} !skip {print} /<\/propertiesPolicy>/ {skip = 0}' "$1"
}
check "a secure profile is localhost.xml plus the security block, nothing else changed" \
  cmp <(without_security "$(profile_of plant)") "$localhost_profile"
only_controller_publishes_torque() {
  local name
  for name in $names; do
    if grep -q -E -x 'nadc/WheelTorque(Batch|Log)?' <<<"$(published_by "$name")"; then
      [ "$name" = controller ] || { echo "$name may publish nadc/WheelTorque"; return 1; }
    fi
  done
  grep -q -x 'nadc/WheelTorque' <<<"$(published_by controller)"
}
check "only the controller's grant publishes nadc/WheelTorque" only_controller_publishes_torque
check "the plant may publish only nadc/RobotState (and its batch and log) and nadc/GateStatus" \
  test "$(published_by plant | sort | tr '\n' ' ')" = \
  "nadc/GateStatus nadc/RobotState nadc/RobotStateBatch nadc/RobotStateLog "
check "the planner may publish only nadc/Reference (and its batch and log)" \
  test "$(published_by planner | sort | tr '\n' ' ')" = \
  "nadc/Reference nadc/ReferenceBatch nadc/ReferenceLog "

# A PKI where one CA would sign both must be refused by the generator itself.
same="$work/same-ca"
mkdir -p "$same/ca-private"
cp "$pki/identity_ca.pem" "$same/identity_ca.pem"
cp "$pki/identity_ca.pem" "$same/permissions_ca.pem"
cp "$pki/ca-private/identity_ca.key" "$same/ca-private/identity_ca.key"
cp "$pki/ca-private/identity_ca.key" "$same/ca-private/permissions_ca.key"
check "make_pki.sh refuses a PKI whose identity and permissions CA are one" \
  fails "$make_pki" --out "$same" --identity plant # (check shows make_pki.sh's reason)

# No private key, certificate or signed document is tracked by git.
if git -C "$NADC_SOURCE_DIR" rev-parse --git-dir >/dev/null 2>&1; then
  tracked_keys() {
    local hits
    hits=$(git -C "$NADC_SOURCE_DIR" grep -l -I -E -e '-----BEGIN ([A-Z]+ )?PRIVATE KEY-----' || true)
    hits+=$(git -C "$NADC_SOURCE_DIR" ls-files | grep -E '\.(key|pem|p7s|p12|pfx)$' || true)
    [ -z "$hits" ] || { echo "tracked: $hits"; return 1; }
  }
  check "git tracks no private key, certificate or signed document" tracked_keys
else
  echo "SKIP  git checks ($NADC_SOURCE_DIR is not a git work tree)"
fi
finish
