#!/bin/bash
# The barostat mass at I = 0.32 over independent packs: the data of docs/validation.md (the sigma_22
# law, 6) and of the between-pack scale of the test_shear case "inertial sigma_22 law at I = 0.32,
# N = 500: ... stay put when the barostat mass changes 4x" (same protocol: N = 500, kappa2, strain 15,
# c_W = 0.005 and 0.02 from the same pack).
#   scripts/mass_scatter.sh [SEEDS...]      (default seeds 1-10; ~15 s of one core per seed)
# Writes docs/data/mass_scatter/D_s<seed>_m<c_W>.json; packs in a temporary folder. GRANULAR overrides
# the binary (default build/granular/granular).
set -euo pipefail
cd "$(dirname "$0")/.."
g="${GRANULAR:-build/granular/granular}"
out=docs/data/mass_scatter
mkdir -p "$out"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
seeds=("$@")
[ ${#seeds[@]} -gt 0 ] || seeds=(1 2 3 4 5 6 7 8 9 10)
for s in "${seeds[@]}"; do
  "$g" prepare --N 500 --seed "$s" --out "$work/O_s$s.cfg" > /dev/null
  for m in 0.005 0.02; do
    "$g" shear --from "$work/O_s$s.cfg" --I 0.32 --strain 15 --cell-mass "$m" --json > "$work/D_s${s}_m$m.json"
    mv "$work/D_s${s}_m$m.json" "$out/"
  done
  echo "[mass_scatter] seed $s done"
done
