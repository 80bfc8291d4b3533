#!/usr/bin/env bash
# The packages of a package list (scripts/packages.txt, deploy/docker/runtime-packages.txt):
# one name a line, `#` comments, `[section]` headers.
#
#   scripts/packages.sh FILE [SECTION...]             print the packages (every section if none)
#   scripts/packages.sh --install FILE [SECTION...]   install the missing ones with apt-get
#
# --install prints "installing: NAME…" before it runs apt-get (as root, else with sudo), and
# nothing when every package is there (then it needs no network).
set -euo pipefail

install=false
if [ "${1:-}" = --install ]; then
  install=true
  shift
fi
if [ $# -lt 1 ]; then
  sed -n '2,9p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2
  exit 2
fi
file=$1
shift
[ -r "$file" ] || { echo "packages.sh: cannot read $file" >&2; exit 1; }

# The names of the sections asked for (all when none), in file order.
packages=()
mapfile -t packages < <(awk -v wanted=" $* " '
  { sub(/#.*/, "") }
  /^[[:space:]]*\[[^]]+\]/ { match($0, /\[[^]]+\]/); section = substr($0, RSTART + 1, RLENGTH - 2); next }
  NF == 0 { next }
  wanted == "  " || index(wanted, " " section " ") { print $1 }' "$file")
for section in "$@"; do
  grep -Eq "^[[:space:]]*\[$section\]" "$file" || { echo "packages.sh: $file has no [$section]" >&2; exit 1; }
done

if ! $install; then
  printf '%s\n' "${packages[@]}"
  exit 0
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -gt 0 ] || exit 0
echo "installing: ${missing[*]}"
sudo=""
[ "$(id -u)" -eq 0 ] || sudo=sudo
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
