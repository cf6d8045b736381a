#!/usr/bin/env python3
"""Convergence and work-precision of the shared integrators on the slider's soft contact.

Usage: plot_numerics.py REFERENCE.json RUN.json... OUT.png
Each JSON is one `slider --method soft ... --json` run (the first: a tight-tolerance reference).
Prints, per integrator, the energy-balance error |residual| at each dt, the observed order
log2(error(2 dt) / error(dt)) and the cost (right-hand-side evaluations, wall time), then draws
error against dt and wall time against error (a work-precision diagram).
"""
import json
import math
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    ref = json.load(open(argv[0]))
    runs = [json.load(open(p)) for p in argv[1:-1]]
    out = argv[-1]
    by = {}
    for r in runs:
        by.setdefault(r["integrator"], []).append(r)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
    print(f"reference: {ref['integrator']}, mu_D = {ref['mu_D']:.10f}, |energy residual| = {abs(ref['energy_residual']):.2e}")
    print(f"{'integrator':>10} {'dt':>9} {'|residual|':>11} {'order':>6} {'|mu_D-ref|':>11} {'rhs evals':>10} {'wall s':>8}")
    for name, rs in sorted(by.items()):
        rs.sort(key=lambda r: -r["dt"])
        dts = [r["dt"] for r in rs]
        err = [abs(r["energy_residual"]) for r in rs]
        for k, r in enumerate(rs):
            order = ""
            if k > 0 and err[k] > 0 and abs(dts[k - 1] / dts[k] - 2) < 1e-6:
                order = f"{math.log2(err[k - 1] / err[k]):.2f}"
            print(f"{name:>10} {r['dt']:9.2e} {err[k]:11.3e} {order:>6} {abs(r['mu_D'] - ref['mu_D']):11.2e} "
                  f"{r['rhs_evals']:10d} {r['wall_s']:8.3f}")
        a1.loglog(dts, err, "o-", label=name)
        a2.loglog(err, [r["wall_s"] for r in rs], "o-", label=name)
    d = sorted({r["dt"] for r in runs})
    e0 = max(abs(r["energy_residual"]) for r in runs)
    for p, ls in ((2, ":"), (4, "--")):
        a1.loglog(d, [e0 * (x / d[-1]) ** p for x in d], "k" + ls, lw=0.8, label=f"slope {p}")
    a1.set_xlabel("time step dt")
    a1.set_ylabel("|energy-balance residual| (relative)")
    a1.set_title("convergence: error against dt", fontsize=9)
    a1.legend(fontsize=8)
    a2.set_xlabel("|energy-balance residual|")
    a2.set_ylabel("wall time [s]")
    a2.set_title("work-precision: cost of an accuracy", fontsize=9)
    a2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print("wrote", out)


if __name__ == "__main__":
    main(sys.argv[1:])
