#!/usr/bin/env bash
# Fails when a tracked C++ file differs from its clang-format (.clang-format at
# the root; Debian 12's clang-format 14) and names the files; --fix formats
# them in place instead. tools/scripts/run-tests.sh runs the check first.
#   tools/scripts/check-format.sh [--fix]
set -euo pipefail
cd "$(dirname "$0")/../.."
fix=0
case "${1:-}" in
  --fix) fix=1 ;;
  "") ;;
  -h|--help) sed -n '2,5p' "$0"; exit 0 ;;
  *) echo "check-format.sh: unknown argument '$1'" >&2; exit 2 ;;
esac
command -v clang-format >/dev/null ||
  { echo "check-format.sh: clang-format not found (tools/scripts/install-deps.sh installs it)" >&2; exit 2; }
mapfile -t files < <(git ls-files -- '*.cpp' '*.h')
if [ "$fix" = 1 ]; then
  clang-format -i "${files[@]}"
  echo "check-format.sh: formatted ${#files[@]} files"
  exit 0
fi
# One clang-format run; its diagnostics name each file that differs.
mapfile -t bad < <(clang-format --dry-run --Werror "${files[@]}" 2>&1 |
                   sed -n 's/^\([^:]*\):[0-9]*:[0-9]*: error: .*/\1/p' | sort -u)
if [ ${#bad[@]} -gt 0 ]; then
  echo "check-format.sh: ${#bad[@]} of ${#files[@]} files differ from clang-format" \
       "(tools/scripts/check-format.sh --fix formats them):" >&2
  printf '  %s\n' "${bad[@]}" >&2
  exit 1
fi
echo "check-format.sh: ${#files[@]} files formatted"
