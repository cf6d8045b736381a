#!/usr/bin/env python3
"""Analogues of the paper's Figures 2-10 and 14-17, drawn from our own outputs.

Usage: plot_paper_figures.py [--sweep-dir DIR] [--static-dir DIR] [--out-dir DIR] [--granular PATH]

From the current protocol (inertial sigma_22 law, creep shear law), merged by `granular fit`:
    Fig. 1       |sigma12| and sigma22 against strain at I = 3.2e-5, N = 4000, kappa1 (a checkpoint's samples
                 while the run is in progress): the campaign's time
                 series (docs/data/campaign_table3/D_N4000_k39000_s*_I3.2e-05.series.csv) once a run finished
    Figs. 5, 7   mu*(I), Phi(I): docs/data/campaign_fits (kappa2), campaign_table3 (kappa1, N = 4000), cell
                 (N = 1372, both kappa), with our Eq. 6 / 11 fits where a group has enough points, the
                 paper's Table III points and its Tables IV, V curves (docs/data/paper_values.json)
    Figs. 6, 8   Delta mu / mu*, Delta Phi / Phi against N at each I run at two sizes, with Table III's
    Fig. 9       <mu_stat>(N): docs/data/static_creep (g_f = 0.5, and g_f = 2 from the fail2 runs), Table VI,
                 Eq. 14 (the paper's and ours), D's mu*,100 at the lowest I per N, the paper's mu*_0
    Fig. 10      Phi(tau) of the largest-N procedure-S samples of docs/data/static_creep
From the earlier sweep (--sweep-dir, default docs/data/sweep: scripts/validate_sweep.sh, first-order
sigma_22 law, I <= 1e-2 where that law held): Figs. 2, 3, 4, 12, 13, 14; Fig. 15 from --static-dir
(default docs/data/static, the ordered N = 256 sample).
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
import fit_summary  # noqa: E402  (granular fit on the campaigns' folders, the default-protocol groups)

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
PV = json.load(open(os.path.join(HERE, "docs", "data", "paper_values.json")))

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


def controlled(r):
    """False where the sigma_22 control failed (mean sigma_22 off P by more than 5 %): not plotted as data."""
    return r.get("sigma22") is None or abs(r["sigma22"] - 1.0) < 0.05


def versus_I(runs, fits, key, err, ylabel, name, out_dir, logy=False, fit=None, title=""):
    """The earlier sweep's observables against I (Figs. 2, 12, 14)."""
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


def checkpoint_series(path):
    """strain, s22, s12 of a procedure-D checkpoint's samples (FILE.cfg.samples: hex floats in the
    order of its `fields` line; files written before that line existed have the first six of them
    in this order: strain t s11 s22 s33 s12)."""
    fields = ["strain", "t", "s11", "s22", "s33", "s12"]
    c = {k: [] for k in ("strain", "sigma22", "sigma12")}
    v1 = {"s22": "sigma22", "s12": "sigma12"}  # format v1's names
    with open(path) as f:
        for line in f:
            if line.startswith("fields "):
                fields = line.split()[1:]
                continue
            if not line.strip() or line.startswith("#") or line[0].isalpha():  # header and key lines (start_step, ...)
                continue
            v = dict(zip((v1.get(k, k) for k in fields), line.split()))
            for k in c:
                c[k].append(float.fromhex(v[k]))
    return {"strain": c["strain"], "sigma22": c["sigma22"], "sigma12": c["sigma12"]}


