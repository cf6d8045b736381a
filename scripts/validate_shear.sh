#!/usr/bin/env bash
# Documented validation of procedure D (not CI): N = 1372 packs (procedure O), steady shear at
# I = 3.2e-2 and 3.2e-3 (paper Table III), and the kappa-independence check at I = 3.2e-2.
# Results (JSON summaries, time series) in docs/data/shear/. About 20 minutes on 2 cores.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh" "$here/build" >/dev/null
g="$here/build/granular/granular"
d="$here/docs/data/shear"
mkdir -p "$d"
tmp="$(mktemp -d)"
shear() {  # pack I strain tag
  "$g" shear --from "$1" --I "$2" --strain "$3" --series "$d/$4.csv" --json > "$d/$4.json" 2> "$d/$4.log"
}
(
  "$g" prepare --N 1372 --kappa 8.4e3 --seed 1 --out "$tmp/k2.cfg" --json > "$d/O_N1372_k8.4e3_s1.json" 2>/dev/null
  shear "$tmp/k2.cfg" 0.032 10 D_N1372_k8.4e3_I0.032
  shear "$tmp/k2.cfg" 0.0032 4 D_N1372_k8.4e3_I0.0032
) &
(
  "$g" prepare --N 1372 --kappa 3.9e4 --seed 1 --out "$tmp/k1.cfg" --json > "$d/O_N1372_k3.9e4_s1.json" 2>/dev/null
  shear "$tmp/k1.cfg" 0.032 10 D_N1372_k3.9e4_I0.032
) &
wait
rm -rf "$tmp"
for f in "$d"/D_*.json; do
  python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(sys.argv[1].split('/')[-1], 'I=%g kappa=%g mu=%.4f+-%.4f (rel fluct %.3f, top1 %.4f) phi=%.5f+-%.5f (rel %.4f, top1 %.5f) z=%.3f transient=%.2f wall=%.0f s' % (d['I'], d['kappa'], d['mu'], d['mu_err'], d['mu_rel_fluct'], d['mu_top1'], d['phi'], d['phi_err'], d['phi_rel_fluct'], d['phi_top1'], d['z'], d['strain_transient'], d['wall_s']))" "$f"
done | tee "$d/summary.txt"
