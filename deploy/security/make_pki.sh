#!/usr/bin/env bash
# Generates the PKI of a secure nadc deployment (DDS-Security: PKI-DH, Access-Permissions,
# AES-GCM-GMAC) into a directory that is never committed:
#   identity_ca.pem      identity CA certificate   (signs the participants' certificates)
#   permissions_ca.pem   permissions CA certificate (signs governance and permissions)
#   ca-private/          both CA private keys: keep them off every machine that runs a service
#   governance.xml/.p7s  deploy/security/governance.xml, signed with the permissions CA
#   <name>/              cert.pem, key.pem, permissions.xml and permissions.p7s of one identity
#   profiles/secure-<name>.xml   the base Fast DDS profile (same participant and QoS profile
#                                names) plus the security properties of that identity
# The two CAs are separate keys and subjects on purpose: Fast DDS 2.9.1 is affected by
# CVE-2023-24010 when one CA signs both identities and permissions; the script checks it.
#
# Usage: make_pki.sh --out DIR [--identity NAME[:ROLE]]... [--base-profile FILE]
#                    [--prefix PATH] [--days N] [--owner UID:GID] [--compose]
#   --identity     an identity to issue (ROLE: plant, controller, planner, monitor, client;
#                  default ROLE = NAME). Default: plant controller planner monitor client.
#                  Several robots may each get their own, e.g. --identity plant-2:plant.
#   --base-profile profile to add security to (default deploy/profiles/localhost.xml; a
#                  container profile for compose).
#   --prefix       where DIR will be seen by the services (e.g. a container mount point);
#                  the profiles name files under it. Default: DIR itself.
#   --days         validity of the CAs and certificates (default 30).
#   --owner        give every identity's directory (its key) to this user (needs root), e.g.
#                  the user the containers run as.
#   --compose      for deploy/docker-compose.secure.yml: --base-profile
#                  deploy/profiles/compose.xml --prefix /etc/nadc/pki --owner 10001:10001
#                  (the images' user nadc).
# CAs already in DIR are reused, so identities can be added later.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
out=""
prefix=""
days=30
owner=""
base_profile="$here/../profiles/localhost.xml"
# [bytes] the max message size of a secure profile whose base profile sets one (render_profile):
# nadc's handshake datagrams are up to 6.2 kB (multihost_secure's capture)
secure_message_size=8192
identities=()

die() {
  echo "make_pki.sh: $*" >&2
  exit 1
}

while [ "$#" -gt 0 ]; do
  case "$1" in
    --out) out=${2:?--out needs a directory}; shift 2 ;;
    --identity) identities+=("${2:?--identity needs NAME[:ROLE]}"); shift 2 ;;
    --base-profile) base_profile=${2:?--base-profile needs a file}; shift 2 ;;
    --prefix) prefix=${2:?--prefix needs a path}; shift 2 ;;
    --days) days=${2:?--days needs a number}; shift 2 ;;
    --owner) owner=${2:?--owner needs UID:GID}; shift 2 ;;
    --compose)
      base_profile="$here/../profiles/compose.xml" prefix=/etc/nadc/pki owner=10001:10001
      shift ;;
    -h | --help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[ -n "$out" ] || die "--out DIR is required"
[[ "$days" =~ ^[1-9][0-9]*$ ]] || die "--days must be a positive integer, got '$days'"
[ -f "$base_profile" ] || die "base profile not found: $base_profile"
[ -z "$owner" ] || [[ "$owner" =~ ^[0-9]+:[0-9]+$ ]] || die "--owner must be UID:GID, got '$owner'"
command -v openssl >/dev/null || die "openssl is not installed"
[ "${#identities[@]}" -gt 0 ] || identities=(plant controller planner monitor client)

umask 077
mkdir -p "$out/ca-private" "$out/profiles"
out=$(cd "$out" && pwd)
prefix=${prefix:-$out}

new_key() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1" 2>/dev/null; }

# new_ca NAME SUBJECT KEY-USAGE: a self-signed ECDSA P-256 CA (Fast DDS signs and verifies
# with ECDSA-SHA256).
new_ca() {
  local name=$1 subject=$2 usage=$3
  [ -f "$out/$name.pem" ] && return 0
  new_key "$out/ca-private/$name.key"
  openssl req -x509 -new -key "$out/ca-private/$name.key" -sha256 -days "$days" \
    -subj "$subject" -addext "basicConstraints=critical,CA:TRUE" \
    -addext "keyUsage=critical,$usage" -out "$out/$name.pem"
  chmod 644 "$out/$name.pem"
}

# The DDS-Security date format of an openssl date ("Jan  2 03:04:05 2030 GMT").
dds_date() { date -u -d "$1" +%Y-%m-%dT%H:%M:%S; }

sed_escape() { printf '%s' "$1" | sed -e 's/[\\|&]/\\&/g'; }

sign_document() { # IN OUT: S/MIME clear-signed with the permissions CA
  openssl smime -sign -in "$1" -text -out "$2" -signer "$out/permissions_ca.pem" \
    -inkey "$out/ca-private/permissions_ca.key"
  chmod 644 "$2"
}

