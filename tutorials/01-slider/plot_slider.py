#!/usr/bin/env python3
"""Draw a slider run: trajectory (x, y vs t), piston force, and mu_D(I_s) against H/lambda and mu_S.

Usage: plot_slider.py TRAJECTORY.csv SWEEP.csv OUT.png [--H 0.1 --lambda 1 --muS 0.314159]
TRAJECTORY.csv from `slider --timeseries`, SWEEP.csv from `slider --sweep-I ... --sweep-out`.
"""
import argparse

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from fl_csv import read_columns as read  # noqa: E402




def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("trajectory")
    ap.add_argument("sweep")
    ap.add_argument("out")
    ap.add_argument("--H", type=float, default=0.1)
    ap.add_argument("--lambda", dest="lam", type=float, default=1.0)
    ap.add_argument("--muS", type=float, default=None, help="static friction (default: pi H / lambda, sine)")
    ap.add_argument("--title", default="sine profile")
    a = ap.parse_args()
    tr, sw = read(a.trajectory), read(a.sweep)
    muS = a.muS if a.muS is not None else 3.141592653589793 * a.H / a.lam
    same = abs(muS - a.H / a.lam) < 1e-9 * max(1.0, muS)  # the sawtooth: mu_S = H/lambda, one line for both

    fig, ax = plt.subplots(1, 3, figsize=(15, 4.2))
    ax[0].plot(tr["t"], tr["x"], label="x (object)")
    ax[0].plot(tr["t"], tr["x_piston"], "--", label="x (piston)")
    ax0b = ax[0].twinx()
    ax0b.plot(tr["t"], tr["y"], color="C2", label="y (height)")
    ax0b.set_ylabel("height y", color="C2")
    ax[0].set_xlabel("t")
    ax[0].set_ylabel("horizontal position x")
    ax[0].legend(loc="upper left", fontsize=8)
    ax[0].set_title("trajectory: pushed up, then falls to the next valley" if same else
                    "trajectory: pushed up, runs ahead downhill, waits in the valley", fontsize=9)

    ax[1].plot(tr["x_piston"], tr["F_piston"], label="piston force F_p")
    if same:
        ax[1].axhline(muS, color="r", ls=":", label="mu_S = H/lambda (constant slope)")
    else:
        ax[1].axhline(a.H / a.lam, color="k", ls=":", label="H/lambda (mean, slow limit)")
        ax[1].axhline(muS, color="r", ls=":", label="mu_S = max slope")
    ax[1].set_xlabel("piston position (distance pushed)")
    ax[1].set_ylabel("F_p / W")
    ax[1].legend(fontsize=8)
    ax[1].set_title("piston force: ~H/lambda (plus drag) on the slope, zero during the drop" if same else
                    "piston force: peaks near mu_S (plus viscous drag), zero while the object runs ahead", fontsize=9)

    ax[2].semilogx(sw["I_s"], sw["mu_D"], "o-", label="mu_D (this code)")
    if same:
        ax[2].axhline(muS, color="r", ls=":", label="mu_S = H/lambda")
    else:
        ax[2].axhline(a.H / a.lam, color="k", ls=":", label="H/lambda")
        ax[2].axhline(muS, color="r", ls=":", label="mu_S")
    ax[2].set_xlabel("I_s = (V/lambda) sqrt(M H / W)")
    ax[2].set_ylabel("dynamic friction mu_D")
    ax[2].legend(fontsize=8)
    ax[2].set_title("mu_D -> H/lambda = mu_S as I_s -> 0" if same else "mu_D -> H/lambda < mu_S as I_s -> 0", fontsize=9)
    fig.suptitle(a.title)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print("wrote", a.out)


if __name__ == "__main__":
    main()
