#!/usr/bin/env bash
# Documented validation of the inertial sigma_22 law (not CI): procedure D at N = 1372 for kappa1 =
# 3.9e4 and kappa2 = 8.4e3, two packs each (procedure O, seeds 1 and 2), ζ = 0.98:
#   stage 1  I = 3.2e-2 with c_W = 0.003, 0.01, 0.03, 0.1 (the barostat mass over 1.5 decades)
#            and the first-order law for comparison;
#   stage 2  I = 0.1, 0.32, 0.56 at the default law;
#   stage 3  I = 3.2e-3;   stage 4  the zeta study at I = 0.1 and 0.32 (kappa2);
#   stage 5  I = 3.2e-4 (slow: about 20 min per kappa2 run, 45 min per kappa1 run on one core);
#   stage 6  the zeta study at I = 1e-3 (kappa2, about 4 min per run);
#   stage 7  I = 3.2e-5 at kappa1, strain 2 (Table III's slowest N = 1372 row at the paper's kappa:
#            about 2.6 h per run on one core; checkpointed every strain 0.01).
# Resumable: a run whose JSON exists is skipped (delete it to redo); the slow stages resume from
# their checkpoints. Packs are kept (docs/data/cell/). STAGES="1 2" limits the stages, SEEDS="2" the
# packs (default "1 2", e.g. to run the two packs of a slow stage side by side). Costs: docs/validation.md.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
g="${GRANULAR:-$here/build/granular/granular}"
d="$here/docs/data/cell"
stages="${STAGES:-1 2 3 4 5 6 7}"
seeds="${SEEDS:-1 2}"
mkdir -p "$d"
pack() {  # kappa seed
  local f="$d/O_N1372_k$1_s$2.cfg"
  [ -s "$f" ] || "$g" prepare --N 1372 --kappa "$1" --seed "$2" --out "$f" --json > "$d/O_N1372_k$1_s$2.json" 2>/dev/null
  echo "$f"
}
run() {  # tag pack args...
  local tag="$1" p="$2"; shift 2
  [ -s "$d/$tag.json" ] && return 0
  echo "[validate_cell] $tag: granular shear --from $(basename "$p") $*" >&2
  "$g" shear --from "$p" "$@" --allow-control-failure --json > "$d/$tag.tmp" 2> "$d/$tag.log" && mv "$d/$tag.tmp" "$d/$tag.json"
}
slow() {  # tag pack I strain checkpoint-every: checkpointed, so an interrupted run resumes where it stopped
  local tag="$1" p="$2" I="$3" strain="$4" every="$5"
  local ck="$d/ck_${tag#D_}.cfg"
  [ -s "$d/$tag.json" ] && return 0
  if [ -s "$ck" ]; then
    echo "[validate_cell] $tag: resuming $(basename "$ck")" >&2
    "$g" shear --resume "$ck" --I "$I" --strain "$strain" --checkpoint-every "$every" --allow-control-failure --json \
      > "$d/$tag.tmp" 2>> "$d/$tag.log" && mv "$d/$tag.tmp" "$d/$tag.json"
  else
    run "$tag" "$p" --I "$I" --strain "$strain" --checkpoint "$ck" --checkpoint-every "$every"
  fi
}
for k in 8.4e3 3.9e4; do for s in $seeds; do pack "$k" "$s" > /dev/null; done; done
for st in $stages; do
  for k in 8.4e3 3.9e4; do for s in $seeds; do
    p="$d/O_N1372_k${k}_s${s}.cfg"
    case $st in
      1) for m in 0.003 0.01 0.03 0.1; do run "D_k${k}_s${s}_I0.032_m$m" "$p" --I 0.032 --strain 5 --cell-mass "$m"; done
         run "D_k${k}_s${s}_I0.032_first-order" "$p" --I 0.032 --strain 5 --cell-law first-order ;;
      2) for I in 0.1 0.32 0.56; do run "D_k${k}_s${s}_I${I}" "$p" --I "$I" --strain 5; done ;;
      3) run "D_k${k}_s${s}_I0.0032" "$p" --I 0.0032 --strain 3 ;;
      4) if [ "$k" = 8.4e3 ]; then for z in 0.55 0.25 0.05; do for I in 0.1 0.32; do
           run "D_k${k}_s${s}_I${I}_zeta$z" "$p" --I "$I" --strain 5 --set-zeta "$z"; done; done; fi ;;
      5) slow "D_k${k}_s${s}_I0.00032" "$p" 0.00032 2 0.05 ;;
      6) if [ "$k" = 8.4e3 ]; then for z in 0.98 0.55 0.25 0.05; do
           run "D_k${k}_s${s}_I0.001_zeta$z" "$p" --I 0.001 --strain 2 --set-zeta "$z"; done; fi ;;
      7) if [ "$k" = 3.9e4 ]; then slow "D_k${k}_s${s}_I3.2e-05" "$p" 3.2e-05 2 0.01; fi ;;
    esac
  done; done
done
echo "[validate_cell] done; summary: scripts/cell_summary.py $d" >&2
