#!/usr/bin/env python3
"""Slider work-precision diagram: wall time vs relative error of mu_D (I_s = 1e-2, sine, 50 periods).
Usage: plot_slider_bench.py slider_work_precision.csv OUT.png"""
import csv
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

SERIES = ["event/cvode-adams (rtol)", "event/cvode-bdf (rtol)", "event/arkode-erk (rtol)", "event/rk4 (dt)",
          "soft/verlet, dt = Tc/50 (kappa_s)", "soft/rk4, dt = Tc/50 (kappa_s)"]


def main(src, dst):
    rows = []
    with open(src) as f:
        r = csv.reader(f)
        next(r)
        rows = [[float(v) for v in row] for row in r]
    fig, ax = plt.subplots(figsize=(7, 4.8))
    for k, name in enumerate(SERIES):
        pts = [(e, w) for (s, v, w, n, e) in rows if int(s) == k and e > 0]
        if pts:
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], "o-" if k < 4 else "s--", label=name, ms=4)
    ax.axvline(1e-6, color="gray", ls=":")
    ax.axhline(0.1, color="gray", ls=":")
    ax.text(1.1e-6, 0.11, "target: error 1e-6 in 0.1 s", fontsize=8, color="gray")
    ax.set_xlabel("relative error of mu_D (vs event/ARKODE, rtol 1e-13)")
    ax.set_ylabel("wall time [s]")
    ax.set_title("slider: mu_D at I_s = 1e-2, sine, 50 periods", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(dst, dpi=110)
    print("wrote", dst)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
