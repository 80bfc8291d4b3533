#!/usr/bin/env bash
# GIVEN deploy/profiles/multihost/ and its generator
# WHEN  the generator checks the templates and renders each role
# THEN  the templates are current with localhost.xml (fails while stale: run
#       deploy/profiles/multihost/multihost-profile.py), every rendered profile keeps every QoS
#       profile name of localhost.xml, names no loopback and no multicast address, and bad
#       input is refused with a message that names it.
set -euo pipefail
: "${NADC_SOURCE_DIR:?NADC_SOURCE_DIR must name the source tree}"
gen="$NADC_SOURCE_DIR/deploy/profiles/multihost/multihost-profile.py"
localhost="$NADC_SOURCE_DIR/deploy/profiles/localhost.xml"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
pass() { echo "PASS  $1"; }
failed() { echo "FAIL  $1"; failures=$((failures + 1)); }

if python3 "$gen" --check; then pass "templates current with localhost.xml"; else failed "templates stale"; fi

names() { grep -o 'profile_name="[^"]*"' "$1" | grep -v 'nadc_participant\|nadc_discovery_server' | sort; }
render() { python3 "$gen" render "$@"; }
render unicast-peer --host 10.1.0.1 --peers 10.1.0.1,10.1.0.2 --out "$work/unicast-peer.xml"
render ds-client --host 10.1.0.1 --primary 10.1.0.2 --backup 10.1.0.3 --out "$work/ds-client.xml"
render ds-primary --host 10.1.0.2 --out "$work/ds-primary.xml"
render ds-backup --host 10.1.0.3 --port 11900 --out "$work/ds-backup.xml"
for f in "$work"/*.xml; do
  r=$(basename "$f" .xml)
  if [ "$(names "$f")" = "$(names "$localhost")" ] && [ -n "$(names "$f")" ]; then
    pass "$r keeps the $(names "$f" | wc -l) QoS profiles of localhost.xml"
  else
    failed "$r: QoS profile names differ from localhost.xml"
  fi
  if grep -q -E '127\.0\.0\.1|239\.255|Multicast|multicast' <(sed '/<!--/,/-->/d' "$f"); then
    failed "$r names loopback or multicast"
  else
    pass "$r: no loopback, no multicast locator"
  fi
done
grep -q '<address>10.1.0.2</address><port>11811</port>' "$work/ds-client.xml" &&
  grep -q '<address>10.1.0.3</address><port>11811</port>' "$work/ds-client.xml" &&
  pass "ds-client lists both servers" || failed "ds-client does not list both servers"
grep -q '<port>11900</port>' "$work/ds-backup.xml" && pass "--port reaches the server's locator" ||
  failed "--port not in ds-backup"

refused() { # WHAT EXPECTED-TEXT ARGS...: render fails, naming the problem
  local what=$1 want=$2 out
  shift 2
  if out=$(render "$@" --out "$work/bad.xml" 2>&1); then
    failed "$what accepted"
  elif grep -q -- "$want" <<<"$out"; then pass "$what refused: $out"; else failed "$what: '$out'"; fi
}
refused "a malformed address" "'10.1.0' is not an IPv4 address" unicast-peer --host 10.1.0 --peers 10.1.0.1
refused "a multicast peer" "239.255.0.1 is not a host's unicast address" unicast-peer --host 10.1.0.1 --peers 10.1.0.1,239.255.0.1
refused "peers without this host" "must list this host's own address" unicast-peer --host 10.1.0.1 --peers 10.1.0.2
refused "a client without its backup" "needs --primary ADDR and --backup ADDR" ds-client --host 10.1.0.1 --primary 10.1.0.2
refused "a port out of range" "expected 1024..65535" ds-primary --host 10.1.0.2 --port 80
echo "profiles_test: $failures failed"
[ "$failures" -eq 0 ]
