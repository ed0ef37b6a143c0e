#!/usr/bin/env bash
# Installs every Debian 12 package rsc needs to build, test and benchmark,
# and the viewer's npm packages (three.js, esbuild) into tools/view/viewer/node_modules
# from tools/view/viewer/package-lock.json.
# Non-interactive and idempotent: packages already present are left alone.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)

packages=(
  build-essential cmake ninja-build pkg-config git ccache
  libcgal-dev libgmp-dev libmpfr-dev
  libembree-dev
  libeigen3-dev
  libqhull-dev
  libassimp-dev
  libfcl-dev libccd-dev
  libompl-dev libboost-filesystem-dev libboost-serialization-dev libboost-system-dev
  liburdfdom-dev liburdfdom-headers-dev
  libtinyxml2-dev
  libyaml-cpp-dev
  nlohmann-json3-dev
  libcli11-dev
  libgtest-dev libgmock-dev
  libbenchmark-dev
  libtbb-dev
  libxxhash-dev
  libpng-dev
  clang libclang-rt-14-dev clang-format
  chromium
  slurm-wlm munge
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib
)
# Node.js and npm install the viewer's three.js; a machine that already has
# them (from any source) keeps its own.
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  packages+=(nodejs npm)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
else
  if [ "$(id -u)" -ne 0 ]; then
    SUDO=sudo
  else
    SUDO=
  fi

  echo "install-deps: installing ${#missing[@]} package(s): ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  echo "install-deps: done"
fi

# The viewer's npm packages, exactly as locked. The stamp (a copy of the lock
# file) makes a second run a no-op.
viewer=$root/tools/view/viewer
stamp=$viewer/node_modules/.rsc-installed-lock.json
if [ -f "$stamp" ] && cmp -s "$viewer/package-lock.json" "$stamp"; then
  echo "install-deps: viewer npm packages already installed (tools/view/viewer/node_modules)"
else
  echo "install-deps: npm ci in tools/view/viewer (three.js, esbuild; pinned by package-lock.json)"
  (cd "$viewer" && npm ci --no-audit --no-fund --include=dev --loglevel=error)
  cp "$viewer/package-lock.json" "$stamp"
fi
