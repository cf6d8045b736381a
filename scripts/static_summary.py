#!/usr/bin/env python3
"""Tables of `granular static --json` outputs (one run or several, from one or more files).

Usage: static_summary.py S1.json [S2.json ...]
One line per run; then per N, over the samples not flagged 'ordered' (shear-induced crystals,
paper Appendix; they are counted apart): mean, standard deviation (Table VI's Delta mu_stat) and
standard error of mu_stat, mean Phi_iso and Phi at tau_max with the mean change; then the fit of
Eq. 14, mu_stat = mu_inf + d N^-1/2, weighted by the standard errors (the same weighted least
squares as `granular static`'s own fit, repeated here over several files)."""
import json
import math
import sys


def runs_of(path):
    j = json.load(open(path))
    return j["runs"] if "runs" in j else [j]


def main():
    runs = [r for p in sys.argv[1:] for r in runs_of(p)]
    print("%6s %8s %5s %8s %9s %9s %9s %6s %7s %10s %8s" % ("N", "kappa", "seed", "mu_stat", "phi_iso", "phi_max",
          "gamma_max", "z_max", "ordered", "steps", "wall_s"))
    for r in runs:
        print("%6d %8.3g %5d %8.3f %9.5f %9.5f %9.4f %6.3f %7s %10d %8.0f" % (r["N"], r["kappa"], r["seed"], r["mu_stat"],
              r["phi_iso"], r["phi_at_tau_max"], r["gamma_at_tau_max"], r["z_at_tau_max"], r.get("ordered", "-"),
              r["steps"], r["wall_s"]))
    byN = {}
    for r in runs:
        if not r.get("ordered", False):
            byN.setdefault(r["N"], []).append(r)
    n_ordered = sum(1 for r in runs if r.get("ordered", False))
    Ns, ys, es = [], [], []
    for N in sorted(byN):
        rs = byN[N]
        mu = [r["mu_stat"] for r in rs]
        m = sum(mu) / len(mu)
        sd = math.sqrt(sum((x - m) ** 2 for x in mu) / (len(mu) - 1)) if len(mu) > 1 else float("nan")
        dphi = [r["phi_at_tau_max"] - r["phi_iso"] for r in rs]
        dm = sum(dphi) / len(dphi)
        dsd = math.sqrt(sum((x - dm) ** 2 for x in dphi) / (len(dphi) - 1)) if len(dphi) > 1 else float("nan")
        print("N = %d (%d samples): <mu_stat> = %.4f, std %.4f, sem %.4f; <phi_iso> = %.5f, <phi at tau_max> = %.5f, "
              "<change> = %+.5f +- %.5f" % (N, len(rs), m, sd, sd / math.sqrt(len(rs)),
                                           sum(r["phi_iso"] for r in rs) / len(rs),
                                           sum(r["phi_at_tau_max"] for r in rs) / len(rs), dm, dsd / math.sqrt(len(rs))))
        if len(rs) > 1 and sd > 0:
            Ns.append(N)
            ys.append(m)
            es.append(sd / math.sqrt(len(rs)))
    if n_ordered:
        print("left out: %d ordered sample(s)" % n_ordered)
    if len(Ns) >= 2:
        # weighted least squares y = a + b u, u = N^-1/2, absolute errors es
        w = [1 / e ** 2 for e in es]
        u = [1 / math.sqrt(N) for N in Ns]
        S, Su, Sy = sum(w), sum(wi * ui for wi, ui in zip(w, u)), sum(wi * yi for wi, yi in zip(w, ys))
        Suu, Suy = sum(wi * ui * ui for wi, ui in zip(w, u)), sum(wi * ui * yi for wi, ui, yi in zip(w, u, ys))
        D = S * Suu - Su * Su
        b = (S * Suy - Su * Sy) / D
        a = (Suu * Sy - Su * Suy) / D
        chi2 = sum(wi * (yi - a - b * ui) ** 2 for wi, ui, yi in zip(w, u, ys))
        print("fit of Eq. 14 over N = %s: mu_inf = %.4f +- %.4f, d = %.3f +- %.3f (chi2 = %.2f, dof = %d)"
              % (",".join(map(str, Ns)), a, math.sqrt(Suu / D), b, math.sqrt(S / D), chi2, len(Ns) - 2))


if __name__ == "__main__":
    main()
