#!/usr/bin/env bash
# Reproduces BENCHMARKS.md: builds rsc (Release), then runs
#   1. rsc-bench on the four shipped scenes, fast vs paper-faithful mode, in one run;
#   2. rsc-bench with each improvement switched off in turn (ablations), in one run;
#   3. the scaling study: rsc-make-clutter scenes (m = 4..64, k = 1..8), fast mode;
#   4. the scenes with several goals (planar_swap, panda_rearrange), rsc-buffers vs rsc;
#   5. the micro-benchmarks (Google Benchmark, rsc-benchmarks);
# and writes BENCHMARKS.md from their Markdown outputs (the scaling plot goes to
# tests/benchmarks/scaling.svg). Every run's JSON (every trial) stays in OUT.
#   tools/scripts/run-benchmarks.sh [--trials N] [--ablation-trials N] [--scaling-trials N]
#                           [--jobs J] [--out DIR] [--output FILE] [--assemble-only]
# Defaults: 100, 30 and 10 trials, J = number of cores, OUT = build/bench-run,
# FILE = BENCHMARKS.md. Takes about 15 minutes on 2 cores with the defaults.
# --assemble-only writes FILE again from the outputs of an earlier run in OUT.
set -euo pipefail
cd "$(dirname "$0")/../.."

trials=100
ablation_trials=30
scaling_trials=10
jobs=$(nproc)
out=build/bench-run
output=BENCHMARKS.md
assemble_only=0
while [ $# -gt 0 ]; do
  case "$1" in
    --trials) trials=$2; shift ;;
    --ablation-trials) ablation_trials=$2; shift ;;
    --scaling-trials) scaling_trials=$2; shift ;;
    --jobs) jobs=$2; shift ;;
    --out) out=$2; shift ;;
    --output) output=$2; shift ;;
    --assemble-only) assemble_only=1 ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) echo "run-benchmarks.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
  shift
done

bench=build/tools/rsc-bench
scenes=(scenes/planar_cubicle scenes/tools scenes/workshop scenes/panda_table)
# Several goals, an object moved twice in every solution: the default planner
# against monotone RSC (which proves them impossible).
goal_scenes=(scenes/planar_swap scenes/panda_rearrange)
plot=tests/benchmarks/scaling.svg
start=$(date +%s)
mkdir -p "$out"
status=0

# The five runs; their outputs stay in OUT.
run_all() {
  bash tools/scripts/build.sh --build-dir build >/dev/null

  # rsc-bench writes its outputs even when a plan fails validation (exit 1):
  # the run goes on, and this script exits 1 at the end.
  echo "== 1/5 shipped scenes, fast vs paper ($trials trials)" >&2
  "$bench" "${scenes[@]}" --trials "$trials" --jobs "$jobs" --mode fast,paper --out "$out/main" || status=1

  echo "== 2/5 ablations ($ablation_trials trials)" >&2
  "$bench" "${scenes[@]}" --trials "$ablation_trials" --jobs "$jobs" --mode ablations \
    --out "$out/ablations" || status=1

  echo "== 3/5 scaling study ($scaling_trials trials)" >&2
  rm -rf "$out/clutter-scenes"
  build/tools/rsc-make-clutter "$out/clutter-scenes" --m 4,8,16,32,64 --k 1,2,4,8 -q
  "$bench" "$out"/clutter-scenes/clutter_* --trials "$scaling_trials" --jobs "$jobs" --mode fast \
    --out "$out/scaling" --plot "$plot" || status=1

  echo "== 4/5 several goals ($trials trials)" >&2
  "$bench" "${goal_scenes[@]}" --trials "$trials" --jobs "$jobs" --mode fast,planner:rsc \
    --out "$out/goals" || status=1

  echo "== 5/5 micro-benchmarks" >&2
  build/tests/benchmarks/rsc-benchmarks --benchmark_min_time=0.2 > "$out/micro.txt" 2>/dev/null
  echo $(( ($(date +%s) - start) / 60 )) > "$out/minutes.txt"
  git rev-parse --short HEAD > "$out/commit.txt" 2>/dev/null || echo unknown > "$out/commit.txt"
}

[ "$assemble_only" = 1 ] || run_all

# Each run's Markdown without its title, its headings one level down.
section() {
  sed -e '/^# rsc-bench results$/d' -e 's/^##/###/' \
      -e "s|([^()]*$(basename "$plot"))|($plot)|g" "$1"
}
# Sections measured by hand (a Slurm cluster) follow this marker in the
# existing file and are kept as they are.
marker='<!-- measured by hand below: kept by tools/scripts/run-benchmarks.sh -->'
kept=$(mktemp)
if [ -f "$output" ]; then awk -v m="$marker" '$0 == m { keep = 1 } keep' "$output" > "$kept"; fi
tmp=$(mktemp "${output}.XXXXXX")
{
  echo "# rsc benchmarks"
  echo
  echo "Measured on $(nproc) cores ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'))," \
       "$(free -g | awk '/Mem:/ {print $2}') GiB, $(. /etc/os-release && echo "$PRETTY_NAME"), commit" \
       "$(cat "$out/commit.txt"), $(date -u -r "$out/minutes.txt" +%Y-%m-%d)." \
       "All of it took $(cat "$out/minutes.txt") min."
  echo
  echo "Reproduce with one command: \`bash tools/scripts/run-benchmarks.sh\` (defaults: $trials trials per scene and" \
       "mode for fast vs paper, $ablation_trials for the ablations, $scaling_trials for the scaling study)." \
       "Trials use seeds 1..N; every solved plan is replayed by rsc-validate."
  echo
  echo "Contents: 1. fast vs paper-faithful mode on the shipped scenes (the paper's Tables I and II);" \
       "2. what each improvement buys (ablations); 3. scaling with clutter; 4. several goals and" \
       "objects moved twice; 5. micro-benchmarks; then what was measured by hand (6. sweeps on a" \
       "Slurm cluster)."
  echo
  echo "## 1. Shipped scenes: fast vs paper-faithful mode"
  echo
  section "$out/main/bench.md"
  echo
  echo "## 2. Ablations: each improvement switched off in turn"
  echo
  section "$out/ablations/bench.md"
  echo
  echo "## 3. Scaling with clutter"
  echo
  section "$out/scaling/bench.md"
  echo
  echo "## 4. Several goals, objects moved twice: rsc-buffers (fast) vs monotone rsc"
  echo
  section "$out/goals/bench.md"
  echo
  echo "## 5. Micro-benchmarks (Google Benchmark)"
  echo
  echo '```'
  cat "$out/micro.txt"
  echo '```'
  if [ -s "$kept" ]; then echo; cat "$kept"; fi
} > "$tmp"
rm -f "$kept"
mv "$tmp" "$output"
echo "run-benchmarks.sh: wrote $output in $(( ($(date +%s) - start) / 60 )) min" >&2
exit $status
