#!/usr/bin/env bash
# Documented validation of procedure D over I (not CI): one N = 1372, kappa1 = 3.9e4 pack
# (procedure O, seed 1), sheared at I = 3.2e-4 ... 0.1 in parallel (`granular sweep`), with the
# fits of Eqs. 6 and 11 on I <= 0.01, profiles, p(f) and bond order; then the size series at
# I = 3.2e-3 (N = 256, 500; 1372 is in the sweep) for Figs. 6 and 8.
# Results in docs/data/sweep/. About 45 minutes on 2 cores (the I = 3.2e-4 run dominates).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh" "$here/build" >/dev/null
g="$here/build/granular/granular"
d="${OUT:-$here/docs/data/sweep}"
mkdir -p "$d"
pack="$d/O_N1372_k3.9e4_s1.cfg"
[ -f "$pack" ] || "$g" prepare --N 1372 --kappa 3.9e4 --seed 1 --out "$pack" --json > "${pack%.cfg}.json" 2>/dev/null
# most expensive first, so that the two workers finish together
"$g" sweep --from "$pack" --I 3.2e-4,1e-3,3.2e-3,1e-2,3.2e-2,1e-1 --strain 2,2.5,3,4,5,5 --jobs 2 \
  --profiles 20 --force-distribution 30 --bond-order --series-dir "$d" --out "$d/sweep_N1372_k3.9e4.csv" \
  --json > "$d/sweep_N1372_k3.9e4.json" 2> "$d/sweep_N1372_k3.9e4.log"
# size series at I = 3.2e-3 (kappa1, seed 1) for Figs. 6 and 8; 1372 is in the sweep. (At I = 3.2e-2
# the N = 256 and 500 runs are sigma22-control failures: docs/validation.md; their files
# size_N*_I0.032.* come from an earlier version of this script.)
for N in 256 500; do
  p="$d/O_N${N}_k3.9e4_s1.cfg"
  [ -f "$p" ] || "$g" prepare --N "$N" --kappa 3.9e4 --seed 1 --out "$p" --json > "${p%.cfg}.json" 2>/dev/null &
done
wait
for N in 256 500; do
  "$g" shear --from "$d/O_N${N}_k3.9e4_s1.cfg" --I 3.2e-3 --strain 3 --json > "$d/size_N${N}_I0.0032.json" \
    2> "$d/size_N${N}_I0.0032.log" &
done
wait
/usr/bin/env python3 - "$d" <<'PY' | tee "$d/summary.txt"
import json, sys, os
d = sys.argv[1]
j = json.load(open(os.path.join(d, "sweep_N1372_k3.9e4.json")))
print("%9s %8s %8s %7s %9s %9s %7s %7s %9s %8s %8s" % ("I", "mu*", "err", "dmu/mu", "Phi", "err", "dPhi/P", "z",
      "de_norm", "F12", "wall_s"))
for r in j["runs"]:
    print("%9.2g %8.4f %8.4f %7.3f %9.5f %9.5f %7.4f %7.3f %9.3g %8.4f %8.0f" % (r["I"], r["mu"], r["mu_err"],
          r["mu_rel_fluct"], r["phi"], r["phi_err"], r["phi_rel_fluct"], r["z"], r["delta_e_norm"], r["F12"], r["wall_s"]))
print("fits (I <= 0.01):", json.dumps(j["fits"]))
for N in (256, 500):
    r = json.load(open(os.path.join(d, "size_N%d_I0.0032.json" % N)))
    print("N = %d, I = 3.2e-3: mu* = %.4f +- %.4f, dmu/mu = %.3f, mu_top1 = %.4f, Phi = %.5f +- %.5f, dPhi/Phi = %.4f, wall %.0f s"
          % (N, r["mu"], r["mu_err"], r["mu_rel_fluct"], r["mu_top1"], r["phi"], r["phi_err"], r["phi_rel_fluct"], r["wall_s"]))
PY
