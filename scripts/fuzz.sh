#!/usr/bin/env bash
# Fuzzes the readers with libFuzzer (clang + ASan + UBSan): the .cfg configuration, LAMMPS data,
# TOML scene, checkpoint (.samples / .static) and slider-table parsers (tests/fuzz).
#   scripts/fuzz.sh [SECONDS_PER_READER=60] [READER...]
# Builds build-fuzz/ (FRICTIONLESS_FUZZ=ON), runs each harness on a copy of its committed seed
# corpus (tests/fuzz/corpus/<reader>) for SECONDS, and leaves new inputs in build-fuzz/corpus and
# findings (crash-*, leak-*, timeout-*, oom-*) in build-fuzz/findings/<reader>. Exit status 1 if any
# harness found something: add the reproducer to tests/fuzz/corpus/<reader>/ with the fix, so the
# replay test of the default suite (ctest -R "fuzz corpus") keeps it handled.
# Not part of CI (minutes of CPU); a CI-optional step: FRICTIONLESS_CI_FUZZ=SECONDS .ci/run.
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-60}
shift || true
readers=("$@")
[ ${#readers[@]} -gt 0 ] || readers=(configuration lammps scene checkpoint slider_table)
command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ is needed (apt-get install clang libclang-rt-14-dev)" >&2; exit 2; }
if [ ! -f build-fuzz/CMakeCache.txt ]; then
  CC=clang CXX=clang++ cmake -S . -B build-fuzz -DFRICTIONLESS_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
fi
cmake --build build-fuzz -j"$(nproc)" --target "${readers[@]/#/fuzz_}" >/dev/null
found=0
for r in "${readers[@]}"; do
  mkdir -p "build-fuzz/corpus/$r" "build-fuzz/findings/$r"
  cp -n tests/fuzz/corpus/"$r"/* "build-fuzz/corpus/$r/" 2>/dev/null || true
  # the harnesses refuse by exception; a hang over 10 s, 2 GB of memory or a sanitizer report is a finding
  if ! (cd "build-fuzz/findings/$r" && TMPDIR=/dev/shm ../../tests/fuzz/fuzz_"$r" -max_total_time="$secs" -timeout=10 \
          -rss_limit_mb=2048 -max_len=32768 -print_final_stats=1 ../../corpus/"$r" 2> ../"$r".log); then
    found=1
  fi
  echo "$r: $(grep -E '^#[0-9]+.*DONE|stat::number_of_executed_units' "build-fuzz/findings/$r.log" | tail -1)" \
       "findings: $(ls "build-fuzz/findings/$r" | wc -l) (log build-fuzz/findings/$r.log)"
done
exit $found
