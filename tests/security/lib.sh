# Shared by the security test scripts (sourced, not run). Every DDS process of a test runs
# inside a private network namespace: a script calls enter_private_netns "$@" first, which
# re-executes it under tests/support/netns_run.sh (after installing openssl if it is missing:
# apt-get needs the host network, DDS never gets it).
# Environment (set by tests/security/CMakeLists.txt): NADC_BIN_DIR, NADC_SOURCE_DIR.
set -euo pipefail

: "${NADC_BIN_DIR:?NADC_BIN_DIR must name the bin directory of the build}"
: "${NADC_SOURCE_DIR:?NADC_SOURCE_DIR must name the source tree}"
probe="$NADC_BIN_DIR/security_probe"
netns_run="$NADC_SOURCE_DIR/tests/support/netns_run.sh"
make_pki="$NADC_SOURCE_DIR/deploy/security/make_pki.sh"
localhost_profile="$NADC_SOURCE_DIR/deploy/profiles/localhost.xml"
# How long a probe waits before a missing match counts as a refusal [s]. Authentication and
# matching on loopback take well under a second; the positive controls bound it from above.
negative_wait_s=${NADC_SECURITY_WAIT_S:-6}

failures=0
checks=0
children=()
work=""

ensure_openssl() {
  command -v openssl >/dev/null && return 0
  echo "installing openssl (missing)"
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo=sudo
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends openssl
}

# enter_private_netns "$@": continue this script inside a private network namespace, and a
# private mount namespace with its own /dev/shm: Fast DDS's shared-memory transport is not
# bound to a network namespace, and netns_run.sh removes every Fast DDS file newer than its
# start, so tests running at the same time would otherwise delete each other's segments
# (participants still match over UDP, but no sample arrives). The private tmpfs disappears
# with the test.
enter_private_netns() {
  if [ -z "${NADC_SECURITY_IN_NETNS:-}" ]; then
    ensure_openssl
    export NADC_SECURITY_IN_NETNS=1
    exec unshare -m sh -c 'mount --make-rprivate / &&
      mount -t tmpfs -o size=256m,mode=1777 nadc-security-shm /dev/shm && exec "$@"' \
      enter_private_netns "$netns_run" bash "$0" "$@"
  fi
  # Refuse to start a participant if anything but loopback is up here.
  local others
  others=$(ip -o link show | awk -F': ' '{print $2}' | sed 's/@.*//' | grep -v '^lo$' || true)
  if [ -n "$others" ]; then
    echo "FATAL: not in a private network namespace (interfaces: $others)" >&2
    exit 1
  fi
}

cleanup() {
  local pid
  for pid in "${children[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${children[@]}"; do wait "$pid" 2>/dev/null || true; done
  # NADC_SECURITY_KEEP=1 keeps the work dir (PKI, profiles, logs) for a post-mortem.
  if [ -n "$work" ]; then
    if [ -n "${NADC_SECURITY_KEEP:-}" ]; then echo "kept $work"; else rm -rf "$work"; fi
  fi
}

# setup_work: a private temp dir (removed on exit), a domain id from the PID, the genuine PKI.
setup_work() {
  work=$(mktemp -d /tmp/nadc_security.XXXXXX)
  trap cleanup EXIT
  mkdir -p "$work/logs"
  domain=$((($$ % 200) + 20))
  pki="$work/pki"
  "$make_pki" --out "$pki" >"$work/logs/make_pki.log"
  echo "domain $domain, PKI in $pki"
}

profile_of() { echo "$pki/profiles/secure-$1.xml"; }

# derive_profile SRC DEST SED-EXPR...: a copy of a profile with paths rewritten.
derive_profile() {
  local src=$1 dest=$2
  shift 2
  local args=()
  for e in "$@"; do args+=(-e "$e"); done
  sed "${args[@]}" "$src" >"$dest"
  cmp -s "$src" "$dest" && { echo "derive_profile: nothing rewritten in $dest" >&2; exit 1; }
  return 0
}

