#!/usr/bin/env python3
"""The fail-strain calibration of procedure S from `granular static --json` outputs.

Usage: static_calibration.py DIR   (reads DIR/S_*.json, writes DIR/calibration.txt and prints it)
Per N and kappa, and per N over both kappas: mean, standard deviation and standard error of mu_stat
at each fail strain that the runs resolve (mu_stat_by_fail_strain, exact replays of the same runs);
shear-ordered samples (bond-order flag, paper Appendix) are counted apart. A plateau is where the
mean moves by less than its standard error between neighbouring fail strains."""
import glob
import json
import math
import os
import sys


def stats(xs):
    n = len(xs)
    if n == 0:
        return None
    m = sum(xs) / n
    sd = math.sqrt(sum((x - m) ** 2 for x in xs) / (n - 1)) if n > 1 else None
    return m, sd, (sd / math.sqrt(n) if sd is not None else None), n


def fmt(s):
    if s is None:
        return "%22s" % "-"
    m, sd, se, n = s
    if se is None:
        return "%8.4f (1 sample)    " % m
    return "%7.4f +- %.4f (n=%d)" % (m, se, n)


def main():
    d = sys.argv[1]
    runs = [json.load(open(f)) for f in sorted(glob.glob(os.path.join(d, "S_*.json")))]
    out = []
    out.append("# procedure S, creep law: mu_stat against the fail strain (mean +- standard error over packs)")
    out.append("# runs: %d; shear-ordered samples left out: %d" % (len(runs), sum(1 for r in runs if r.get("ordered"))))
    out.append("%6s %8s %5s %8s %8s %7s %8s %10s %8s" % ("N", "kappa", "seed", "mu_stat", "fail_at", "how", "strain",
                                                         "steps", "wall_s"))
    for r in runs:
        out.append("%6d %8.3g %5d %8.3f %8s %7s %8.3f %10d %8.0f%s" % (
            r["N"], r["kappa"], r["seed"], r["mu_stat"],
            "%.3f" % r["failed_tau"] if r["failed_tau"] is not None else "-", r.get("failure", "-"),
            r["largest_strain_at_an_equilibrated_tau"], r["steps"], r["wall_s"], "  ordered" if r.get("ordered") else ""))
    fails = sorted({c["fail_strain"] for r in runs for c in r["mu_stat_by_fail_strain"]})
    groups = {}
    for r in runs:
        if r.get("ordered"):
            continue
        groups.setdefault((r["N"], r["kappa"]), []).append(r)
        groups.setdefault((r["N"], "both"), []).append(r)
    out.append("")
    out.append("%6s %8s " % ("N", "kappa") + " ".join("%22s" % ("g_f = %g" % f) for f in fails))
    for (N, k) in sorted(groups, key=lambda t: (t[0], str(t[1]))):
        rs = groups[(N, k)]
        row = []
        for f in fails:
            xs = [c["mu_stat"] for r in rs for c in r["mu_stat_by_fail_strain"]
                  if c["fail_strain"] == f and c["mu_stat"] is not None]
            row.append(fmt(stats(xs) if len(xs) == len(rs) else None))
        out.append("%6d %8s " % (N, k if k == "both" else "%.3g" % k) + " ".join(row))
    text = "\n".join(out) + "\n"
    open(os.path.join(d, "calibration.txt"), "w").write(text)
    print(text, end="")


if __name__ == "__main__":
    main()
