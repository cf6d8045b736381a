#!/usr/bin/env bash
# Packs or engine? (procedure S at the default fail strain 0.5, N = 1372 kappa2 by default; not CI;
# docs/validation.md). An earlier revision REV takes one of the two parts of a run:
#   ROLE=engine (default): REV's engine runs procedure S on the fail2 runs' own packs, which today's
#     engine prepares again bit for bit (calibrate_static.sh TAG=fail2: the same seeds, first-order
#     procedure O); static_calibration.py sets each pack's mu_stat on REV against the fail2 run's.
#     Output: docs/data/static_engine_REV/.
#   ROLE=packs: REV's procedure O prepares packs of further seeds, as it prepared the default runs'
#     own, and today's engine runs them; static_calibration.py sets these and the fail2old runs (the
#     default runs' packs on a later engine) against the fail2 runs' packs, all on later engines.
#     Output: docs/data/static_packs_REV/ (with the packs' O_*.json summaries).
# Usage: REV=a3cbdba [ROLE=engine|packs] [JOBS=2] scripts/static_engine_check.sh [N:SEEDS ...]
#   SEEDS: S (seeds 1..S) or A-B; default 1372:4 (engine) or 1372:4-6 (packs); kappa 8.4e3.
# Builds REV's granular in a worktree beside the repository (../engine_REV), or takes OLD_GRANULAR (a
# binary built from REV); the engine role's packs go to WORK (default /tmp/static_engine_REV), not
# committed. OUT overrides the output folder. Resumable: a finished run is skipped, an unfinished one
# resumes from its checkpoint in WORK. Cost (2026-12-21, a3cbdba, N = 1372, two at a time): the
# engine role ~20 min a run; the packs role ~1 min a pack and ~6 min a run.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$here/scripts/static_run.sh"
rev="${REV:?REV: the earlier revision (e.g. REV=a3cbdba)}"
role="${ROLE:-engine}"
case "$role" in engine|packs) ;; *) echo "static_engine_check.sh: ROLE must be engine or packs, got '$role'" >&2; exit 2;; esac
jobs="${JOBS:-$(nproc)}"
kappa=8.4e3
g="$here/build/granular/granular"
py="$("$here/scripts/find_python.sh")"
tree="$here/../engine_$rev"
work="${WORK:-/tmp/static_engine_$rev}"
out="${OUT:-$here/docs/data/static_${role}_$rev}"
specs=("$@")
[ ${#specs[@]} -eq 0 ] && { [ "$role" = engine ] && specs=(1372:4) || specs=(1372:4-6); }
"$here/scripts/setup.sh" "$here/build" >/dev/null
old="${OLD_GRANULAR:-$tree/build/granular/granular}"
if [ -z "${OLD_GRANULAR:-}" ] && [ ! -x "$old" ]; then
  [ -d "$tree" ] || git -C "$here" worktree add -q "$tree" "$rev"
  cmake -S "$tree" -B "$tree/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$tree/build" -j"$(nproc)" --target granular >/dev/null
fi
# the role's two programs: who prepares the packs, who runs procedure S
if [ "$role" = engine ]; then prep="$g"; runner="$old"; packs="$work"; else prep="$old"; runner="$g"; packs="$out"; fi
mkdir -p "$work" "$out"
cmds=()
for spec in "${specs[@]}"; do
  N="${spec%%:*}"; S="${spec##*:}"
  if [[ "$S" == *-* ]]; then first="${S%-*}"; last="${S#*-}"; else first=1; last="$S"; fi
  for ((seed = first; seed <= last; ++seed)); do
    pt="N${N}_k${kappa}_s${seed}"
    [ -s "$out/S_$pt.json" ] && continue
    p="$packs/O_$pt.cfg"
    if [ "$role" = engine ]; then
      ref="$here/docs/data/static_creep/O_fail2$pt.json"
      [ -s "$ref" ] || { echo "static_engine_check.sh: no fail2 pack summary $ref (scripts/calibrate_static.sh, TAG=fail2)" >&2; exit 2; }
    fi
    if [ ! -s "$p" ]; then
      "$prep" prepare --N "$N" --kappa "$kappa" --seed "$seed" --cell-law first-order --out "$p" --json > "$packs/O_$pt.json" 2>/dev/null
    fi
    if [ "$role" = engine ]; then  # the same pack as the fail2 run's, or no comparison: phi and the step count to the bit
      "$py" - "$packs/O_$pt.json" "$ref" <<'PY'
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
if (a["phi"], a["steps"]) != (b["phi"], b["steps"]):
    sys.exit(f"static_engine_check.sh: today's engine prepares another pack than the fail2 run's ({sys.argv[2]}): "
             f"phi {a['phi']!r} vs {b['phi']!r}, {a['steps']} vs {b['steps']} steps")
PY
    fi
    ck="$work/ck_${role}_$pt.cfg"
    opts="--method dynamics --fail-strain 0.5 --bond-order --table $out/S_$pt.csv --json"
    cmds+=("$(static_run_cmd "$runner" "$p" "$ck" "$opts" "$out/S_$pt")")
  done
done
echo "[static_engine_check] ${#cmds[@]} run(s), the $role of $rev, $jobs at a time" >&2
((${#cmds[@]})) || exit 0
printf '%s\n' "${cmds[@]}" | xargs -P "$jobs" -I{} bash -c {}
