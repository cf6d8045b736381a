#!/usr/bin/env python3
"""Analogues of the paper's Figures 2-10 and 14-17, drawn from our own outputs.

Usage: plot_paper_figures.py [--sweep-dir DIR] [--static-dir DIR] [--out-dir DIR]

--sweep-dir (default docs/data/sweep): output of scripts/validate_sweep.sh
    sweep_*.json (granular sweep --json), profiles_I*.csv (--series-dir with --profiles),
    size_N*_I*.json (granular shear --json at one I for several N)
--static-dir (default docs/data/static): output of scripts/validate_static.sh
    S_*.json (granular static --json, several runs) and S_*.csv (--table)
Each figure is drawn only when its inputs exist; the script lists what it drew and what it skipped."""
import argparse
import glob
import json
import math
import os
import random
import subprocess
import sys
import tempfile

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fl_csv import read_columns  # noqa: E402

drawn, skipped = [], []


def save(fig, out_dir, name):
    path = os.path.join(out_dir, name)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    drawn.append(path)


def load_sweep(sweep_dir):
    runs, fits = [], {}
    for f in sorted(glob.glob(os.path.join(sweep_dir, "sweep_*.json"))):
        j = json.load(open(f))
        runs += j["runs"]
        fits[(j["runs"][0]["N"], j["runs"][0]["kappa"])] = j["fits"]
    return sorted(runs, key=lambda r: r["I"]), fits


# the paper's Table III (N = 1372, kappa1) and its fits (N = 4000, kappa1; Tables V, VI)
PAPER_TABLE3 = {"mu": {3.2e-4: 0.1209, 3.2e-3: 0.1457, 3.2e-2: 0.2123},
                "phi": {3.2e-4: 0.6365, 3.2e-3: 0.6322, 3.2e-2: 0.6197}}
PAPER_FIT = {"mu": lambda x: 0.101 + 0.40 * x ** 0.38, "phi": lambda x: 1.0 / (1.0 / 0.6398 + 0.1786 * x ** 0.39)}


def controlled(r):
    """False where the sigma_22 control failed (mean sigma_22 off P by more than 5 %): not plotted as data."""
    return r.get("sigma22") is None or abs(r["sigma22"] - 1.0) < 0.05


def versus_I(runs, fits, key, err, ylabel, name, out_dir, logy=False, fit=None, title=""):
    groups = {}
    for r in runs:
        if r.get(key) is not None:
            groups.setdefault((r["N"], r["kappa"]), []).append(r)
    if not groups:
        skipped.append(name + " (no sweep data)")
        return
    fig, ax = plt.subplots(figsize=(6, 4.2))
    for (N, kappa), rs in groups.items():
        I = [r["I"] for r in rs]
        y = [r[key] for r in rs]
        e = [r[err] if err and r.get(err) is not None else 0 for r in rs]
        ok = [controlled(r) for r in rs]
        ax.errorbar([x for x, k in zip(I, ok) if k], [v for v, k in zip(y, ok) if k],
                    yerr=[v for v, k in zip(e, ok) if k], fmt="o", ms=4, capsize=2,
                    label="ours, N = %d, kappa = %.2g" % (N, kappa))
        if not all(ok):
            ax.plot([x for x, k in zip(I, ok) if not k], [v for v, k in zip(y, ok) if not k], "x", color="r",
                    label="sigma22 control failed (excluded)")
        fp = fits.get((N, kappa), {})
        if fit and all(k in fp for k in fit[0]):
            xs = [10 ** (math.log10(min(I)) + k * (math.log10(max(I)) - math.log10(min(I))) / 100) for k in range(101)]
            ax.plot(xs, [fit[1](fp, x) for x in xs], "-", lw=1, label="fit on I <= 0.01 (%s)" % fit[2])
    if key in PAPER_TABLE3:
        t = PAPER_TABLE3[key]
        ax.plot(list(t), list(t.values()), "s", mfc="none", color="gray", label="paper Table III (N = 1372)")
        xs = [10 ** (-5 + 4 * k / 100) for k in range(101)]
        ax.plot(xs, [PAPER_FIT[key](x) for x in xs], "--", color="gray", lw=0.8, label="paper fit (N = 4000)")
    ax.set_xscale("log")
    if logy:
        ax.set_yscale("log")
    ax.set_xlabel("inertial number I")
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    save(fig, out_dir, name)


