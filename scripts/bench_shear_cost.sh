#!/usr/bin/env bash
# Cost of procedure D (a benchmark, not a test): wall time per unit strain at N = 1372 and 4000
# for each I of the sweep, from short runs (~6e4 steps each) on kappa1 = 3.9e4 packs, one thread.
# Steps per unit strain are 1/(I dt); the paper's sqrt(kappa)/I scaling follows from dt ~ kappa^-1/2.
# Writes docs/data/shear_cost.txt. About 5 minutes (plus preparing the N = 4000 pack if absent).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh" "$here/build" >/dev/null
g="$here/build/granular/granular"
d="$here/docs/data/sweep"
mkdir -p "$d"
out="$here/docs/data/shear_cost.txt"
for N in 1372 4000; do
  p="$d/O_N${N}_k3.9e4_s1.cfg"
  [ -f "$p" ] || "$g" prepare --N "$N" --kappa 3.9e4 --seed 1 --out "$p" --json > "${p%.cfg}.json" 2>/dev/null
done
{
  echo "# granular shear, kappa1 = 3.9e4, one thread, $(nproc)-core machine; $(date -u +%F)"
  printf "%6s %9s %10s %12s %12s %14s\n" N I dt steps wall_s "s_per_strain"
  for N in 1372 4000; do
    for I in 1e-1 3.2e-2 1e-2 3.2e-3 1e-3 3.2e-4; do
      dt=$(python3 -c "import json; print(json.load(open('$d/O_N${N}_k3.9e4_s1.json'))['dt'])")
      strain=$(python3 -c "print(60000 * $I * $dt)")
      "$g" shear --from "$d/O_N${N}_k3.9e4_s1.cfg" --I "$I" --strain "$strain" --json 2>/dev/null |
        python3 -c "import json,sys; j=json.load(sys.stdin); print('%6d %9.2g %10.3g %12d %12.2f %14.1f' % (j['N'], j['I'], j['dt'], j['steps'], j['wall_s'], j['wall_s'] / j['strain_total']))"
    done
  done
} | tee "$out"
