#!/usr/bin/env python3
"""Draw mu*(I) and Phi(I) of a sweep against the paper's fits (Eqs. 6 and 11, Tables IV and V).

Usage: plot_sweep.py SWEEP.csv OUT.png
SWEEP.csv from `granular sweep --out`. The paper's curves are for N = 4000 at the sweep's kappa
(the nearer of kappa1 = 3.9e4 and kappa2 = 8.4e3), fitted on I <= 0.01 (dashed beyond): the
figure to put next to the paper's Fig. 5 (and Fig. 7 for Phi).
"""
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "scripts"))
from fl_csv import read_columns  # noqa: E402


def main(argv):
    if len(argv) != 2:
        sys.exit(__doc__)
    c = read_columns(argv[0])
    paper = json.load(open(os.path.join(HERE, "..", "..", "docs", "data", "paper_values.json")))
    kappa = c["kappa"][0]
    near = lambda rows: min(rows, key=lambda r: abs(r["kappa"] - kappa))  # noqa: E731
    v, w = near(paper["table_IV"]["rows"]), near(paper["table_V"]["rows"])
    Is = sorted(c["I"])
    grid = [min(Is) * (max(Is) / min(Is)) ** (k / 100) for k in range(101)]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    a1.errorbar(c["I"], c["mu"], yerr=c["mu_err"], fmt="o", label=f"this sweep (N = {int(c['N'][0])})")
    a2.errorbar(c["I"], c["phi"], yerr=c["phi_err"], fmt="o", label=f"this sweep (N = {int(c['N'][0])})")
    labelled = False
    for lo, hi, ls in ((0, 0.01, "-"), (0.01, 1, "--")):
        g = [x for x in grid if lo < x <= hi]
        if len(g) < 2:
            continue
        tag = "" if ls == "-" else " (extrapolated)"
        a1.semilogx(g, [v["mu0"] + v["c"] * x ** v["alpha"] for x in g], "k" + ls, lw=1,
                    label=None if labelled else f"paper Eq. 6, κ = {v['kappa']:.2g}{tag}")
        a2.semilogx(g, [1 / (1 / w["phi0"] + w["e"] * x ** w["nu"]) for x in g], "k" + ls, lw=1,
                    label=None if labelled else f"paper Eq. 11, κ = {w['kappa']:.2g}{tag}")
        labelled = True
    a1.set_xscale("log"); a2.set_xscale("log")
    a1.set_xlabel("inertial number I"); a1.set_ylabel("μ* = ⟨σ12⟩/P"); a1.legend(fontsize=8)
    a2.set_xlabel("inertial number I"); a2.set_ylabel("solid fraction Φ"); a2.legend(fontsize=8)
    a1.set_title("friction grows with I (dashed: the fit extrapolated)", fontsize=9)
    a2.set_title("no dilatancy as I → 0, dilation with I", fontsize=9)
    fig.tight_layout()
    fig.savefig(argv[1], dpi=110)
    print("wrote", argv[1])


if __name__ == "__main__":
    main(sys.argv[1:])
