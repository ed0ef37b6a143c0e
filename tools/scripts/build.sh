#!/usr/bin/env bash
# Configures and builds rsc. Usage: tools/scripts/build.sh [--sanitize] [--build-dir DIR] [-j N]
#   --sanitize   AddressSanitizer + UndefinedBehaviorSanitizer build (default dir build-sanitize)
# Default build directory: build (Release, -O2).
set -euo pipefail
cd "$(dirname "$0")/../.."

sanitize=OFF
build_dir=
jobs=$(nproc)
while [ $# -gt 0 ]; do
  case "$1" in
    --sanitize) sanitize=ON ;;
    --build-dir) build_dir=$2; shift ;;
    -j) jobs=$2; shift ;;
    -h|--help) sed -n '2,4p' "$0"; exit 0 ;;
    *) echo "build.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
  shift
done
if [ -z "$build_dir" ]; then
  if [ "$sanitize" = ON ]; then build_dir=build-sanitize; else build_dir=build; fi
fi

generator=()
if command -v ninja >/dev/null 2>&1; then generator=(-G Ninja); fi
if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  cmake -S . -B "$build_dir" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DRSC_SANITIZE="$sanitize" -DRSC_WERROR=ON
fi
start=$(date +%s)
cmake --build "$build_dir" -j "$jobs"
echo "build.sh: $build_dir built in $(( $(date +%s) - start )) s"
