#!/usr/bin/env bash
# Documented validation of procedure O (not CI): isotropic packings at N = 1372 and 4000, several
# seeds, kappa = 8.4e3 and 3.9e4, two runs at a time. JSON summaries in docs/data/validation/,
# table in docs/data/validation/procedure_o.txt (paper Sec. III.C: Phi_iso = 0.6382 +/- 0.0011
# (kappa2 = 8.4e3), 0.6369 +/- 0.0009 (kappa1 = 3.9e4) at N = 4000; rattlers < 1.5 %).
# Usage: scripts/validate_granular.sh [jobs...]  (default: the full set, ~30-60 min on 2 cores)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh" "$here/build" >/dev/null
g="$here/build/granular/granular"
d="$here/docs/data/validation"
mkdir -p "$d"
jobs=("$@")
if [ ${#jobs[@]} -eq 0 ]; then
  jobs=(1372:8.4e3:1 1372:8.4e3:2 1372:8.4e3:3 4000:8.4e3:1 4000:8.4e3:2 1372:3.9e4:1 4000:3.9e4:1 4000:3.9e4:2)
fi
run() {
  IFS=: read -r N k s <<< "$1"
  local tag="O_N${N}_k${k}_s${s}"
  "$g" prepare --N "$N" --kappa "$k" --seed "$s" --out "$d/$tag.cfg" --json > "$d/$tag.json" 2> "$d/$tag.log" || true
  rm -f "$d/$tag.cfg"   # configurations are large; the summary is what is recorded
}
for j in "${jobs[@]}"; do
  run "$j" &
  while [ "$(jobs -rp | wc -l)" -ge 2 ]; do sleep 5; done
done
wait
python3 - "$d" <<'PY'
import json, glob, os, sys, statistics as st
d = sys.argv[1]
rows = []
for f in sorted(glob.glob(os.path.join(d, "O_*.json"))):
    try:
        j = json.load(open(f))
    except Exception:
        continue
    rows.append(j)
with open(os.path.join(d, "procedure_o.txt"), "w") as out:
    out.write("# N kappa seed equilibrium phi z z_backbone rattler_fraction max_force KE/N steps wall_s\n")
    for j in rows:
        out.write(f"{j['N']} {j['kappa']:g} {j['seed']} {j['equilibrium']} {j['phi']:.5f} {j['z']:.4f} {j['z_backbone']:.4f} "
                  f"{j['rattler_fraction']:.4f} {j['max_force_residual']:.2e} {j['kinetic_energy_per_grain']:.2e} {j['steps']} {j['wall_s']:.0f}\n")
    groups = {}
    for j in rows:
        groups.setdefault((j['N'], j['kappa']), []).append(j)
    out.write("# per (N, kappa): mean phi +- standard error over seeds, mean z_backbone, mean rattler fraction\n")
    for (N, k), js in sorted(groups.items()):
        ph = [j['phi'] for j in js]
        se = st.stdev(ph) / len(ph) ** 0.5 if len(ph) > 1 else float('nan')
        out.write(f"N={N} kappa={k:g} samples={len(js)} phi={st.mean(ph):.5f} +- {se:.5f} z_backbone={st.mean(j['z_backbone'] for j in js):.3f} "
                  f"rattlers={st.mean(j['rattler_fraction'] for j in js):.4f}\n")
print(open(os.path.join(d, "procedure_o.txt")).read())
PY
