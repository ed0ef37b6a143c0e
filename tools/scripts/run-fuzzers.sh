#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz, clang, build-fuzz/) and runs each
# for a bounded time; a crashing input is kept under
# tests/data/fuzz-regressions/<target>/ (test_fuzz_regressions replays them in
# the normal build) and makes the script fail.
#   tools/scripts/run-fuzzers.sh [--time S] [--long] [--only TARGET] [--unit-timeout S] [-j N]
#   --time S          seconds per target (default 60); --long: 3600
#   --only T          one target (fuzz_scene, fuzz_urdf, fuzz_mesh, fuzz_cache, fuzz_plan)
#   --unit-timeout S  one input taking longer is a failure (default 10; raise it when the
#                     machine is shared, e.g. several targets at once under nice)
# Prints executions per second per target. Each target's corpus grows in
# build-fuzz/fuzz-corpus/<target>/corpus (seeds: .../seeds, from tests/data).
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$(pwd)

seconds=60
unit_timeout=10
only=
jobs=$(nproc)
while [ $# -gt 0 ]; do
  case "$1" in
    --time) seconds=$2; shift ;;
    --long) seconds=3600 ;;
    --only) only=$2; shift ;;
    --unit-timeout) unit_timeout=$2; shift ;;
    -j) jobs=$2; shift ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "run-fuzzers.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
  shift
done
case "$seconds" in ''|*[!0-9]*) echo "run-fuzzers.sh: --time needs whole seconds, got '$seconds'" >&2; exit 2 ;; esac
case "$unit_timeout" in ''|*[!0-9]*) echo "run-fuzzers.sh: --unit-timeout needs whole seconds, got '$unit_timeout'" >&2; exit 2 ;; esac

build=build-fuzz
start=$(date +%s)
if [ ! -f "$build/CMakeCache.txt" ]; then
  generator=()
  if command -v ninja >/dev/null 2>&1; then generator=(-G Ninja); fi
  CC=clang CXX=clang++ cmake -S . -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
    -DRSC_FUZZ=ON -DRSC_BUILD_TESTS=OFF -DRSC_BUILD_BENCHMARKS=OFF >/dev/null
else
  cmake "$build" >/dev/null  # re-copies the seed corpora
fi
cmake --build "$build" -j "$jobs" --target fuzzers
echo "run-fuzzers.sh: $build built in $(( $(date +%s) - start )) s"

targets=(fuzz_scene fuzz_urdf fuzz_mesh fuzz_cache fuzz_plan)
[ -n "$only" ] && targets=("$only")
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
status=0
summary=()
for t in "${targets[@]}"; do
  exe=$build/tests/fuzz/$t
  [ -x "$exe" ] || { echo "run-fuzzers.sh: no target $t" >&2; exit 2; }
  base=$build/fuzz-corpus/$t
  mkdir -p "$base/corpus" "$base/seeds" "$base/artifacts"
  case "$t" in  # the targets whose seeds tests/data has no file of write them
    fuzz_cache|fuzz_plan) RSC_FUZZ_WRITE_SEED=$base/seeds/generated "$exe" >/dev/null 2>&1 ;;
  esac
  work=$(mktemp -d)
  log=$base/last-run.log
  set +e
  RSC_FUZZ_WORK=$work "$exe" "$base/corpus" "$base/seeds" -max_total_time="$seconds" -timeout="$unit_timeout" \
    -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 -artifact_prefix="$base/artifacts/" >"$log" 2>&1
  rc=$?
  set -e
  rm -rf "$work"
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  secs=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  line="$t: ${runs:-?} executions in ${seconds} s, ${secs:-?} exec/s"
  if [ $rc -ne 0 ]; then
    status=1
    mkdir -p "tests/data/fuzz-regressions/$t"
    for f in "$base"/artifacts/*; do
      [ -f "$f" ] || continue
      cp "$f" "tests/data/fuzz-regressions/$t/$(basename "$f")"
      echo "run-fuzzers.sh: $t: kept $(basename "$f") in tests/data/fuzz-regressions/$t/" >&2
      rm -f "$f"
    done
    line="$line: FAILED (exit $rc, see $log)"
    grep -m 5 -E "ERROR|SUMMARY|terminate|what\(\)" "$log" >&2 || true
  fi
  echo "$line"
  summary+=("$line")
done
echo "run-fuzzers.sh: done in $(( $(date +%s) - start )) s"
printf '  %s\n' "${summary[@]}"
exit $status
