#!/usr/bin/env python3
"""mu(gamma) and Phi(gamma) of a sheared pack (the paper's Fig. 1 analogue).

Usage: plot_shear.py SERIES.csv OUT.png [--transient G] [--title T]
SERIES.csv from `granular shear ... --series SERIES.csv`; --transient draws the end of the
transient reported by the JSON summary (strain_transient)."""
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
    ap.add_argument("series")
    ap.add_argument("out")
    ap.add_argument("--transient", type=float, default=None)
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    col = read(a.series)
    fig, ax = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    ax[0].plot(col["strain"], col["mu"], lw=0.6)
    ax[0].set_ylabel("mu = |sigma12| / sigma22")
    ax[1].plot(col["strain"], col["phi"], lw=0.8, color="C1")
    ax[1].set_ylabel("solid fraction Phi")
    ax[1].set_xlabel("shear strain gamma")
    for axx in ax:
        if a.transient is not None:
            axx.axvline(a.transient, color="k", ls=":", lw=1)
        axx.grid(alpha=0.3)
    if a.transient is not None:
        steady = [m for g, m in zip(col["strain"], col["mu"]) if g >= a.transient]
        if steady:
            mu = sum(steady) / len(steady)
            ax[0].axhline(mu, color="r", lw=1, label=f"steady mean {mu:.4f}")
            ax[0].legend(fontsize=8)
    ax[0].set_title(a.title or a.series, fontsize=9)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print("wrote", a.out)


if __name__ == "__main__":
    main()
