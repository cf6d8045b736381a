#!/usr/bin/env python3
"""Draw a procedure-S staircase: shear strain gamma and solid fraction Phi against tau / P.

Usage: plot_static.py S_256.csv OUT.png [--mu-star 0.100]
       plot_static.py S_256.csv --between-jumps [--jump 1e-3]
S_256.csv from `granular static --table`. The staircase of gamma(tau) shows the elastic stretches
and the jumps (rearrangements); Phi(tau) shows whether the pack dilates (paper Figs. 9 and 10).
--between-jumps prints, instead of drawing, how Phi changes at the tau steps without a jump (the
strain at that tau below --jump) and at the jumps (Tutorial 4, Question 3).
"""
import argparse
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from fl_csv import read_columns  # noqa: E402


def between_jumps(c, jump):
    """Phi's change at each equilibrated tau step, split by whether the step was a jump."""
    calm, jumps = [], []
    for s in sorted(set(c["sample"])):
        idx = [i for i, v in enumerate(c["sample"]) if v == s and c["equilibrium"][i] > 0.5]
        for i, j in zip(idx, idx[1:]):
            (jumps if abs(c["strain_at_tau"][j]) > jump else calm).append(c["phi"][j] - c["phi"][i])
    fell = sum(d < 0 for d in calm)
    big = max((abs(d) for d in calm), default=0)
    print(f"steps without a jump: {len(calm)}; Phi fell in {fell} of them, by at most {big:.1e}")
    print(f"jumps: {len(jumps)}; Phi rose in {sum(d > 0 for d in jumps)}, fell in {sum(d < 0 for d in jumps)}; "
          f"largest change {max((abs(d) for d in jumps), default=0):.1e}")
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("table")
    ap.add_argument("out", nargs="?")
    ap.add_argument("--between-jumps", action="store_true", help="print Phi's changes between and at the jumps; draw nothing")
    ap.add_argument("--jump", type=float, default=1e-3, help="a tau step whose strain exceeds this is a jump")
    ap.add_argument("--mu-star", type=float, default=0.100, help="the paper's mu*_0 (procedure D, I -> 0), drawn for comparison")
    a = ap.parse_args()
    c = read_columns(a.table)
    if a.between_jumps:
        return between_jumps(c, a.jump)
    if not a.out:
        ap.error("OUT.png is needed unless --between-jumps")
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(6, 6), sharex=True)
    for s in sorted(set(c["sample"])):
        idx = [i for i, v in enumerate(c["sample"]) if v == s]
        tau = [c["tau"][i] for i in idx]
        eq = [c["equilibrium"][i] > 0.5 for i in idx]
        ax1.step([t for t, e in zip(tau, eq) if e], [c["gamma"][i] for i, e in zip(idx, eq) if e], where="post",
                 label=f"sample {int(s)}, N = {int(c['N'][idx[0]])}")
        ax2.plot([t for t, e in zip(tau, eq) if e], [c["phi"][i] for i, e in zip(idx, eq) if e], ".-")
    for ax in (ax1, ax2):
        ax.axvline(a.mu_star, color="gray", ls="--", lw=0.8)
    ax1.set_ylabel("shear strain γ")
    ax1.set_title("procedure S: γ(τ) and Φ(τ) (dashed: the paper's μ*₀ = %.3f)" % a.mu_star, fontsize=9)
    ax1.legend(fontsize=8)
    ax2.set_ylabel("solid fraction Φ")
    ax2.set_xlabel("τ / P")
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    sys.exit(main())