def transient_series(out_dir):
    """Fig. 1: |sigma12| (left) and sigma22 (right) against the strain of one slow N = 4000 kappa1 run;
    while no such run has finished, from the samples of the furthest-sheared checkpoint (in progress)."""
    folder = os.path.join(HERE, "docs", "data", "campaign_table3")
    files = sorted(glob.glob(os.path.join(folder, "D_N4000_k39000_s*_I3.2e-05.series.csv")))
    if files:
        c, what = read_columns(files[0]), os.path.basename(files[0])
    else:
        cks = sorted(glob.glob(os.path.join(folder, "ck_D_N4000_k39000_s*_I3.2e-05.cfg.samples")))
        if not cks:
            skipped.append("fig01 (no I = 3.2e-5, N = 4000 run with its series, nor a checkpoint of one, yet)")
            return
        runs = [(checkpoint_series(f), f) for f in cks]
        c, f = max(runs, key=lambda r: r[0]["strain"][-1] if r[0]["strain"] else 0)
        if not c["strain"]:
            skipped.append("fig01 (the checkpoints hold no samples yet)")
            return
        what = "run in progress: %s, strain 0-%.2f" % (os.path.basename(f), c["strain"][-1])
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.plot(c["strain"], [abs(x) for x in c["sigma12"]], "k-", lw=0.6)
    ax.set_xlabel("strain gamma")
    ax.set_ylabel("|sigma12| / P")
    ax2 = ax.twinx()
    ax2.plot(c["strain"], c["sigma22"], "r-", lw=0.6)
    ax2.set_ylabel("sigma22 / P", color="r")
    ax.set_title("I = 3.2e-5, kappa1, zeta = 0.98, N = 4000\n(%s)" % what, fontsize=8)
    save(fig, out_dir, "fig01_stress_vs_strain.png")


def campaign_groups(g):
    """{(N, kappa): default-protocol group of `granular fit`} over the current-protocol folders."""
    out = {}
    for folder, N, kappa, fitted in fit_summary.DATASETS:
        if not fitted or not any(f.startswith("D_") and f.endswith(".json") for f in os.listdir(os.path.join(HERE, folder))):
            continue
        v, p = fit_summary.paper_row(PV["table_IV"], kappa), fit_summary.paper_row(PV["table_V"], kappa)
        grp = fit_summary.default_group(fit_summary.run_fit(g, folder, v, p), N, kappa)
        if grp:
            out[(N, kappa)] = grp
    return out


def versus_I_campaigns(groups, key, name, ylabel, out_dir):
    if not groups:
        skipped.append(name + " (no campaign results)")
        return
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    xs = [10 ** (-5.2 + 3.3 * k / 100) for k in range(101)]
    for (N, kappa), grp in sorted(groups.items()):
        pts = grp["points"]
        ax.errorbar([q["I"] for q in pts], [q[key] for q in pts], yerr=[q[key + "_err"] for q in pts], fmt="o", ms=4,
                    capsize=2, label="ours, N = %d, kappa = %.2g (%s packs)" % (N, kappa, "/".join(sorted({str(q["packs"]) for q in pts}))))
        f = grp["eq6" if key == "mu" else "eq11"]["free"]
        if "note" not in f:
            fx = [x for x in xs if x <= 0.01]
            if key == "mu":
                ax.plot(fx, [f["mu0"] + f["c"] * x ** f["alpha"] for x in fx], "-", lw=1,
                        label="our Eq. 6 fit, N = %d, kappa = %.2g" % (N, kappa))
            else:
                ax.plot(fx, [1 / (1 / f["phi0"] + f["e"] * x ** f["nu"]) for x in fx], "-", lw=1,
                        label="our Eq. 11 fit, N = %d, kappa = %.2g" % (N, kappa))
    for Nref, mk in ((1372, "s"), (4000, "D")):
        rows = [r for r in PV["table_III"]["rows"] if r["N"] == Nref]
        ax.plot([r["I"] for r in rows], [r[key] for r in rows], mk, mfc="none", color="gray", label="paper Table III, N = %d (kappa1)" % Nref)
    for row, ls in ((fit_summary.paper_row(PV["table_IV" if key == "mu" else "table_V"], 39000.0), "--"),
                    (fit_summary.paper_row(PV["table_IV" if key == "mu" else "table_V"], 8400.0), ":")):
        fx = [x for x in xs if x <= 0.01]
        y = ([row["mu0"] + row["c"] * x ** row["alpha"] for x in fx] if key == "mu"
             else [1 / (1 / row["phi0"] + row["e"] * x ** row["nu"]) for x in fx])
        ax.plot(fx, y, ls, color="gray", lw=0.9, label="paper %s, kappa = %.2g (N = 4000)" % ("Table IV" if key == "mu" else "Table V", row["kappa"]))
    ax.set_xscale("log")
    ax.set_xlabel("inertial number I")
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=6.5)
    save(fig, out_dir, name)


