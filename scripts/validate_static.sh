#!/usr/bin/env bash
# Documented validation of procedure S (not CI): packs prepared with procedure O, then
# `granular static` on all of them in parallel, with the per-size means and the fit of Eq. 14.
# Usage: scripts/validate_static.sh [N:samples ...]   (default: 256:4 500:4)
# Samples alternate between kappa2 = 8.4e3 and kappa1 = 3.9e4, as Table VI aggregates both.
# Extra options for `granular static` via STATIC_OPTS (e.g. STATIC_OPTS="--budget 8000000");
# output directory via OUT (default docs/data/static); parallel runs via JOBS (default: all cores). N = 256 and 500, 4 samples each: 32 min on 2 cores (measured).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh" "$here/build" >/dev/null
g="$here/build/granular/granular"
d="${OUT:-$here/docs/data/static}"
mkdir -p "$d"
specs=("$@")
[ ${#specs[@]} -eq 0 ] && specs=(256:4 500:4)
tag="$(printf '%s_' "${specs[@]}" | tr ':' 'x')"
tag="${tag%_}"
jobs="${JOBS:-$(nproc)}"
packs=()
prep_cmds=()
for spec in "${specs[@]}"; do
  N="${spec%%:*}"; S="${spec##*:}"
  for ((k = 0; k < S; ++k)); do
    kappa=$([ $((k % 2)) -eq 0 ] && echo 8.4e3 || echo 3.9e4)
    seed=$((k + 1))
    p="$d/O_N${N}_k${kappa}_s${seed}.cfg"
    packs+=("$p")
    [ -f "$p" ] || prep_cmds+=("$g prepare --N $N --kappa $kappa --seed $seed --out $p --json > ${p%.cfg}.json 2>/dev/null")
  done
done
echo "[validate_static] preparing ${#prep_cmds[@]} pack(s) with procedure O"
if [ ${#prep_cmds[@]} -gt 0 ]; then printf '%s\n' "${prep_cmds[@]}" | xargs -P "$jobs" -I{} bash -c '{}'; fi
from=()
for p in "${packs[@]}"; do from+=(--from "$p"); done
echo "[validate_static] procedure S on ${#packs[@]} pack(s), $jobs at a time"
# shellcheck disable=SC2086
"$g" static "${from[@]}" --jobs "$jobs" --bond-order --force-distribution 30 --out-dir "$d" ${STATIC_OPTS:-} \
  --table "$d/S_${tag}.csv" --json > "$d/S_${tag}.json" 2> "$d/S_${tag}.log"
python3 "$here/scripts/static_summary.py" "$d/S_${tag}.json" | tee "$d/S_${tag}.txt"
