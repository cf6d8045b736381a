#!/usr/bin/env python3
"""Draw a slice of a bead pack and its contact network (tutorial 2).

Usage: plot_pack.py GRAINS.csv CONTACTS.csv OUT.png [--slab 1.0]
GRAINS.csv and CONTACTS.csv from `granular analyze pack.cfg --grains G.csv --contacts C.csv`.
Left: grains cut by the plane x3 = L3/2 (circles of the cut radius), rattlers in red; the pack's other
rattlers (off the slice, a few per cent of the grains) as red crosses at their x1, x2, so they show.
Right: the force network of a slab of thickness --slab around that plane, line width ~ force.
"""
import argparse
import math

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.patches import Circle
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from fl_csv import read_columns as read  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("grains")
    ap.add_argument("contacts")
    ap.add_argument("out")
    ap.add_argument("--slab", type=float, default=1.0)
    a = ap.parse_args()
    g, c = read(a.grains), read(a.contacts)
    z0 = 0.5 * (min(g["x3"]) + max(g["x3"]))
    fig, ax = plt.subplots(1, 2, figsize=(12, 6.6))
    in_slice = rattlers = 0
    for x, y, z, rat in zip(g["x1"], g["x2"], g["x3"], g["rattler"]):
        dz = abs(z - z0)
        rattlers += bool(rat)
        if dz < 0.5:
            rc = math.sqrt(0.25 - dz * dz)
            in_slice += bool(rat)
            ax[0].add_patch(Circle((x, y), rc, fc="tab:red" if rat else "tab:blue", ec="k", lw=0.3, alpha=0.8))
        elif rat:
            ax[0].plot([x], [y], "x", color="tab:red", ms=7, mew=2)
    ax[0].set_aspect("equal")
    ax[0].autoscale_view()
    ax[0].set_title(f"slice x3 = L3/2; rattlers (red): {in_slice} here,\n"
                    f"{rattlers - in_slice} more off the slice (x), of {len(g['x1'])} grains", fontsize=10)
    fmean = sum(f for f in c["force"] if f > 0) / max(1, sum(1 for f in c["force"] if f > 0))
    for xi, yi, zi, xj, yj, zj, f in zip(c["x1_i"], c["x2_i"], c["x3_i"], c["x1_j"], c["x2_j"], c["x3_j"], c["force"]):
        if f > 0 and abs(0.5 * (zi + zj) - z0) < 0.5 * a.slab:
            ax[1].plot([xi, xj], [yi, yj], "k-", lw=1.5 * f / fmean, solid_capstyle="round")
    ax[1].set_aspect("equal")
    ax[1].set_title("force network of the slab\n(line width ~ normal force / mean force)", fontsize=10)
    for axx in ax:
        axx.set_xlabel("x1 [a]")
        axx.set_ylabel("x2 [a]")
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print("wrote", a.out)


if __name__ == "__main__":
    main()