def fluctuations_vs_N(groups, out_dir):
    """Figs. 6, 8: the relative fluctuations of our runs (mean over packs) at every I run at two sizes or more."""
    byI = {}
    for (N, kappa), grp in groups.items():
        for q in grp["points"]:
            js = [json.load(open(f)) for f in q["files"]]
            byI.setdefault((round(math.log10(q["I"]), 4), kappa), []).append(
                (N, sum(j["mu_rel_fluct"] for j in js) / len(js), sum(j["phi_rel_fluct"] for j in js) / len(js)))
    series = {k: sorted(v) for k, v in byI.items() if len(v) >= 2}
    if not series:
        skipped.append("fig06/fig08 (no I run at two sizes)")
        return
    for idx, name, lab, law in ((1, "fig06_dmu_vs_N.png", "Delta mu / mu*", ("eq_flucrelmu", "B")),
                                (2, "fig08_dphi_vs_N.png", "Delta Phi / Phi", ("eq_flucrelphi", "A"))):
        fig, ax = plt.subplots(figsize=(5.8, 4.2))
        Ns = [256 + k * 100 for k in range(80)]
        for (lI, kappa), pts in sorted(series.items()):
            ax.loglog([p[0] for p in pts], [p[idx] for p in pts], "o-", ms=4, label="ours, I = %.2g, kappa = %.2g" % (10 ** lI, kappa))
            rows = sorted((r for r in PV["table_III"]["rows"] if abs(math.log10(r["I"]) - lI) < 1e-3), key=lambda r: r["N"])
            if rows:
                ax.loglog([r["N"] for r in rows], [r["dmu_rel" if idx == 1 else "dphi_rel"] for r in rows], "s--", mfc="none",
                          color="gray", lw=0.6, label="paper Table III, I = %.2g" % (10 ** lI))
        c = PV[law[0]][law[1]]
        ax.loglog(Ns, [c / math.sqrt(n) for n in Ns], "k:", lw=1, label="paper Eq. %s, I = 3.2e-5: %g N^-1/2" % ("10" if idx == 1 else "(flucrelphi)", c))
        ax.set_xlabel("N")
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=6.5)
        save(fig, out_dir, name)


def static_figures(g, out_dir):
    d = os.path.join(HERE, "docs", "data", "static_creep")
    default = sorted(glob.glob(os.path.join(d, "S_N*.json")))
    fail2 = sorted(glob.glob(os.path.join(d, "S_fail2N*.json")))
    if not default and not fail2:
        skipped.append("fig09/fig10 (no procedure-S runs in docs/data/static_creep)")
        return
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import static_calibration
    size_of = lambda f: int(os.path.basename(f).split("N")[1].split("_")[0])
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    for gf, mk in ((0.5, "o"), (2.0, "^")):
        grp = static_calibration.fit_at_fail_strain(g, d, gf)
        if grp is None:
            continue
        rows = [r for r in grp["by_N"] if r["mu_stat_sem"] is not None]
        ax.errorbar([r["N"] for r in rows], [r["mu_stat_mean"] for r in rows], yerr=[r["mu_stat_sem"] for r in rows], fmt=mk,
                    capsize=3, label="ours, <mu_stat> +- sem, fail strain %g" % gf)
        f = grp["eq14"]
        if "mu_inf" in f:
            xs = [200 + 100 * k for k in range(90)]
            ax.plot(xs, [f["mu_inf"] + f["d"] / math.sqrt(x) for x in xs], "-", lw=0.9,
                    label="our Eq. 14 fit (g_f %g, N >= 500): %.3f + %.2f N^-1/2" % (gf, f["mu_inf"], f["d"]))
    t4 = PV["table_VI"]["rows"]
    ax.errorbar([r["N"] for r in t4], [r["mu_stat"] for r in t4], yerr=[r["std"] for r in t4], fmt="s", mfc="none", capsize=3,
                color="gray", label="paper Table VI (+- std)")
    e = PV["eq_14"]
    xs = [200 + 100 * k for k in range(90)]
    ax.plot(xs, [e["mu_inf"] + e["d"] / math.sqrt(x) for x in xs], "--", color="gray", lw=0.8, label="paper Eq. 14")
    m0 = PV["mu_star_0"]
    ax.axhspan(m0["value"] - m0["err"], m0["value"] + m0["err"], color="gray", alpha=0.15, label="paper mu*_0 (procedure D)")
    top = static_calibration.d_top1(HERE)
    if top:
        ax.plot(list(top), [v[1] for v in top.values()], "x", ms=8, color="C3",
                label="ours: D's mu*,100 at the lowest I run (%s)" % ", ".join("N %d: I %.2g" % (n, v[0]) for n, v in sorted(top.items())))
    ax.set_xscale("log")
    ax.set_xlabel("N")
    ax.set_ylabel("mu")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=6.5)
    save(fig, out_dir, "fig09_mu_stat_vs_N.png")
    # Fig. 10: Phi(tau) of the largest-N samples (the paper: five N = 4000 kappa2 samples)
    tables = sorted(glob.glob(os.path.join(d, "S_*N*_k*_s*.csv")))
    if tables:
        Nmax = max(size_of(t.replace("fail2", "").replace("fire_", "").replace("slowcreep", "")) for t in tables)
        fig, ax = plt.subplots(figsize=(6, 4.2))
        for t in tables:
            c = read_columns(t)
            if int(c["N"][0]) != Nmax or "fire" in t:
                continue
            ax.plot(c["tau"], c["phi"], ".-", lw=0.8, label=os.path.basename(t)[:-4])
        ax.set_xlabel("tau / P")
        ax.set_ylabel("Phi")
        ax.set_title("procedure S, N = %d: Phi at each equilibrated tau" % Nmax, fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, ncol=2)
        save(fig, out_dir, "fig10_phi_vs_tau.png")


