#!/usr/bin/env bash
# The main job: installs what is missing, builds, runs the default slider experiment (summary
# printed), its trajectory and a mu_D(I_s) sweep, drawn into out/slider.png; then prepares a small
# bead pack (N = 256, procedure O) and draws a slice and its force network into out/pack.png.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
SETUP_TARGETS="slider granular" "$here/scripts/setup.sh" "$here/build"
py="$("$here/scripts/find_python.sh")"
out="$here/out"
mkdir -p "$out"
bin="$here/build"
echo "== slider --profile sine (defaults) =="
"$bin/slider/slider" --profile sine
"$bin/slider/slider" --profile sine --periods 3 --transient 1 --timeseries "$out/slider_trajectory.csv" > /dev/null
"$bin/slider/slider" --profile sine --sweep-I log:1e-4:1:13 --sweep-out "$out/slider_sweep.csv" 2>/dev/null
"$py" "$here/tutorials/01-slider/plot_slider.py" "$out/slider_trajectory.csv" "$out/slider_sweep.csv" "$out/slider.png"
echo "== granular prepare --N 256 --seed 1: a small bead pack (procedure O) =="
"$bin/granular/granular" prepare --N 256 --seed 1 --out "$out/pack_N256.cfg" 2>/dev/null
"$bin/granular/granular" analyze "$out/pack_N256.cfg" --grains "$out/pack_grains.csv" --contacts "$out/pack_contacts.csv" > /dev/null
"$py" "$here/tutorials/02-bead-pack/plot_pack.py" "$out/pack_grains.csv" "$out/pack_contacts.csv" "$out/pack.png"
echo "outputs in $out/"
