# Sourced by the benchmarks (bench_granular.sh, bench_rsqrt.sh): LAMMPS's cost on the peer state
# (scripts/peer/sheared_N4000_I0.03.data: the sheared N = 4000 state, I = 0.03, sigma_yy controlled),
# so that every benchmark times the peer with the same command and the same deck.
#   lammps_peer_setup DIR         write the deck into DIR/peer with granular export-lammps (5000 steps)
#   lammps_peer_ns DIR RANKS TAG  run it on RANKS MPI ranks; prints ns per particle-step
# Needs `lmp` (Debian lammps), mpirun, $g (the granular binary) and $py (scripts/find_python.sh).
lammps_peer_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/peer" && pwd)"
lammps_peer_state="$lammps_peer_dir/sheared_N4000_I0.03.data"
lammps_peer_1372="$lammps_peer_dir/packing_N1372.data"
# the deck the states were made with: skin 0.2, dt 1e-3, sigma_yy rate law (P - P0)/(1000 P tau), |rate| <= 3e-3
lammps_peer_setup() {
  mkdir -p "$1/peer"
  "$g" export-lammps --from "$lammps_peer_state" --gdot 0.03 --kappa 8.4e3 --out-dir "$1/peer" --skin 0.2 --dt 1e-3 \
    --shear-I 0.03 --strain 0.15 --sample-strain 0.15 --relax-time 0.119047619047619 --max-rate 3e-3 2>/dev/null
}
lammps_peer_ns() {
  local dir="$1" ranks="$2" tag="$3" loop
  (cd "$dir/peer" && mpirun --allow-run-as-root --oversubscribe -np "$ranks" lmp -in in.granular -log "log.$tag" -screen none)
  loop=$(grep "Loop time" "$dir/peer/log.$tag" | awk '{print $4}')
  [ -n "$loop" ] || { echo "lammps_peer_ns: no 'Loop time' in $dir/peer/log.$tag" >&2; return 1; }
  "$py" -c "import sys; print(round(float(sys.argv[1]) / (5000 * 4000) * 1e9, 1))" "$loop"
}
