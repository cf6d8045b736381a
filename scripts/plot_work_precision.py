#!/usr/bin/env python3
"""Draw the integration layer's work-precision diagram (wall time vs global error, log-log).
Usage: plot_work_precision.py work_precision.csv docs/work_precision.png"""
import csv
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

METHODS = ["verlet", "rk4", "cvode-adams", "cvode-bdf", "arkode-erk"]
PROBLEMS = ["harmonic oscillator, 10 periods (final-state error)",
            "bouncing ball e = 0.8, 20 impacts (worst impact-time error)"]


def main(src, dst):
    rows = []
    with open(src) as f:
        r = csv.reader(f)
        next(r)
        for row in r:
            rows.append([float(v) for v in row])
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for p, ax in enumerate(axes):
        for m, name in enumerate(METHODS):
            pts = [(w, e) for (pp, mm, s, w, n, e) in rows if pp == p and mm == m and e == e and e > 0]
            if pts:
                ax.loglog([e for w, e in pts], [w for w, e in pts], "o-", label=name, ms=4)
        ax.set_xlabel("global error")
        ax.set_ylabel("wall time per run [s]")
        ax.set_title(PROBLEMS[p], fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(dst, dpi=110)
    print("wrote", dst)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
