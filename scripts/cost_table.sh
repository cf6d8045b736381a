#!/usr/bin/env bash
# The cost table the campaigns plan from (not a test; run on an otherwise idle machine): for every
# I of Table III (3.2e-5 ... 3.2e-2), N = 1372 and 4000, kappa1 = 3.9e4 and kappa2 = 8.4e3 (each at
# its default dt, 1/40 of the contact period), 1 and 2 threads, the measured time per particle-step
# of the sheared state at that I (list builds depend on I dt) and from it the wall time per unit
# strain, 1 / (I dt) steps. Writes docs/data/cost_table.csv, or OUT (e.g. OUT=docs/data/cost_table_NAME.csv
# for another machine: the campaign plans from the table whose header names its CPU). About 3 minutes.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh" "$here/build" >/dev/null
g="$here/build/granular/granular"
py="$("$here/scripts/find_python.sh")"
out="${OUT:-$here/docs/data/cost_table.csv}"
steps="${STEPS:-3000}"
declare -A file=([1372]="$here/scripts/peer/packing_N1372.data" [4000]="$here/scripts/peer/sheared_N4000_I0.03.data")
{
  echo "# granular cost table, $(date -u +%F), $(git -C "$here" describe --always --dirty), $(nproc) cores: $(lscpu | grep 'Model name' | sed 's/.*: *//'), $steps steps per point"
  echo "I,N,kappa,threads,dt,ns_per_particle_step,list_builds_per_1000_steps,wall_s_per_unit_strain,wall_h_per_unit_strain"
  for N in 1372 4000; do
    for kappa in 3.9e4 8.4e3; do
      for I in 3.2e-5 3.2e-4 3.2e-3 3.2e-2; do
        for t in 1 2; do
          "$g" bench --from "${file[$N]}" --kappa "$kappa" --I "$I" --dt 0 --steps "$steps" --threads "$t" --json |
            "$py" -c "
import json, sys
d = json.load(sys.stdin)
ns, I, dt, N = d['ns_per_particle_step'], d['I'], d['dt'], d['N']
w = N * ns * 1e-9 / (I * dt)
print('%g,%d,%g,%d,%.4g,%.1f,%.2f,%.4g,%.3g' % (I, N, d['kappa'], d['threads'], dt, ns, 1000.0 * d['neighbor_builds'] / d['steps'], w, w / 3600))"
        done
      done
    done
  done
} | tee "$out"
