#!/usr/bin/env bash
# Procedure O with the inertial cell law (not CI): does it prepare packs as fast as the first-order
# law, to the same equilibrium criteria and the same Phi_iso (paper Sec. III.C, N = 4000:
# 0.6382 +/- 0.0011 at kappa2, 0.6369 +/- 0.0009 at kappa1)? Runs one at a time (JOBS=2: two),
# summaries in docs/data/validation/inertial/ (a run whose JSON exists is skipped), table in
# docs/data/validation/inertial/procedure_o.txt. The first-order results: docs/data/validation/.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
g="${GRANULAR:-$here/build/granular/granular}"
d="$here/docs/data/validation/inertial"
mkdir -p "$d"
jobs=("$@")
[ ${#jobs[@]} -gt 0 ] || jobs=(1372:8.4e3:1 1372:8.4e3:2 1372:8.4e3:3 4000:8.4e3:1 4000:8.4e3:2 4000:3.9e4:1)
for j in "${jobs[@]}"; do
  IFS=: read -r N k s <<< "$j"
  tag="O_N${N}_k${k}_s${s}"
  [ -s "$d/$tag.json" ] && continue
  echo "[validate_o_cell_law] $tag: granular prepare --N $N --kappa $k --seed $s --cell-law inertial" >&2
  "$g" prepare --N "$N" --kappa "$k" --seed "$s" --cell-law inertial --json > "$d/$tag.tmp" 2> "$d/$tag.log" \
    && mv "$d/$tag.tmp" "$d/$tag.json"
done
python3 - "$d" <<'PY'
import glob, json, os, sys
d = sys.argv[1]
with open(os.path.join(d, "procedure_o.txt"), "w") as out:
    out.write("# inertial cell law (c_W = 0.01, zeta_c = 0.05): N kappa seed equilibrium phi z_backbone rattler_fraction steps wall_s\n")
    for f in sorted(glob.glob(os.path.join(d, "O_*.json"))):
        j = json.load(open(f))
        out.write(f"{j['N']} {j['kappa']:g} {j['seed']} {j['equilibrium']} {j['phi']:.5f} {j['z_backbone']:.4f} "
                  f"{j['rattler_fraction']:.4f} {j['steps']} {j['wall_s']:.0f}\n")
print(open(os.path.join(d, "procedure_o.txt")).read())
PY
