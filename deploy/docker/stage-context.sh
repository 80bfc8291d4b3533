#!/usr/bin/env bash
# Prepares the docker build context of the nadc images from a host build (Debian 12):
# the executables (stripped), the Fast DDS profiles, the Dockerfile and the runtime package
# list. Fails, naming the library and its package, if a binary links (directly) a library of
# a package that runtime-packages.txt does not list (the image would not run).
#
# Usage: deploy/docker/stage-context.sh [BIN_DIR] [CONTEXT_DIR]
#   BIN_DIR      the build's bin folder            (default: build/bin)
#   CONTEXT_DIR  where to write the build context  (default: build/docker-context,
#                the default context of deploy/docker-compose.yml)
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../.." && pwd)
bin_dir=${1:-$repo/build/bin}
context=${2:-$repo/build/docker-context}
executables=(nadc-plant nadc-controller nadc-planner nadc-monitor nadc)
packages_file=$here/runtime-packages.txt

fail() {
  echo "stage-context: $*" >&2
  exit 1
}

for exe in "${executables[@]}"; do
  [ -x "$bin_dir/$exe" ] || fail "$bin_dir/$exe is missing (build it first: cmake --build build)"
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
  echo "stage-context: no dpkg or objdump here; not checking the runtime libraries" >&2
fi
if [ ${#problems[@]} -gt 0 ]; then
  printf 'stage-context: %s\n' "${problems[@]}" >&2
  exit 1
fi

rm -rf "$context"
mkdir -p "$context/bin" "$context/profiles"
for exe in "${executables[@]}"; do
  cp "$bin_dir/$exe" "$context/bin/$exe"
  if command -v strip >/dev/null; then strip --strip-unneeded "$context/bin/$exe"; fi
done
cp "$repo"/deploy/profiles/*.xml "$context/profiles/"
cp "$here/Dockerfile" "$packages_file" "$context/"
echo "stage-context: $context ready ($(du -sh "$context" | cut -f1))"
