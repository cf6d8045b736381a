#!/usr/bin/env bash
# Install the Debian 12 packages Frictionless needs (only the missing ones; lammps for the side-by-side
# checks, so that no test is skipped on a fresh machine), then configure and build.
# Usage: [SETUP_TARGETS="t1 t2"] scripts/setup.sh [build-dir] [extra cmake args...]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"; shift || true
pkgs=(build-essential cmake libeigen3-dev libsundials-dev catch2 libcli11-dev nlohmann-json3-dev
      libtoml11-dev python3-matplotlib python3-numpy lammps)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "[setup] installing Debian packages: ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then sudo=sudo; else sudo=; fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
fi
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
# SETUP_TARGETS (e.g. "slider granular"): build only those (run.sh needs no test binaries)
targets=()
for t in ${SETUP_TARGETS:-}; do targets+=(--target "$t"); done
cmake --build "$build" -j"$(nproc)" "${targets[@]}"
