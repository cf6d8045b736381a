#!/usr/bin/env python3
"""mu_D(I_s) for several profiles and dampings (docs/slider.md figure).
Usage: plot_slider_sweeps.py OUT.png LABEL=FILE.csv ..."""
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fl_csv import read_columns as read  # noqa: E402




def main(dst, specs):
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))
    for spec in specs:
        label, rest = spec.rsplit("=", 1)
        path = rest
        d = read(path)
        ax[0].semilogx(d["I_s"], d["mu_D_over_H_lambda"], "o-", ms=3, label=label)
        ax[1].loglog(d["I_s"], d["delta_e_norm"], "o-", ms=3, label=label)
    ax[0].axhline(1.0, color="k", ls=":", lw=1)
    ax[0].set_xlabel("I_s = (V/lambda) sqrt(M H / W)")
    ax[0].set_ylabel("mu_D / (H/lambda)")
    ax[0].set_title("dynamic friction: -> H/lambda as I_s -> 0 (any damping, any profile)", fontsize=9)
    ax[0].legend(fontsize=7)
    ax[0].grid(True, alpha=0.3)
    ax[1].set_xlabel("I_s")
    ax[1].set_ylabel("delta_e / (M V^2)")
    ax[1].set_title("velocity-fluctuation energy ~ M V^2 / I_s in the slow regime", fontsize=9)
    ax[1].grid(True, which="both", alpha=0.3)
    ax[1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(dst, dpi=110)
    print("wrote", dst)


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2:])
