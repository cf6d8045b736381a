#!/usr/bin/env bash
# granular engine benchmark (not a test; run it on an otherwise idle machine). Appends one full run to
# docs/data/granular_bench.txt: particle-steps per second of the shear step (I = 0.03, sigma_22
# controlled, dt = 1e-3, kappa2, the peer deck's state and contact law):
#   1. the force loops: scalar reference vs vectorised (every instruction set this CPU has, and the
#      simd-rsqrt loop where it has AVX-512), N = 4000;
#   2. O(N): N = 500 ... 256000 (the sheared N = 4000 state replicated), 1 and 2 threads, with the
#      peak memory of the process;
#   3. side by side with LAMMPS (Debian lammps, the deck granular export-lammps writes for the
#      peer state scripts/peer/sheared_N4000_I0.03.data: scripts/lammps_peer.sh), interleaved
#      ours / LAMMPS x REPEAT, 1 thread / 1 rank and 2 threads / 2 ranks;
#   4. under load: 1 and 2 threads while one other CPU-bound process runs (N = 4000 and 32000);
#   5. the machine's two-core ceiling: interleaved rounds (CEILING_ROUNDS, 8) of one thread, two
#      threads, and two independent one-thread runs side by side (N = 4000 and 32000): no split of
#      the work over two cores can beat the two independent runs' combined throughput;
#   and, first, the one-way latency of a cache line between cores 0 and 1 (scripts/core_to_core.cpp).
# Every line is one run; repeated runs show the VM's spread. About 7 minutes.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh" "$here/build" >/dev/null
g="$here/build/granular/granular"
py="$("$here/scripts/find_python.sh")"
source "$here/scripts/lammps_peer.sh"
out="${OUT:-$here/docs/data/granular_bench.txt}"
repeat="${REPEAT:-3}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"; [ -n "${hog:-}" ] && kill "$hog" 2>/dev/null || true' EXIT
sheared="$lammps_peer_state"
"$g" prepare --N 500 --seed 1 --out "$tmp/p500.cfg" >/dev/null 2>&1
line() {  # label < bench json: one line "label N threads kernel simd ns rss_kB builds"
  "$py" -c "import json,sys; d=json.load(sys.stdin); print(sys.argv[1], d['N'], d['threads'], d['kernel'], d['simd_target'], round(d['ns_per_particle_step'],1), d['max_rss_kB'], d['neighbor_builds'])" "$1"
}
row() {  # label, then bench arguments
  local label="$1"; shift
  "$g" bench "$@" --json | line "$label"
}
{
  echo "# granular bench, $(date -u +%F), $(git -C "$here" describe --always --dirty), $(nproc) cores: $(lscpu | grep 'Model name' | sed 's/.*: *//')"
  echo "# columns: what N threads kernel simd_target ns_per_particle_step max_rss_kB list_builds"
  if [ "$(nproc)" -ge 2 ] && g++ -O2 -pthread "$here/scripts/core_to_core.cpp" -o "$tmp/c2c" 2>/dev/null; then
    echo "# core-to-core one-way latency [ns]: $("$tmp/c2c") $("$tmp/c2c") $("$tmp/c2c")"
  fi
  echo "## 1. force loops (N = 4000 sheared, 5000 steps, 1 thread)"
  for r in $(seq "$repeat"); do
    row kernel --from "$sheared" --I 0.03 --steps 5000 --kernel scalar
    for t in baseline avx2 avx512; do
      FRICTIONLESS_SIMD=$t row kernel --from "$sheared" --I 0.03 --steps 5000 --kernel simd 2>/dev/null || true
    done
    row kernel --from "$sheared" --I 0.03 --steps 5000 --kernel simd-rsqrt 2>/dev/null || true  # AVX-512 only
  done
  echo "## 2. O(N), default kernel"
  for spec in "$tmp/p500.cfg:1:5000" "$lammps_peer_1372:1:5000" "$sheared:1:5000" "$sheared:2:1000" "$sheared:4:200"; do
    IFS=: read -r f rep steps <<< "$spec"
    for t in 1 2; do row size --from "$f" --replicate "$rep" --I 0.03 --steps "$steps" --threads "$t"; done
  done
  if command -v lmp >/dev/null; then
    echo "## 3. interleaved with LAMMPS ($(lmp -h | grep -m1 'Large-scale' || true)): N = 4000 sheared state, 5000 steps, sigma_yy controller (pctl 1)"
    lammps_peer_setup "$tmp"
    for r in $(seq "$repeat"); do
      for t in 1 2; do
        row granular --from "$sheared" --I 0.03 --steps 5000 --threads "$t"
        lns=$(lammps_peer_ns "$tmp" "$t" "b$t")
        echo "lammps 4000 $t - - $lns"
      done
    done
  else
    echo "## 3. lmp not installed (apt-get install -y lammps): no LAMMPS comparison"
  fi
  echo "## 4. under load: one other CPU-bound process on the machine"
  "$py" -c "while True: pass" & hog=$!
  sleep 1
  for r in $(seq "$repeat"); do
    for t in 1 2; do row loaded --from "$sheared" --I 0.03 --steps 3000 --threads "$t"; done
    for t in 1 2; do row loaded --from "$sheared" --replicate 2 --I 0.03 --steps 500 --threads "$t"; done
  done
  kill "$hog"; hog=
  echo "## 5. two-core ceiling: rounds of one thread alone, two threads, two one-thread runs side by side (independent processes)"
  for r in $(seq "${CEILING_ROUNDS:-8}"); do
    for spec in "1:5000" "2:1000"; do
      IFS=: read -r rep steps <<< "$spec"
      args=(--from "$sheared" --replicate "$rep" --I 0.03 --steps "$steps")
      row alone "${args[@]}" --threads 1
      row team "${args[@]}" --threads 2
      "$g" bench "${args[@]}" --threads 1 --json > "$tmp/side_a.json" & a=$!
      "$g" bench "${args[@]}" --threads 1 --json > "$tmp/side_b.json" & b=$!
      wait "$a"; wait "$b"  # each one's status (set -e)
      line side < "$tmp/side_a.json"; line side < "$tmp/side_b.json"
    done
  done
} | tee -a "$out"  # every full run is kept: the summary pools them per machine and revision