def old_static_runs(static_dir):
    runs = []
    for f in glob.glob(os.path.join(static_dir, "S_*.json")):
        try:
            j = json.load(open(f))
        except ValueError:
            continue
        runs += j["runs"] if "runs" in j else [j]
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
    save(fig, out_dir, "fig13_force_distribution.png")


def crystal(static_dir, static_runs, out_dir, granular):
    """Fig. 15 analogue: the most ordered small S sample at tau_max, grains coloured by local Q6."""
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
    path = os.path.join(out_dir, "fig15_bond_order.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    drawn.append(path)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sweep-dir", default=os.path.join(HERE, "docs", "data", "sweep"))
    ap.add_argument("--static-dir", default=os.path.join(HERE, "docs", "data", "static"))
    ap.add_argument("--out-dir", default=os.path.join(HERE, "docs", "figures"))
    ap.add_argument("--granular", default=os.environ.get("FRICTIONLESS_GRANULAR", os.path.join(HERE, "build", "granular", "granular")))
    a = ap.parse_args()
    os.makedirs(a.out_dir, exist_ok=True)
    runs, fits = load_sweep(a.sweep_dir)
    versus_I(runs, fits, "delta_e_norm", "delta_e_norm_err", "delta e_c / (m a^2 gdot^2)", "fig02_delta_e_vs_I.png",
             a.out_dir, logy=True, title="kinetic energy of the velocity fluctuations (Eq. 3), earlier sweep")
    profiles(a.sweep_dir, a.out_dir)
    transient_series(a.out_dir)
    groups = campaign_groups(a.granular)
    versus_I_campaigns(groups, "mu", "fig05_mu_vs_I.png", "mu* = <|sigma12| / sigma22>", a.out_dir)
    versus_I_campaigns(groups, "phi", "fig07_phi_vs_I.png", "Phi", a.out_dir)
    fluctuations_vs_N(groups, a.out_dir)
    static_figures(a.granular, a.out_dir)
    static_runs = old_static_runs(a.static_dir)
    versus_I(runs, fits, "z", "z_err", "coordination number z", "fig12_z_vs_I.png", a.out_dir, title="earlier sweep")
    force_distributions(runs, static_runs, a.out_dir)
    versus_I(runs, fits, "F12", None, "fabric F12", "fig14_F12_vs_I.png", a.out_dir, title="earlier sweep")
    crystal(a.static_dir, static_runs, a.out_dir, a.granular)
    if os.path.realpath(a.out_dir) == os.path.realpath(os.path.join(HERE, "docs", "figures")):
        import figure_inputs
        figure_inputs.write()  # the digests the docs check compares with the data (figure_inputs.py --check)
    for p in drawn:
        print("drew", os.path.relpath(p))
    for sk in skipped:
        print("skipped", sk)


if __name__ == "__main__":
    main()
