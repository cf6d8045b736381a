#!/usr/bin/env bash
# Benchmarks (not tests): builds, runs each benchmark, writes CSV and figures into docs/.
# Usage: scripts/bench.sh [integrators|slider|all]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
what="${1:-all}"
"$here/scripts/setup.sh" "$here/build"
py="$("$here/scripts/find_python.sh")"
mkdir -p "$here/docs/data"
if [ "$what" = integrators ] || [ "$what" = all ]; then
  "$here/build/tests/bench_integrators" "$here/docs/data/work_precision.csv"
  "$py" "$here/scripts/plot_work_precision.py" "$here/docs/data/work_precision.csv" "$here/docs/work_precision.png"
fi
if [ "$what" = slider ] || [ "$what" = all ]; then
  if [ -x "$here/build/tests/slider_bench" ]; then
    "$here/build/tests/slider_bench" "$here/docs/data/slider_work_precision.csv"
    "$py" "$here/scripts/plot_slider_bench.py" "$here/docs/data/slider_work_precision.csv" "$here/docs/slider_work_precision.png"
  fi
fi
