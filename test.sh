#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds (Release), runs ctest, then builds the
# AddressSanitizer + UBSan configuration and runs the suite again under it. Non-zero exit on any failure.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
jobs="$(nproc)"
"$here/scripts/setup.sh" "$here/build"
(cd "$here/build" && ctest --output-on-failure -j"$jobs")
if [ "${FRICTIONLESS_SKIP_SANITIZERS:-0}" != 1 ]; then
  echo "[test] sanitizer build (ASan + UBSan; warnings are errors, with -Wshadow)"
  "$here/scripts/setup.sh" "$here/build-asan" -DFRICTIONLESS_SANITIZE=ON -DFRICTIONLESS_WERROR=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo
  (cd "$here/build-asan" && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
     ctest --output-on-failure -j"$jobs" -LE slow)
fi
