#!/usr/bin/env bash
# The whole test suite, from a fresh clone: installs dependencies, checks the
# C++ formatting (tools/scripts/check-format.sh), builds the Release
# configuration (warnings are errors) and runs every CTest test, the Slurm ones (label
# slurm) on a one-node Slurm that tools/scripts/slurm-local.sh starts and stops (needs
# root), then each fuzz target for 60 s (tools/scripts/run-fuzzers.sh). With
# --sanitize it then does the same for the AddressSanitizer +
# UndefinedBehaviorSanitizer configuration (build-sanitize/, without the Slurm
# tests and the fuzzers); --only-sanitize runs just that one.
#   tools/scripts/run-tests.sh [--sanitize] [--only-sanitize]
set -euo pipefail
cd "$(dirname "$0")/../.."

release=1
sanitize=0
for a in "$@"; do
  case "$a" in
    --sanitize) sanitize=1 ;;
    --no-sanitize) sanitize=0 ;;
    --only-sanitize) release=0; sanitize=1 ;;
    -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
    *) echo "run-tests.sh: unknown argument '$a'" >&2; exit 2 ;;
  esac
done

bash tools/scripts/install-deps.sh
jobs=$(nproc)
status=0
# A format difference fails the run; the build and the tests still run.
bash tools/scripts/check-format.sh || status=1
if [ "$release" = 1 ]; then
  bash tools/scripts/build.sh --build-dir build
  ctest --test-dir build --output-on-failure -j "$jobs" -LE slurm || status=1
  # rsc-bench --slurm against a real one-node Slurm (munged, slurmctld,
  # slurmd), started for these tests and stopped after them.
  bash tools/scripts/slurm-local.sh run -- ctest --test-dir build --output-on-failure -L slurm || status=1
  # The libFuzzer targets (clang, build-fuzz/), 60 s each; a crash fails the run
  # and is kept under tests/data/fuzz-regressions/.
  bash tools/scripts/run-fuzzers.sh --time 60 || status=1
fi
if [ "$sanitize" = 1 ]; then
  bash tools/scripts/build.sh --sanitize --build-dir build-sanitize
  # Leak checking stays on; halt on the first UBSan report.
  ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0} \
  UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
    ctest --test-dir build-sanitize --output-on-failure -j "$jobs" -LE slurm || status=1
fi
exit $status
