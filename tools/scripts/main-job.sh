#!/usr/bin/env bash
# The main job: preprocess a shipped scene, plan it, replay the plan with the
# independent validator, and write the plan's HTML replay and key frames.
# Usage: tools/scripts/main-job.sh [SCENE] [--seed S]
# Expects a build in build/ (tools/scripts/build.sh).
set -euo pipefail
cd "$(dirname "$0")/../.."
scene=scenes/planar_cubicle
seed=1
while [ $# -gt 0 ]; do
  case "$1" in
    --seed) seed=$2; shift ;;
    -h|--help) sed -n '2,5p' "$0"; exit 0 ;;
    *) scene=$1 ;;
  esac
  shift
done
bin=build
out=out/$(basename "$scene")
mkdir -p "$out"
echo "== rsc-preprocess $scene"
"$bin/preprocess/rsc-preprocess" "$scene" --report "$out/preprocess.json" --quiet
echo "   cache: $scene/.rsc-cache/artifacts.rsccache, report: $out/preprocess.json"
echo "== rsc-plan $scene --seed $seed"
"$bin/planner/rsc-plan" "$scene" --seed "$seed" -o "$out/plan.json"
echo "== rsc-validate $scene $out/plan.json"
"$bin/tools/rsc-validate" "$scene" "$out/plan.json"
echo "== rsc-view $scene $out/plan.json"
"$bin/tools/rsc-view" "$scene" "$out/plan.json" -o "$out/plan.html" --frames "$out/frames"
echo "   replay: $out/plan.html (open it in any browser; it needs no network)"
echo "   key frames: $out/frames/step_NN_{start,end}.png"
