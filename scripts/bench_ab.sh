#!/usr/bin/env bash
# Interleaved A/B timing of engine variants on the peer's sheared N = 4000 state (scripts/peer/) (I = 0.03): each
# round runs every variant once, so a slow phase of the VM hits them all; prints min, median and
# all values of ns per particle-step per variant. Not a test; run on an otherwise idle machine.
#   scripts/bench_ab.sh ROUNDS "label|command" ...
# where each command is a granular bench invocation without --from/--I/--json, e.g.
#   scripts/bench_ab.sh 3 "one|build/granular/granular bench --steps 3000 --threads 1" \
#                         "team|FRICTIONLESS_TEAM=team build/granular/granular bench --steps 3000 --threads 2"
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
py="$("$here/scripts/find_python.sh")"
state="$here/scripts/peer/sheared_N4000_I0.03.data"
rounds="$1"; shift
declare -A res
for _ in $(seq "$rounds"); do
  for spec in "$@"; do
    label="${spec%%|*}"; cmd="${spec#*|}"
    v=$(eval "$cmd --from '$state' --I 0.03 --json" | "$py" -c "import json,sys; print(round(json.load(sys.stdin)['ns_per_particle_step'], 2))")
    res[$label]="${res[$label]:-} $v"
  done
done
for spec in "$@"; do
  label="${spec%%|*}"
  "$py" -c "import statistics, sys; v = sorted(float(x) for x in sys.argv[2:]); print('%s: min %.1f median %.1f  all %s' % (sys.argv[1], v[0], statistics.median(v), v))" "$label" ${res[$label]}
done
