#!/usr/bin/env bash
# From a fresh clone: installs dependencies, builds rsc and runs the main job
# (the deepest stage that exists) on a shipped scene, printing a short result.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash tools/scripts/install-deps.sh
bash tools/scripts/build.sh
bash tools/scripts/main-job.sh "$@"
if [ -f build/python/rsc/__init__.py ]; then
  echo "Python: export PYTHONPATH=$PWD/build/python, then python3 -c 'import rsc' (see README, Python)"
fi
