#!/usr/bin/env bash
# The main job: installs what is missing, builds, runs the default slider experiment (summary
# printed), its trajectory and a mu_D(I_s) sweep, and draws them into out/slider.png.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
"$here/scripts/setup.sh" "$here/build"
py="$("$here/scripts/find_python.sh")"
out="$here/out"
mkdir -p "$out"
bin="$here/build"
echo "== slider --profile sine (defaults) =="
"$bin/slider/slider" --profile sine
"$bin/slider/slider" --profile sine --periods 3 --transient 1 --timeseries "$out/slider_trajectory.csv" > /dev/null
"$bin/slider/slider" --profile sine --sweep-I log:1e-4:1:13 --sweep-out "$out/slider_sweep.csv" 2>/dev/null
"$py" "$here/tutorials/01-slider/plot_slider.py" "$out/slider_trajectory.csv" "$out/slider_sweep.csv" "$out/slider.png"
if [ -x "$bin/granular/granular" ]; then
  echo "== granular: a small bead pack =="
  "$bin/granular/granular" prepare --N 256 --seed 1 --out "$out/pack_N256.cfg"
fi
echo "outputs in $out/"
