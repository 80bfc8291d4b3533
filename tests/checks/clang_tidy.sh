#!/usr/bin/env bash
# Runs clang-tidy with the repository's .clang-tidy over every core/ source file, using the
# compile_commands.json of a configured build folder (every preset writes one), and fails on
# any finding (WarningsAsErrors). A few minutes on 2 cores (Eigen is heavy to parse), so it is
# not a ctest; CONTRIBUTING.md "Formatting, clang-tidy, duplicates".
# Usage: tests/checks/clang_tidy.sh [BUILD_DIR, default build] [-jN, default nproc]
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="$(cd "${1:-$root/build}" && pwd)"
jobs="${2:--j$(nproc)}"
jobs="${jobs#-j}"
if [ ! -f "$build/compile_commands.json" ]; then
  echo "clang_tidy: no $build/compile_commands.json (configure the build first)" >&2
  exit 2
fi
command -v clang-tidy >/dev/null || { echo "clang_tidy: clang-tidy not installed (apt-get install clang-tidy)" >&2; exit 2; }
cd "$root"
mapfile -t sources < <(ls core/*/src/*.cpp)
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
# One clang-tidy per file, $jobs at a time; a file's findings are printed as it finishes.
printf '%s\n' "${sources[@]}" |
  xargs -P "$jobs" -I{} sh -c 'clang-tidy -p "$1" --quiet "$2" >"$3.$(echo "$2" | tr / _)" 2>&1 || echo "$2" >>"$3"' \
    _ "$build" {} "$log"
failed=0
for f in "${sources[@]}"; do
  out="$log.$(echo "$f" | tr / _)"
  if grep -q "warning:\|error:" "$out"; then grep "warning:\|error:" "$out"; fi
  rm -f "$out"
done
if [ -s "$log" ]; then
  failed=$(wc -l <"$log")
  echo "clang_tidy: findings in $failed of ${#sources[@]} core/ files"
  exit 1
fi
echo "clang_tidy: ${#sources[@]} core/ files clean"