def profiles(sweep_dir, out_dir):
    files = sorted(glob.glob(os.path.join(sweep_dir, "profiles_I*.csv")),
                   key=lambda f: -float(os.path.basename(f)[len("profiles_I"):-4]))
    if not files:
        skipped.append("fig03/fig04 (no profiles_I*.csv)")
        return
    rng = random.Random(1)
    fig, axs = plt.subplots(len(files), 1, figsize=(5.5, 2.6 * len(files)), squeeze=False)
    lowest = None
    for ax, f in zip(axs[:, 0], files):
        I = float(os.path.basename(f)[len("profiles_I"):-4])
        c = read_columns(f)
        K = len([k for k in c if k.startswith("v1_")])
        n = len(c["strain"])
        for i in sorted(rng.sample(range(n // 3, n), 2)):  # two random times in the steady part
            L2 = c["L2"][i]
            x2 = [(k + 0.5) / K for k in range(K)]
            v = [c["v1_%d" % k][i] / (I * L2) for k in range(K)]
            ax.plot(v, x2, "o-", ms=3, label="strain %.3f" % c["strain"][i])
        ax.plot([0, 1], [0, 1], "k:", lw=1, label="affine")
        ax.set_title("I = %.2g" % I, fontsize=9)
        ax.set_xlabel("v1 / (gdot L2)")
        ax.set_ylabel("x2 / L2")
        ax.legend(fontsize=7)
        lowest = (I, c, K)
    save(fig, out_dir, "fig03_velocity_profiles.png")
    # Fig. 4: after the most localised instant of the lowest I, averages over growing strain windows
    I, c, K = lowest
    n = len(c["strain"])

    def deviation(i):
        return sum((c["v1_%d" % k][i] / (I * c["L2"][i]) - (k + 0.5) / K) ** 2 for k in range(K))
    i0 = max(range(n // 3, n), key=deviation)
    fig, ax = plt.subplots(figsize=(5.5, 4))
    ds = c["strain"][1] - c["strain"][0] if n > 1 else 1e-3
    for w, st in ((0.004, ":"), (0.02, "--"), (0.1, "-")):
        m = max(1, int(round(w / ds)))
        rows = range(i0, min(n, i0 + m))
        v = [sum(c["v1_%d" % k][i] / (I * c["L2"][i]) for i in rows) / len(rows) for k in range(K)]
        ax.plot(v, [(k + 0.5) / K for k in range(K)], st, label="window %.3g (%d samples)" % (w, len(rows)))
    ax.plot([0, 1], [0, 1], "k:", lw=0.8)
    ax.set_title("I = %.2g: averages after the most localised instant (strain %.3f)" % (I, c["strain"][i0]), fontsize=9)
    ax.set_xlabel("v1 / (gdot L2)")
    ax.set_ylabel("x2 / L2")
    ax.legend(fontsize=8)
    save(fig, out_dir, "fig04_profile_windows.png")


def size_series(sweep_dir, runs, out_dir):
    """Figs. 6 and 8 from size_N*_I*.json plus the sweep run at the same I; of several I, the one
    with the most sizes where the sigma_22 control held."""
    groups = {}
    for f in glob.glob(os.path.join(sweep_dir, "size_N*_I*.json")):
        try:
            r = json.load(open(f))
        except ValueError:
            continue
        groups.setdefault((r["I"], r["kappa"]), []).append(r)
    if not groups:
        skipped.append("fig06/fig08 (no size_N*_I*.json)")
        return []
    for (I0, kappa), pts in groups.items():
        pts += [r for r in runs if abs(r["I"] - I0) < 1e-9 * I0 and r["kappa"] == kappa]
        bad = sorted(r["N"] for r in pts if not controlled(r))
        if bad:
            skipped.append("size series I = %g: N = %s (sigma22 control failed)" % (I0, bad))
    I0, kappa = max(groups, key=lambda k: sum(1 for r in groups[k] if controlled(r)))
    pts = sorted([r for r in groups[(I0, kappa)] if controlled(r)], key=lambda r: r["N"])
    if len(pts) < 2:
        skipped.append("fig06/fig08 (fewer than 2 sizes with a working sigma22 control)")
        return pts
    for key, name, lab in (("mu_rel_fluct", "fig06_dmu_vs_N.png", "Delta mu / mu*"),
                           ("phi_rel_fluct", "fig08_dphi_vs_N.png", "Delta Phi / Phi")):
        fig, ax = plt.subplots(figsize=(5.5, 4))
        N = [r["N"] for r in pts]
        y = [r[key] for r in pts]
        ax.loglog(N, y, "o", label="ours, I = %.2g, kappa = %.2g" % (I0, pts[0]["kappa"]))
        # reference slope N^{-1/2} (paper Eqs. 10, 12) through the largest N
        ax.loglog(N, [y[-1] * math.sqrt(N[-1] / n) for n in N], "k--", lw=1, label="N^(-1/2)")
        ax.set_xlabel("N")
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
        save(fig, out_dir, name)
    return pts


def static_figures(static_dir, sweep_fits, size_pts, out_dir):
    runs = []
    for f in glob.glob(os.path.join(static_dir, "S_*.json")):
        try:
            j = json.load(open(f))
        except ValueError:
            skipped.append("%s (not a complete JSON file: a run in progress?)" % f)
            continue
        runs += j["runs"] if "runs" in j else [j]
    if not runs:
        skipped.append("fig09/fig10 (no static runs)")
        return runs
    byN = {}
    for r in runs:
        if not r.get("ordered", False):  # shear-ordered samples (Appendix) are another material state
            byN.setdefault(r["N"], []).append(r["mu_stat"])
    Ns = sorted(byN)
    mean = [sum(byN[n]) / len(byN[n]) for n in Ns]
    sd = [math.sqrt(sum((x - m) ** 2 for x in byN[n]) / (len(byN[n]) - 1)) if len(byN[n]) > 1 else 0
          for n, m in zip(Ns, mean)]
    fig, ax = plt.subplots(figsize=(6, 4.2))
    ax.errorbar(Ns, mean, yerr=sd, fmt="o", capsize=3, label="ours: <mu_stat> +- std (procedure S, disordered)")
    ordered = [r for r in runs if r.get("ordered", False)]
    if ordered:
        ax.plot([r["N"] for r in ordered], [r["mu_stat"] for r in ordered], "^", color="C3",
                label="ours: shear-ordered samples (left out)")
    paper = {256: (0.246, 0.022), 500: (0.210, 0.007), 1372: (0.169, 0.004), 2048: (0.154, 0.004),
             2916: (0.145, 0.007), 4000: (0.136, 0.007), 8788: (0.122, 0.005)}
    ax.errorbar(list(paper), [v[0] for v in paper.values()], yerr=[v[1] for v in paper.values()], fmt="s", mfc="none",
                capsize=3, color="gray", label="paper Table IV")
    xs = [200 + 100 * k for k in range(90)]
    ax.plot(xs, [0.091 + 2.87 / math.sqrt(x) for x in xs], color="gray", lw=0.8, label="paper Eq. 13 fit")
    if size_pts:
        ax.plot([r["N"] for r in size_pts], [r["mu_top1"] for r in size_pts], "x", ms=8,
                label="ours: top 1 %% of mu, procedure D, I = %.2g" % size_pts[0]["I"])
    for fp in sweep_fits.values():
        if "mu0" in fp:
            ax.axhspan(fp["mu0"] - fp["mu0_err"], fp["mu0"] + fp["mu0_err"], color="C2", alpha=0.2,
                       label="ours: mu*_0 from the sweep fit")
    ax.set_xscale("log")
    ax.set_xlabel("N")
    ax.set_ylabel("mu")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    save(fig, out_dir, "fig09_mu_stat_vs_N.png")
    tables = glob.glob(os.path.join(static_dir, "S_*.csv"))
    if tables:
        ordered = {(r["seed"], r["N"]) for r in runs if r.get("ordered", False)}
        fig, axs = plt.subplots(1, 2 if ordered else 1, figsize=(11 if ordered else 6, 4.2), squeeze=False)
        for t in tables:
            c = read_columns(t)
            keys = sorted(set(zip(c["sample"], c["N"])))
            for seed, N in keys:
                idx = [i for i in range(len(c["tau"])) if c["sample"][i] == seed and c["N"][i] == N]
                ax = axs[0, 1] if (int(seed), int(N)) in ordered else axs[0, 0]
                ax.plot([c["tau"][i] for i in idx], [c["phi"][i] for i in idx], ".-", lw=0.8,
                        label="N = %d, seed %d" % (N, seed))
        axs[0, 0].set_title("disordered samples", fontsize=9)
        if ordered:
            axs[0, 1].set_title("shear-ordered samples (Appendix)", fontsize=9)
        for ax in axs[0]:
            ax.set_xlabel("tau / P")
            ax.set_ylabel("Phi")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=6, ncol=2)
        save(fig, out_dir, "fig10_phi_vs_tau.png")
    return runs


def force_distributions(runs, static_runs, out_dir):
    fig, ax = plt.subplots(figsize=(6, 4.2))
    n = 0
    for r in runs:
        if "pf" in r and controlled(r):
            w = r["pf_bin_width"]
            ax.semilogy([(k + 0.5) * w for k in range(len(r["pf"]))], [max(p, 1e-6) for p in r["pf"]], ".-",
                        label="D, I = %.2g" % r["I"])
            n += 1
    disordered = sorted((r for r in static_runs if not r.get("ordered", False)), key=lambda r: -r["N"])
    for r in disordered[:1]:  # the largest disordered S sample
        if "pf_at_tau_max" in r:
            w = r["pf_bin_width"]
            ax.semilogy([(k + 0.5) * w for k in range(len(r["pf_at_tau_max"]))],
                        [max(p, 1e-6) for p in r["pf_at_tau_max"]], "k-", lw=1.5,
                        label="S at tau_max, N = %d" % r["N"])
            n += 1
    if not n:
        plt.close(fig)
        skipped.append("fig15 (no p(f) data)")
        return
    ax.set_ylim(1e-4, 2)
    ax.set_xlabel("f = F_N / <F_N>")
    ax.set_ylabel("p(f)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    save(fig, out_dir, "fig15_force_distribution.png")


def crystal(static_dir, static_runs, out_dir, granular):
    """Fig. 17 analogue: the most ordered small S sample at tau_max, grains coloured by local Q6."""
    cands = []
    for r in static_runs:
        bo = r.get("bond_order_tau_max")
        if bo is None:
            continue
        name = "O_N%d_k%s_s%d.tau_max.cfg" % (r["N"], ("%.1e" % r["kappa"]).replace("e+0", "e"), r["seed"])
        path = os.path.join(static_dir, name)
        if os.path.exists(path):
            cands.append((bo["fcc_fraction"] + bo["hcp_fraction"], r, path))
    if not cands or not os.path.exists(granular):
        skipped.append("fig17 (no tau_max states with bond order, or no granular binary)")
        return
    frac, r, path = max(cands, key=lambda c: (c[1]["N"] == min(x[1]["N"] for x in cands), c[0]))
    with tempfile.TemporaryDirectory() as t:
        g = os.path.join(t, "grains.csv")
        subprocess.run([granular, "analyze", path, "--bond-order", "--grains", g, "--json"], check=True,
                       stdout=subprocess.DEVNULL)
        c = read_columns(g)
    fig, ax = plt.subplots(1, 2, figsize=(10, 4.6))
    for a, (u, v) in zip(ax, (("x1", "x2"), ("x1", "x3"))):
        sc = a.scatter(c[u], c[v], c=c["Q6"], s=60, cmap="viridis", vmin=0.25, vmax=0.6, edgecolors="k", linewidths=0.3)
        a.set_xlabel(u)
        a.set_ylabel(v)
        a.set_aspect("equal")
    fig.colorbar(sc, ax=ax, label="local Q6 (fcc 0.574, hcp 0.485)")
    fig.suptitle("procedure S, N = %d, kappa = %.2g, seed %d at tau_max: fcc + hcp-like fraction %.2f (%s)"
                 % (r["N"], r["kappa"], r["seed"], frac, "ordered" if frac > 0.3 else "not ordered"), fontsize=9)
    path = os.path.join(out_dir, "fig17_bond_order.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    drawn.append(path)


def main():
    here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sweep-dir", default=os.path.join(here, "docs", "data", "sweep"))
    ap.add_argument("--static-dir", default=os.path.join(here, "docs", "data", "static"))
    ap.add_argument("--out-dir", default=os.path.join(here, "docs", "figures"))
    ap.add_argument("--granular", default=os.path.join(here, "build", "granular", "granular"))
    a = ap.parse_args()
    os.makedirs(a.out_dir, exist_ok=True)
    runs, fits = load_sweep(a.sweep_dir)
    pw = (("mu0", "c", "alpha"), lambda p, x: p["mu0"] + p["c"] * x ** p["alpha"], "Eq. 8")
    ph = (("phi0", "e", "nu"), lambda p, x: 1.0 / (1.0 / p["phi0"] + p["e"] * x ** p["nu"]), "Eq. 11")
    versus_I(runs, fits, "delta_e_norm", "delta_e_norm_err", "delta e_c / (m a^2 gdot^2)", "fig02_delta_e_vs_I.png",
             a.out_dir, logy=True, title="kinetic energy of the velocity fluctuations (Eq. 6)")
    profiles(a.sweep_dir, a.out_dir)
    versus_I(runs, fits, "mu", "mu_err", "mu* = <|sigma12| / sigma22>", "fig05_mu_vs_I.png", a.out_dir, fit=pw)
    size_pts = size_series(a.sweep_dir, runs, a.out_dir)
    versus_I(runs, fits, "phi", "phi_err", "Phi", "fig07_phi_vs_I.png", a.out_dir, fit=ph)
    static_runs = static_figures(a.static_dir, fits, size_pts, a.out_dir)
    versus_I(runs, fits, "z", "z_err", "coordination number z", "fig14_z_vs_I.png", a.out_dir)
    force_distributions(runs, static_runs, a.out_dir)
    versus_I(runs, fits, "F12", None, "fabric F12", "fig16_F12_vs_I.png", a.out_dir)
    crystal(a.static_dir, static_runs, a.out_dir, a.granular)
    for p in drawn:
        print("drew", os.path.relpath(p))
    for s in skipped:
        print("skipped", s)


if __name__ == "__main__":
    main()
