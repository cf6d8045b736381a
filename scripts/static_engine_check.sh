#!/usr/bin/env bash
# Packs or engine? (procedure S, not CI; docs/validation.md). An earlier engine revision REV runs
# procedure S at the default fail strain (0.5) on the fail2 runs' own packs, which today's engine
# prepares again bit for bit (calibrate_static.sh TAG=fail2: the same seeds, first-order procedure O).
# scripts/static_calibration.py then sets each pack's mu_stat on REV against the fail2 run's on a
# later engine, beside the fail2old runs (the default runs' packs, the other way round).
# Usage: REV=a3cbdba [JOBS=2] scripts/static_engine_check.sh [N:SEEDS ...]   (default 1372:4; kappa 8.4e3)
# Builds REV's granular in a worktree beside the repository (../engine_REV), or takes OLD_GRANULAR (a
# binary built from REV); the packs go to WORK (default /tmp/static_engine_REV), not committed.
# Output (OUT): docs/data/static_engine_REV/S_N<N>_k8.4e3_s<seed>.{json,csv,log}. Resumable: a finished run is skipped, an unfinished one resumes
# from its checkpoint in WORK. Cost (2026-12-21, a3cbdba, N = 1372, two at a time): ~25 min a run.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
rev="${REV:?REV: the earlier engine revision (e.g. REV=a3cbdba)}"
jobs="${JOBS:-$(nproc)}"
kappa=8.4e3
g="$here/build/granular/granular"
py="$("$here/scripts/find_python.sh")"
tree="$here/../engine_$rev"
work="${WORK:-/tmp/static_engine_$rev}"
out="${OUT:-$here/docs/data/static_engine_$rev}"
specs=("$@")
[ ${#specs[@]} -eq 0 ] && specs=(1372:4)
"$here/scripts/setup.sh" "$here/build" >/dev/null
old="${OLD_GRANULAR:-$tree/build/granular/granular}"
if [ -z "${OLD_GRANULAR:-}" ] && [ ! -x "$old" ]; then
  [ -d "$tree" ] || git -C "$here" worktree add -q "$tree" "$rev"
  cmake -S "$tree" -B "$tree/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$tree/build" -j"$(nproc)" --target granular >/dev/null
fi
mkdir -p "$work" "$out"
cmds=()
for spec in "${specs[@]}"; do
  N="${spec%%:*}"; S="${spec##*:}"
  for ((seed = 1; seed <= S; ++seed)); do
    pt="N${N}_k${kappa}_s${seed}"
    [ -s "$out/S_$pt.json" ] && continue
    ref="$here/docs/data/static_creep/O_fail2$pt.json"
    [ -s "$ref" ] || { echo "static_engine_check.sh: no fail2 pack summary $ref (scripts/calibrate_static.sh, TAG=fail2)" >&2; exit 2; }
    p="$work/O_$pt.cfg"
    if [ ! -s "$p" ]; then
      "$g" prepare --N "$N" --kappa "$kappa" --seed "$seed" --cell-law first-order --out "$p" --json > "$work/O_$pt.json" 2>/dev/null
    fi
    # the same pack as the fail2 run's, or no comparison: phi and the step count to the bit
    "$py" - "$work/O_$pt.json" "$ref" <<'PY'
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
if (a["phi"], a["steps"]) != (b["phi"], b["steps"]):
    sys.exit(f"static_engine_check.sh: today's engine prepares another pack than the fail2 run's ({sys.argv[2]}): "
             f"phi {a['phi']!r} vs {b['phi']!r}, {a['steps']} vs {b['steps']} steps")
PY
    ck="$work/ck_$pt.cfg"
    opts="--method dynamics --fail-strain 0.5 --bond-order --table $out/S_$pt.csv --json"
    cmds+=("if [ -s $ck.static ]; then $old static --resume $ck $opts > $out/S_$pt.tmp 2>> $out/S_$pt.log; \
else $old static --from $p --checkpoint $ck $opts > $out/S_$pt.tmp 2> $out/S_$pt.log; fi \
&& mv $out/S_$pt.tmp $out/S_$pt.json")
  done
done
echo "[static_engine_check] ${#cmds[@]} run(s) on $rev, $jobs at a time" >&2
((${#cmds[@]})) || exit 0
printf '%s\n' "${cmds[@]}" | xargs -P "$jobs" -I{} bash -c {}
