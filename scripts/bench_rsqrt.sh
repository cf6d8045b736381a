#!/usr/bin/env bash
# The simd-rsqrt force loop (pair_forces.cpp: square roots and division by vrsqrt14pd + Newton steps)
# against the default simd loop and LAMMPS, interleaved: ROUNDS rounds (default 6) of
#   granular bench --kernel simd, granular bench --kernel simd-rsqrt, LAMMPS on 1 rank,
# on the peer's sheared N = 4000 state (I = 0.03, sigma_yy controlled, 5000 steps, 1 thread) - the
# comparison of issue 13's 5x, on CPUs whose 512-bit square roots are slow (docs/performance.md).
# Not a test: run it on an otherwise idle machine (about 7 s per round). Needs AVX-512 and `lmp`.
# Output: OUT (default docs/data/granular_rsqrt.txt): lines "variant ns_per_particle_step";
# scripts/bench_summary.py --update summarises every docs/data/granular_rsqrt*.txt.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
g="${GRANULAR:-$here/build/granular/granular}"
py="$("$here/scripts/find_python.sh")"
source "$here/scripts/lammps_peer.sh"
out="${OUT:-$here/docs/data/granular_rsqrt.txt}"
rounds="${ROUNDS:-6}"
command -v lmp >/dev/null || { echo "bench_rsqrt.sh: lmp not installed (apt-get install -y lammps)" >&2; exit 1; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
lammps_peer_setup "$tmp"
sheared="$lammps_peer_state"
ns() { "$g" bench --from "$sheared" --I 0.03 --steps 5000 --kernel "$1" --json | "$py" -c "import json,sys; print(round(json.load(sys.stdin)['ns_per_particle_step'], 2))"; }
{
  echo "# simd, simd-rsqrt and LAMMPS interleaved, $(date -u +%F), $(git -C "$here" describe --always --dirty), $(nproc) cores: $(lscpu | grep 'Model name' | sed 's/.*: *//')"
  echo "# granular bench --from scripts/peer/sheared_N4000_I0.03.data --I 0.03 --steps 5000 --kernel simd|simd-rsqrt; LAMMPS 1 rank, the peer deck, 5000 steps; $rounds rounds"
  echo "# columns: variant ns_per_particle_step"
  for _ in $(seq "$rounds"); do
    echo "simd $(ns simd)"
    echo "rsqrt $(ns simd-rsqrt)"
    lns=$(lammps_peer_ns "$tmp" 1 r)
    echo "lammps $lns"
  done
} | tee "$out"