# render_profile NAME: the base profile with the security properties of identity NAME inside
# <rtps> of the "nadc_participant" profile (the only participant profile nadc uses).
render_profile() {
  local name=$1 dest="$out/profiles/secure-$1.xml" fragment
  grep -q "<propertiesPolicy>" "$base_profile" &&
    die "$base_profile already has a <propertiesPolicy>: merge by hand"
  fragment=$(sed -e "s|@IDENTITY_CA@|$(sed_escape "$prefix/identity_ca.pem")|" \
    -e "s|@IDENTITY_CERTIFICATE@|$(sed_escape "$prefix/$name/cert.pem")|" \
    -e "s|@PRIVATE_KEY@|$(sed_escape "$prefix/$name/key.pem")|" \
    -e "s|@PERMISSIONS_CA@|$(sed_escape "$prefix/permissions_ca.pem")|" \
    -e "s|@GOVERNANCE@|$(sed_escape "$prefix/governance.p7s")|" \
    -e "s|@PERMISSIONS@|$(sed_escape "$prefix/$name/permissions.p7s")|" \
    "$here/participant_security.xml.in" | sed 's/^/        /')
  # A base profile whose datagrams fit an MTU (<maxMessageSize>, compose-profile.py) gets
  # secure_message_size instead: Fast DDS 2.9.1 sizes the authentication handshake's message
  # (its certificate and signed permissions) by the participant's max message size and cannot
  # split it ("Cannot serialize ParticipantGenericMessage": no participant is authenticated).
  FRAGMENT=$fragment SIZE=$secure_message_size awk '
    /<maxMessageSize>[0-9]+<\/maxMessageSize>/ {
      sub(/<maxMessageSize>[0-9]+<\/maxMessageSize>/, "<maxMessageSize>" ENVIRON["SIZE"] "</maxMessageSize>")
    }
    /profile_name="nadc_participant"/ { in_participant = 1 }
    in_participant && !done && /<rtps>/ {
      sub(/<rtps>/, "<rtps>\n" ENVIRON["FRAGMENT"]); done = 1
    }
    { print }
    END { if (!done) exit 3 }' "$base_profile" >"$dest" ||
    die "no <rtps> in participant profile nadc_participant of $base_profile"
  chmod 644 "$dest"
}

# issue NAME ROLE: key, certificate (identity CA), signed permissions (permissions CA), profile.
issue() {
  local name=$1 role=$2 dir="$out/$1" template subject
  template="$here/permissions/$role.xml.in"
  [[ "$name" =~ ^[A-Za-z0-9_-]+$ ]] || die "bad identity name '$name'"
  [ -f "$template" ] || die "no permissions template for role '$role' ($template)"
  mkdir -p "$dir"
  new_key "$dir/key.pem"
  openssl req -new -key "$dir/key.pem" -subj "/O=nadc/OU=$role/CN=nadc-$name" -out "$dir/cert.csr"
  printf '%s\n' "basicConstraints=critical,CA:FALSE" \
    "keyUsage=critical,digitalSignature,keyAgreement" >"$dir/cert.ext"
  openssl x509 -req -in "$dir/cert.csr" -CA "$out/identity_ca.pem" \
    -CAkey "$out/ca-private/identity_ca.key" -set_serial "0x$(openssl rand -hex 12)" \
    -days "$days" -sha256 -extfile "$dir/cert.ext" -out "$dir/cert.pem" 2>/dev/null
  rm -f "$dir/cert.csr" "$dir/cert.ext"
  chmod 644 "$dir/cert.pem"
  # The grant names the certificate's subject exactly as the certificate spells it.
  subject=$(openssl x509 -in "$dir/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
  local not_before not_after
  not_before=$(dds_date "$(openssl x509 -in "$dir/cert.pem" -noout -startdate | cut -d= -f2)")
  not_after=$(dds_date "$(openssl x509 -in "$dir/cert.pem" -noout -enddate | cut -d= -f2)")
  sed -e "s|@GRANT_NAME@|nadc-$name|" -e "s|@SUBJECT_NAME@|$(sed_escape "$subject")|" \
    -e "s|@NOT_BEFORE@|$not_before|" -e "s|@NOT_AFTER@|$not_after|" "$template" \
    >"$dir/permissions.xml"
  chmod 644 "$dir/permissions.xml"
  sign_document "$dir/permissions.xml" "$dir/permissions.p7s"
  render_profile "$name"
  if [ -n "$owner" ]; then chown -R "$owner" "$dir" || die "cannot give $dir to $owner"; fi
  printf '%s\t%s\t%s\n' "$name" "$role" "$subject" >>"$out/identities.tsv"
}

new_ca identity_ca "/O=nadc/CN=nadc Identity CA" "keyCertSign,cRLSign"
# The permissions CA signs the documents itself (S/MIME), so it needs digitalSignature:
# PKCS7_verify checks the S/MIME signing purpose of the signer.
new_ca permissions_ca "/O=nadc/CN=nadc Permissions CA" "keyCertSign,cRLSign,digitalSignature"
cp "$here/governance.xml" "$out/governance.xml"
chmod 644 "$out/governance.xml"
sign_document "$out/governance.xml" "$out/governance.p7s"

for spec in "${identities[@]}"; do
  name=${spec%%:*}
  role=${spec#*:}
  issue "$name" "$role"
done

# CVE-2023-24010: the identity CA and the permissions CA must be different authorities.
pubkey() { openssl x509 -in "$1" -noout -pubkey; }
[ "$(pubkey "$out/identity_ca.pem")" != "$(pubkey "$out/permissions_ca.pem")" ] ||
  die "identity and permissions CA share a key"
[ "$(openssl x509 -in "$out/identity_ca.pem" -noout -subject)" != \
  "$(openssl x509 -in "$out/permissions_ca.pem" -noout -subject)" ] ||
  die "identity and permissions CA share a subject"
echo "make_pki.sh: PKI in $out (identities: ${identities[*]})"
