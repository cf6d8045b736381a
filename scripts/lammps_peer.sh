# Sourced by the benchmarks (bench_granular.sh, bench_rsqrt.sh): LAMMPS's cost on the peer deck
# (shared/peers/lammps/shear/in.shear: the sheared N = 4000 state, I = 0.03, sigma_yy controlled),
# so that every benchmark times the peer with the same command.
#   lammps_peer_setup DIR         copy the peer decks into DIR (the runs write their logs there)
#   lammps_peer_ns DIR RANKS TAG  run 5000 steps on RANKS MPI ranks; prints ns per particle-step
# Needs `lmp` (Debian lammps) and mpirun; $py (scripts/find_python.sh) for the arithmetic.
lammps_peer_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../shared/peers/lammps" && pwd)"
lammps_peer_state="$lammps_peer_dir/shear/sheared_N4000_I0.03_A.data"
lammps_peer_setup() { cp -r "$lammps_peer_dir"/* "$1/"; }
lammps_peer_ns() {
  local dir="$1" ranks="$2" tag="$3" loop
  (cd "$dir/perf" && mpirun --allow-run-as-root --oversubscribe -np "$ranks" lmp -in ../shear/in.shear -var N 4000 -var I 0.03 \
    -var data "$lammps_peer_state" -var vinit 0 -var sample 0 -var nsteps 5000 -var tag "$tag" -var pctl 1 -log "log.$tag" -screen none)
  loop=$(grep "Loop time" "$dir/perf/log.$tag" | awk '{print $4}')
  [ -n "$loop" ] || { echo "lammps_peer_ns: no 'Loop time' in $dir/perf/log.$tag" >&2; return 1; }
  "$py" -c "import sys; print(round(float(sys.argv[1]) / (5000 * 4000) * 1e9, 1))" "$loop"
}
