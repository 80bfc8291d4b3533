# Shared by the dds integration tests (sourced). Expects BIN (build/bin) and runs inside a
# private network namespace (tests/support/netns_run.sh). Gives every test its own DDS
# domain id derived from its PID, a scratch directory and a `fail` helper.
set -eu
BIN=${1:-${BIN:-}}
[ -n "$BIN" ] || { echo "usage: $0 BIN_DIR" >&2; exit 2; }
DOMAIN=$(( $$ % 200 + 20 ))
WORK=$(mktemp -d /tmp/nadc_dds_test.XXXXXX)
cleanup() { rm -rf "$WORK"; }
[ "${KEEP:-0}" = 1 ] || trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
ok() { echo "ok: $*"; }
# Only loopback may exist here: refuse to start DDS anywhere else.
if ip -o link show | grep -qv ' lo:'; then
  if [ "${NADC_ALLOW_EXTRA_LINKS:-0}" != 1 ]; then fail "not in a loopback-only namespace"; fi
fi
# A numeric column of a trace CSV, by name.
column() {  # FILE NAME
  python3 - "$1" "$2" <<'PY'
import csv, sys
with open(sys.argv[1]) as f:
    for row in csv.DictReader(f):
        print(row[sys.argv[2]])
PY
}
