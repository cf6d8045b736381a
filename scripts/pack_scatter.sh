#!/bin/bash
# Test protocols run over independent packs (not CI): the data of docs/validation.md (the sigma_22
# law, 6) and the between-pack scales of two test_shear cases (N = 500, kappa2, procedure O per seed).
#   scripts/pack_scatter.sh fixed-volume [SEEDS...]  (default 1-12, ~10 s of one core per seed): the
#       case "fixed-volume and sigma_22-controlled shear agree at the same Phi": A, the sigma_22 law at
#       I = 0.1 over a strain of 5; B, fixed volume from A's end at A's mean Phi (--fixed-volume --phi).
#       Writes docs/data/fixed_volume/{A,B}_s<seed>.json.
#   scripts/pack_scatter.sh mass [SEEDS...]          (default 1-10, ~15 s per seed): the case "inertial
#       sigma_22 law at I = 0.32 ... barostat mass changes 4x": strain 15 at c_W = 0.005 and 0.02 from
#       each pack. Writes docs/data/mass_scatter/D_s<seed>_m<c_W>.json.
# Packs in a temporary folder. GRANULAR overrides the binary (default build/granular/granular).
set -euo pipefail
cd "$(dirname "$0")/.."
g="${GRANULAR:-build/granular/granular}"
what="${1:-}"; shift || true
case "$what" in
  fixed-volume) out=docs/data/fixed_volume; default=(1 2 3 4 5 6 7 8 9 10 11 12) ;;
  mass) out=docs/data/mass_scatter; default=(1 2 3 4 5 6 7 8 9 10) ;;
  *) echo "usage: scripts/pack_scatter.sh fixed-volume|mass [SEEDS...]" >&2; exit 2 ;;
esac
seeds=("$@")
[ ${#seeds[@]} -gt 0 ] || seeds=("${default[@]}")
mkdir -p "$out"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
py="$(scripts/find_python.sh)"
for s in "${seeds[@]}"; do
  "$g" prepare --N 500 --seed "$s" --out "$work/O_s$s.cfg" > /dev/null
  if [ "$what" = fixed-volume ]; then
    "$g" shear --from "$work/O_s$s.cfg" --I 0.1 --strain 5 --out "$work/A_s$s.cfg" --json > "$work/A_s$s.json"
    phi="$("$py" -c 'import json,sys; print(repr(json.load(open(sys.argv[1]))["phi"]))' "$work/A_s$s.json")"
    "$g" shear --from "$work/A_s$s.cfg" --I 0.1 --strain 5 --fixed-volume --phi "$phi" --json > "$work/B_s$s.json"
    mv "$work/A_s$s.json" "$work/B_s$s.json" "$out/"
  else
    for m in 0.005 0.02; do
      "$g" shear --from "$work/O_s$s.cfg" --I 0.32 --strain 15 --cell-mass "$m" --json > "$work/D_s${s}_m$m.json"
      mv "$work/D_s${s}_m$m.json" "$out/"
    done
  fi
  echo "[pack_scatter] $what: seed $s done"
done
