#!/usr/bin/env bash
# Copies the nadc executables of a Debian 12 build, stripped, into OUT_DIR/bin: the builder
# stage of deploy/docker/Dockerfile runs it on its build, and the runtime stages copy OUT_DIR/bin.
# Fails, naming the library and its package, if an executable links (directly) a library of a
# package that runtime-packages.txt does not list (the runtime image would not run it).
#
# Usage: deploy/docker/stage-executables.sh BIN_DIR OUT_DIR
#   BIN_DIR  the build's bin folder (nadc-plant, nadc-controller, nadc-planner, nadc-monitor, nadc)
#   OUT_DIR  where to write bin/ (replaced)
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
if [ $# -ne 2 ]; then
  sed -n '7,9p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2
  exit 2
fi
bin_dir=$1
out=$2
executables=(nadc-plant nadc-controller nadc-planner nadc-monitor nadc)
packages_file=$here/runtime-packages.txt

fail() {
  echo "stage-executables: $*" >&2
  exit 1
}

for exe in "${executables[@]}"; do
  [ -x "$bin_dir/$exe" ] || fail "$bin_dir/$exe is missing (build it first)"
done

# The libraries a binary links directly (its DT_NEEDED entries), as "NAME PATH" with the
# path the dynamic loader resolves: their packages pull in the rest as dependencies.
direct_libraries() {
  local exe=$1 needed
  needed=$(objdump -p "$exe" | awk '$1 == "NEEDED" {print $2}')
  ldd "$exe" | awk -v needed="$needed" '
    BEGIN { n = split(needed, list, "\n"); for (i = 1; i <= n; i++) want[list[i]] = 1 }
    $1 in want { print $1, ($2 == "=>" ? $3 : "") }'
}

mapfile -t listed < <(grep -v '^[[:space:]]*#' "$packages_file" | grep -v '^[[:space:]]*$')
problems=()
if command -v dpkg >/dev/null && command -v objdump >/dev/null; then
  declare -A user_of=()  # dpkg path -> "exe (soname)"
  for exe in "${executables[@]}"; do
    while read -r name path; do
      if [ -z "$path" ] || [ "$path" = "not" ]; then
        problems+=("$exe needs $name, which is not found on this host")
        continue
      fi
      user_of[$path]="$exe ($name)"
    done < <(direct_libraries "$bin_dir/$exe")
  done
  # usrmerge: the loader may say /lib/… where dpkg knows /usr/lib/… (or the other way round):
  # one dpkg query for both spellings of every library ("package:arch: path" per owned path).
  other_spelling() { case "$1" in /usr/*) echo "${1#/usr}" ;; *) echo "/usr$1" ;; esac; }
  queries=()
  for path in "${!user_of[@]}"; do queries+=("$path" "$(other_spelling "$path")"); done
  declare -A owner=()
  while IFS= read -r line; do
    pkg=${line%%: *}
    owner[${line#*: }]=${pkg%%:*}
  done < <(dpkg -S "${queries[@]}" 2>/dev/null || true)
  for path in "${!user_of[@]}"; do
    pkg=${owner[$path]:-${owner[$(other_spelling "$path")]:-}}
    if [ -z "$pkg" ]; then
      problems+=("${user_of[$path]} links $path, which no Debian package owns (a local build?)")
    elif ! printf '%s\n' "${listed[@]}" | grep -qx "$pkg"; then
      problems+=("${user_of[$path]} links $path of package $pkg, which $packages_file does not list")
    fi
  done
else
  echo "stage-executables: no dpkg or objdump here; not checking the runtime libraries" >&2
fi
if [ ${#problems[@]} -gt 0 ]; then
  printf 'stage-executables: %s\n' "${problems[@]}" >&2
  exit 1
fi

rm -rf "${out:?}/bin"
mkdir -p "$out/bin"
for exe in "${executables[@]}"; do
  cp "$bin_dir/$exe" "$out/bin/$exe"
  if command -v strip >/dev/null; then strip --strip-unneeded "$out/bin/$exe"; fi
done
echo "stage-executables: $out/bin ready ($(du -sh "$out/bin" | cut -f1))"
