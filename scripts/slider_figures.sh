#!/usr/bin/env bash
# Regenerates the data and figures of docs/slider.md (mu_D(I_s) sweeps). A few seconds.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh" "$here/build" >/dev/null
py="$("$here/scripts/find_python.sh")"
s="$here/build/slider/slider"
d="$here/docs/data"
mkdir -p "$d"
range="log:1e-4:1:25"
"$s" --profile sine --damping 1 --sweep-I "$range" --sweep-out "$d/sweep_sine_d1.csv" > "$d/sweep_sine_d1.txt" 2>/dev/null
"$s" --profile sine --damping 0.1 --sweep-I "$range" --sweep-out "$d/sweep_sine_d0.1.csv" > "$d/sweep_sine_d0.1.txt" 2>/dev/null
"$s" --profile sawtooth --damping 1 --sweep-I "$range" --sweep-out "$d/sweep_sawtooth_d1.csv" > "$d/sweep_sawtooth_d1.txt" 2>/dev/null
"$s" --profile triangle --rise-fraction 0.7 --damping 0.3 --sweep-I "$range" --sweep-out "$d/sweep_triangle_d0.3.csv" > "$d/sweep_triangle_d0.3.txt" 2>/dev/null
"$py" "$here/scripts/plot_slider_sweeps.py" "$here/docs/slider_mu_D.png" \
  "sine, zeta_s=1=$d/sweep_sine_d1.csv" "sine, zeta_s=0.1=$d/sweep_sine_d0.1.csv" \
  "sawtooth, zeta_s=1=$d/sweep_sawtooth_d1.csv" "triangle r=0.7, zeta_s=0.3=$d/sweep_triangle_d0.3.csv"
