#!/usr/bin/env bash
# granular engine benchmark (not a test): particle-steps per second of the shear step (I = 0.03,
# sigma_22 controlled, dt = 1e-3) for N = 500 ... 32000 on 1 and 2 threads, and the side-by-side
# comparison with LAMMPS (Debian's lammps, peer deck shared/peers/lammps) on the sheared N = 4000
# state, interleaved A B A B. Writes docs/data/granular_bench.txt. About 3 minutes.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
peers="$(cd "$here/../shared/peers/lammps" && pwd)"
"$here/scripts/setup.sh" "$here/build" >/dev/null
g="$here/build/granular/granular"
out="$here/docs/data/granular_bench.txt"
tmp="$(mktemp -d)"
sheared="$peers/shear/sheared_N4000_I0.03_A.data"
"$g" prepare --N 500 --seed 1 --out "$tmp/p500.cfg" >/dev/null 2>&1
{
  echo "# granular bench, $(date -u +%F), $(nproc) cores: $(lscpu | grep 'Model name' | sed 's/.*: *//')"
  echo "# N threads steps ns_per_particle_step particle_steps_per_s"
  for spec in "$tmp/p500.cfg:1:5000" "$peers/iso/packing_N1372.data:1:5000" "$sheared:1:5000" "$sheared:2:1000"; do
    IFS=: read -r f rep steps <<< "$spec"
    for t in 1 2; do
      j=$("$g" bench --from "$f" --replicate "$rep" --I 0.03 --dt 1e-3 --steps "$steps" --threads "$t" --json)
      python3 -c "import json,sys; d=json.loads(sys.argv[1]); print(d['N'], d['threads'], d['steps'], round(d['ns_per_particle_step'],1), '%.3g' % d['particle_steps_per_s'])" "$j"
    done
  done
  if command -v lmp >/dev/null; then
    echo "# interleaved with LAMMPS ($(lmp -h | grep -m1 'Large-scale' || true)): N = 4000 sheared state, 5000 steps, sigma_yy controller (pctl 1)"
    echo "# code threads/ranks ns_per_particle_step"
    cd "$tmp"
    cp -r "$peers"/* .
    cd perf
    for rep in 1 2; do
      for t in 1 2; do
        j=$("$g" bench --from "$sheared" --I 0.03 --dt 1e-3 --steps 5000 --threads "$t" --json)
        python3 -c "import json,sys; d=json.loads(sys.argv[1]); print('granular', d['threads'], round(d['ns_per_particle_step'],1))" "$j"
        mpirun --allow-run-as-root --oversubscribe -np "$t" lmp -in ../shear/in.shear -var N 4000 -var I 0.03 \
          -var data "$sheared" -var vinit 0 -var sample 0 -var nsteps 5000 -var tag b$t -var pctl 1 -log log.b$t -screen none
        loop=$(grep "Loop time" log.b$t | awk '{print $4}')
        python3 -c "import sys; print('lammps', sys.argv[1], round(float(sys.argv[2])/(5000*4000)*1e9,1))" "$t" "$loop"
      done
    done
  else
    echo "# lmp not installed (apt-get install -y lammps): no LAMMPS comparison"
  fi
} | tee "$out"
rm -rf "$tmp"
