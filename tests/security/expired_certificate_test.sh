#!/usr/bin/env bash
# Certificates (and permissions) outside their validity are refused. With our genuine identity
# CA, `openssl ca` issues three certificates for the controller's subject that differ only in
# their dates: expired (2020), not yet valid (2099) and current (the positive control, same
# command). A fourth case keeps the genuine certificate but presents permissions whose grant
# validity ended in 2020 (signed by the genuine permissions CA; its control: the same grant
# with current dates). A genuine plant-identity reader accepts exactly the two controls.
source "$(dirname "$0")/../support/lib.sh"
ensure_packages openssl
enter_private_netns "$@"
setup_work
setup_pki

ca="$work/ca"
mkdir -p "$ca/newcerts"
: >"$ca/index.txt"
openssl rand -hex 8 >"$ca/serial"
cat >"$ca/openssl.cnf" <<EOF
[ ca ]
default_ca = nadc_identity
[ nadc_identity ]
database = $ca/index.txt
new_certs_dir = $ca/newcerts
serial = $ca/serial
default_md = sha256
policy = any
unique_subject = no
preserve = yes
[ any ]
organizationName = supplied
organizationalUnitName = optional
commonName = supplied
[ leaf ]
basicConstraints = critical,CA:FALSE
keyUsage = critical,digitalSignature,keyAgreement
EOF
# issue_dated NAME START END: a controller-subject certificate valid from START to END.
issue_dated() {
  local dir="$work/$1"
  mkdir -p "$dir"
  openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$dir/key.pem" 2>/dev/null
  openssl req -new -key "$dir/key.pem" -subj "/O=nadc/OU=controller/CN=nadc-controller" \
    -out "$dir/cert.csr"
  openssl ca -batch -notext -config "$ca/openssl.cnf" -extensions leaf \
    -cert "$pki/identity_ca.pem" -keyfile "$pki/ca-private/identity_ca.key" \
    -startdate "$2" -enddate "$3" -in "$dir/cert.csr" -out "$dir/cert.pem" 2>"$dir/ca.log"
  derive_profile "$(profile_of controller)" "$work/$1.xml" \
    "s|$pki/controller/cert.pem|$dir/cert.pem|" "s|$pki/controller/key.pem|$dir/key.pem|"
  echo "$1: $(openssl x509 -in "$dir/cert.pem" -noout -subject -startdate -enddate | tr '\n' ' ')"
}
issue_dated expired 20200101000000Z 20200102000000Z
issue_dated not_yet_valid 20990101000000Z 20991231000000Z
issue_dated current "$(date -u -d '-1 hour' +%Y%m%d%H%M%SZ)" "$(date -u -d '+1 day' +%Y%m%d%H%M%SZ)"

# grant_dated NAME NOT-BEFORE NOT-AFTER: the controller's grant with these dates, signed by
# the genuine permissions CA, with the genuine controller certificate.
subject=$(openssl x509 -in "$pki/controller/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
grant_dated() {
  local dir="$work/$1"
  mkdir -p "$dir"
  sed -e "s|@GRANT_NAME@|nadc-controller|" -e "s|@SUBJECT_NAME@|$subject|" \
    -e "s|@NOT_BEFORE@|$2|" -e "s|@NOT_AFTER@|$3|" \
    "$NADC_SOURCE_DIR/deploy/security/permissions/controller.xml.in" >"$dir/permissions.xml"
  openssl smime -sign -in "$dir/permissions.xml" -text -out "$dir/permissions.p7s" \
    -signer "$pki/permissions_ca.pem" -inkey "$pki/ca-private/permissions_ca.key"
  derive_profile "$(profile_of controller)" "$work/$1.xml" \
    "s|$pki/controller/permissions.p7s|$dir/permissions.p7s|"
}
grant_dated expired_grant 2020-01-01T00:00:00 2020-01-02T00:00:00
grant_dated current_grant "$(date -u -d '-1 hour' +%Y-%m-%dT%H:%M:%S)" \
  "$(date -u -d '+1 day' +%Y-%m-%dT%H:%M:%S)"

w=$negative_wait_s
start_probe peer_torque_reader match --profile "$(profile_of plant)" --subscribe \
  --topic nadc/WheelTorque --full-duration --max-matched 2 --duration-s $((w + 4))
sleep 1
start_probe current match --profile "$work/current.xml" --publish --topic nadc/WheelTorque \
  --duration-s "$w"
start_probe current_grant match --profile "$work/current_grant.xml" --publish \
  --topic nadc/WheelTorque --duration-s "$w"
verify_cert() { openssl verify -CAfile "$pki/identity_ca.pem" "$work/$1/cert.pem"; }
expect_probe expired 3 "expired certificate (2020-01-01..02, genuine CA): participant refused" match \
  --profile "$work/expired.xml" --publish --topic nadc/WheelTorque --duration-s 1
check_log expired "Function validate_local_identity" "... by PKI-DH's local identity validation"
verify_says() { # NAME TEXT: openssl's verdict on that certificate contains TEXT
  openssl verify -CAfile "$pki/identity_ca.pem" "$work/$1/cert.pem" >"$work/logs/verify_$1.log" 2>&1
  grep -q "$2" "$work/logs/verify_$1.log"
}
check "cause: openssl also rejects it, as expired" verify_says expired "certificate has expired"
expect_probe not_yet_valid 3 "certificate valid only from 2099 (genuine CA): participant refused" match \
  --profile "$work/not_yet_valid.xml" --publish --topic nadc/WheelTorque --duration-s 1
check_log not_yet_valid "Function validate_local_identity" "... by PKI-DH's local identity validation"
check "cause: openssl also rejects it, as not yet valid" \
  verify_says not_yet_valid "certificate is not yet valid"
expect_probe expired_grant 3 "permissions whose grant expired in 2020: participant refused" match \
  --profile "$work/expired_grant.xml" --publish --topic nadc/WheelTorque --duration-s 1
check "... by access control, not authentication (the certificate is the genuine one)" \
  fails grep -q validate_local_identity "$work/logs/expired_grant.log"
finish_probe current 0 "control: the same openssl ca command with current dates is accepted"
check "control: openssl accepts the current certificate" verify_cert current
finish_probe current_grant 0 "control: the same grant with current dates is accepted"
finish_probe peer_torque_reader 0 "the plant's WheelTorque reader matched the current certificates"
finish
