#!/bin/bash
# Fixed-volume against sigma_22-controlled shear at the same Phi, over independent packs: the data of
# docs/validation.md (the sigma_22 law, 6) and of the error model of the test_shear case "fixed-volume
# and sigma_22-controlled shear agree at the same Phi" (same protocol: N = 500, kappa2, I = 0.1,
# strain 5; the fixed-volume run starts from the controlled run's end at its mean Phi).
#   scripts/fixed_volume_scatter.sh [SEEDS...]      (default seeds 1-12; ~10 s of one core per seed)
# Writes docs/data/fixed_volume/{A,B}_s<seed>.json (A controlled, B fixed volume); packs in a temporary
# folder. GRANULAR overrides the binary (default build/granular/granular).
set -euo pipefail
cd "$(dirname "$0")/.."
g="${GRANULAR:-build/granular/granular}"
out=docs/data/fixed_volume
mkdir -p "$out"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
seeds=("$@")
[ ${#seeds[@]} -gt 0 ] || seeds=(1 2 3 4 5 6 7 8 9 10 11 12)
py="$(scripts/find_python.sh)"
for s in "${seeds[@]}"; do
  "$g" prepare --N 500 --seed "$s" --out "$work/O_s$s.cfg" > /dev/null
  "$g" shear --from "$work/O_s$s.cfg" --I 0.1 --strain 5 --out "$work/A_s$s.cfg" --json > "$work/A_s$s.json"
  phi="$("$py" -c 'import json,sys; print(repr(json.load(open(sys.argv[1]))["phi"]))' "$work/A_s$s.json")"
  "$g" shear --from "$work/A_s$s.cfg" --I 0.1 --strain 5 --fixed-volume --phi "$phi" --json > "$work/B_s$s.json"
  mv "$work/A_s$s.json" "$work/B_s$s.json" "$out/"
  echo "[fixed_volume_scatter] seed $s: Phi $phi"
done
