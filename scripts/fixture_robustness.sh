#!/bin/bash
# Do the granular unit tests pass on other packs than their fixtures? (not CI) Each round replaces
# every procedure-O fixture pack of BUILD/tests/fixtures (pack_N<N>_s<seed>.cfg) by the pack of seed
# + OFFSET, runs the C++ granular test binaries without the fixture set-up (ctest -FS), and restores
# the fixtures. A statistical test that passes only on its own pack's luck fails here.
#   scripts/fixture_robustness.sh [BUILD] [OFFSET ...]     (default: build 100 200)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"; shift || true
offsets=("$@"); [ ${#offsets[@]} -gt 0 ] || offsets=(100 200)
fx="$build/tests/fixtures"
[ -d "$fx" ] || { echo "fixture_robustness: no $fx (run ctest once first)" >&2; exit 2; }
keep="$(mktemp -d)"
cp -r "$fx" "$keep/"
trap 'rm -rf "$fx"; cp -r "$keep/fixtures" "$fx"; rm -rf "$keep"' EXIT
rc=0
for off in "${offsets[@]}"; do
  for f in "$keep"/fixtures/pack_N*_s*.cfg; do
    b="$(basename "$f" .cfg)"; N="${b#pack_N}"; N="${N%%_s*}"; s="${b##*_s}"
    "$build/granular/granular" prepare --N "$N" --seed $((s + off)) --out "$fx/$b.cfg" > /dev/null 2>&1
  done
  echo "[fixture_robustness] packs of seed + $off:"
  (cd "$build" && ctest -FS granular_packs -R "test_granular|test_shear|test_static|test_ensemble|test_pair" -j1 2>&1 |
     grep -E "tests passed|\*\*\*Failed") || rc=1
done
exit $rc
