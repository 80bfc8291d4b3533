# shellcheck shell=bash
# The entry of every compose test script (sourced, with the script's arguments): the usage, the
# environment of ctest when run by hand (NADC_BIN_DIR from BIN_DIR, NADC_SOURCE_DIR from this
# file's place), the harness tests/support/lib.sh.
#   source "$(dirname "${BASH_SOURCE[0]}")/compose_entry.sh" "$@"
if [ $# -ne 1 ]; then
  echo "usage: $0 BIN_DIR" >&2
  exit 2
fi
export NADC_BIN_DIR=${NADC_BIN_DIR:-$1}
export NADC_SOURCE_DIR=${NADC_SOURCE_DIR:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}
# shellcheck source=tests/support/lib.sh
source "$NADC_SOURCE_DIR/tests/support/lib.sh"
