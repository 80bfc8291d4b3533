#!/usr/bin/env bash
# Prepares the docker build context of the nadc images from a host build (Debian 12):
# the executables (stripped), the Fast DDS profiles, the Dockerfile and the runtime package
# list. Fails, naming the library and its package, if a binary links a library of a package
# that runtime-packages.txt does not list (the image would not run).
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

# Which package owns a library path (usrmerge: /lib/... is /usr/lib/... in dpkg's database).
owner_of() {
  local path=$1 out
  for candidate in "$path" "/usr$path" "$(readlink -f "$path")"; do
    if out=$(dpkg -S "$candidate" 2>/dev/null); then
      echo "${out%%:*}"
      return 0
    fi
  done
  return 1
}

mapfile -t listed < <(grep -v '^[[:space:]]*#' "$packages_file" | grep -v '^[[:space:]]*$')
problems=()
if command -v dpkg >/dev/null; then
  for exe in "${executables[@]}"; do
    while read -r line; do
      case "$line" in
        *"not found"*) problems+=("$exe: ${line%%=>*}not found on this host") ;;
        *"=> /"*)
          lib=$(awk '{print $3}' <<<"$line")
          if ! pkg=$(owner_of "$lib"); then
            problems+=("$exe links $lib, which no Debian package owns (a locally built library?)")
          elif ! printf '%s\n' "${listed[@]}" | grep -qx "$pkg"; then
            problems+=("$exe links $lib of package $pkg, which $packages_file does not list")
          fi
          ;;
      esac
    done < <(ldd "$bin_dir/$exe")
  done
else
  echo "stage-context: no dpkg here; not checking the runtime libraries" >&2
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