verdict() { # EXPECTED-CODE ACTUAL-CODE DESCRIPTION LOG
  checks=$((checks + 1))
  local line
  line=$(grep '^security_probe:' "$4" | tail -1 || true)
  if [ "$2" -eq "$1" ]; then
    echo "PASS  $3"
  else
    echo "FAIL  $3: expected exit $1, got $2"
    failures=$((failures + 1))
    sed 's/^/      | /' "$4" | tail -20
  fi
  echo "      ${line:-no report line (exit $2)}"
}

# run_probe NAME EXPECTED DESCRIPTION PROBE-ARGS...: one probe in the foreground.
run_probe() {
  local name=$1 expected=$2 what=$3 code=0
  shift 3
  timeout --kill-after=5 90 "$probe" --domain "$domain" "$@" >"$work/logs/$name.log" 2>&1 ||
    code=$?
  verdict "$expected" "$code" "$what" "$work/logs/$name.log"
}

# start_probe NAME PROBE-ARGS...: one probe in the background; finish_probe checks it.
declare -A probe_pid
start_probe() {
  local name=$1
  shift
  timeout --kill-after=5 90 "$probe" --domain "$domain" "$@" >"$work/logs/$name.log" 2>&1 &
  probe_pid[$name]=$!
  children+=($!)
}
finish_probe() { # NAME EXPECTED DESCRIPTION
  local code=0
  wait "${probe_pid[$1]}" || code=$?
  verdict "$2" "$code" "$3" "$work/logs/$1.log"
}

# probe_field NAME FIELD: a count from the report line of probe NAME (e.g. unauthorized).
probe_field() { sed -n "s/^security_probe:.* $2=\([0-9]*\) .*/\1/p" "$work/logs/$1.log" | tail -1; }

# check DESCRIPTION COMMAND...: one check that COMMAND succeeds (its output shown on failure).
check() {
  local what=$1
  shift
  checks=$((checks + 1))
  if "$@" >"$work/logs/check.log" 2>&1; then
    echo "PASS  $what"
  else
    echo "FAIL  $what"
    sed 's/^/      | /' "$work/logs/check.log" | tail -10
    failures=$((failures + 1))
  fi
}
fails() { ! "$@"; }

# start_service NAME EXECUTABLE PROFILE ARGS...: one nadc service in the background (logs in
# $work/logs/NAME.log), on this test's domain, bounded by `timeout`.
declare -A service_pid
start_service() {
  local name=$1 exe=$2 profile=$3
  shift 3
  timeout --kill-after=5 200 "$NADC_BIN_DIR/$exe" --profile "$profile" --domain "$domain" "$@" \
    >"$work/logs/$name.log" 2>&1 &
  service_pid[$name]=$!
  children+=($!)
}

# wait_for_log NAME PATTERN SECONDS: true once PATTERN shows up in the log of NAME.
wait_for_log() {
  local deadline=$((SECONDS + $3))
  while [ "$SECONDS" -lt "$deadline" ]; do
    grep -q -E "$2" "$work/logs/$1.log" 2>/dev/null && return 0
    sleep 0.2
  done
  return 1
}

# stop_service NAME: SIGTERM, then the service must exit 0.
stop_service() {
  local code=0
  kill -TERM "${service_pid[$1]}" 2>/dev/null || true
  wait "${service_pid[$1]}" || code=$?
  checks=$((checks + 1))
  if [ "$code" -eq 0 ]; then
    echo "PASS  $1 stopped cleanly on SIGTERM (exit 0)"
  else
    echo "FAIL  $1 exited $code"
    sed 's/^/      | /' "$work/logs/$1.log" | tail -15
    failures=$((failures + 1))
  fi
}

# check_log NAME PATTERN DESCRIPTION: a log line (service or probe) proves an observation.
check_log() {
  checks=$((checks + 1))
  local plain # without the colour codes of Fast DDS's console log
  plain=$(sed 's/\x1b\[[0-9;]*m//g' "$work/logs/$1.log")
  if grep -q -E "$2" <<<"$plain"; then
    echo "PASS  $3"
    echo "      $(grep -E -m1 "$2" <<<"$plain" | cut -c1-220)"
  else
    echo "FAIL  $3: /$2/ not in $1.log"
    sed 's/^/      | /' "$work/logs/$1.log" | tail -15
    failures=$((failures + 1))
  fi
}

finish() {
  echo "$checks checks, $failures failed"
  [ "$failures" -eq 0 ]
}
