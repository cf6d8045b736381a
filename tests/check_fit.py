#!/usr/bin/env python3
"""`granular fit` merges runs the way the docs say (docs/granular.md, "granular fit"), checked by an
independent computation from the same committed JSON files:
- procedure D (docs/data/campaign_table3, docs/data/cell): runs of one material and cell control at
  one I are the packs of a point; its mean is the packs' mean and its error the larger of
  f sqrt(sum blocking^2)/n and the packs' standard error, f = max(1, Birge ratio) of the group: the
  chi2 of its multi-pack points' packs about their weighted means over their n - 1 dof, pooled; runs
  that differ in the cell mass or the cell law are never pooled; runs whose sigma_22 control failed are
  left out;
- procedure S (docs/data/static_creep, the default protocol, and the fail2 runs on other packs): mu_stat
  at a smaller fail strain is the run's own replay (mu_stat_by_fail_strain), a pack is its N, kappa,
  seed and phi_iso (the same seed prepared by another engine is another pack), the per-N mean pools
  both kappa, and Eq. 14 is the weighted straight line in N^-1/2 (closed form here) through the sizes
  N >= 500.

    check_fit.py GRANULAR
"""
import glob
import json
import math
import os
import re
import subprocess
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
DATA = os.path.join(ROOT, "docs", "data")


def fit(g, args):
    r = subprocess.run([g, "fit"] + args + ["--json"], capture_output=True, text=True, timeout=120)
    if r.returncode != 0:
        sys.exit(f"granular fit {' '.join(args)} exited {r.returncode}: {r.stderr[-600:]}")
    return json.loads(r.stdout)


def close(a, b, what, tol=1e-12):
    if not (abs(a - b) <= tol * max(1.0, abs(a), abs(b))):
        sys.exit(f"{what}: granular fit says {a!r}, the independent computation {b!r}")


def check_shear(g):
    out = fit(g, [os.path.join(DATA, "campaign_table3"), os.path.join(DATA, "cell")])
    seen = scaled = 0
    for grp in out["shear"]:
        runs = [[json.load(open(f)) for f in p["files"]] for p in grp["points"]]
        factor = {}
        for k in ("mu", "phi"):
            chi2, dof = 0.0, 0
            for js in runs:
                if len(js) < 2:
                    continue
                w = [1 / j[k + "_err"] ** 2 for j in js]
                mw = sum(wi * j[k] for wi, j in zip(w, js)) / sum(w)
                chi2 += sum((j[k] - mw) ** 2 * wi for wi, j in zip(w, js))
                dof += len(js) - 1
            factor[k] = math.sqrt(chi2 / dof) if dof and chi2 > dof else 1.0
            close(sum(p[k + "_scatter_chi2"] for p in grp["points"]), chi2, f"{k} points' chi2 shares ({grp['group']})", 1e-9)
            close(grp["blocking_scatter"][k]["factor"], factor[k], f"{k} scatter factor ({grp['group']})", 1e-9)
        for p, js in zip(grp["points"], runs):
            if any(j.get("control_ok") is False for j in js):
                sys.exit(f"{p['files']}: a run whose sigma_22 control failed was pooled")
            keys = {(j["N"], j["kappa"], j["zeta"], j.get("cell_law"), j.get("cell_mass"), j.get("relax_time")) for j in js}
            if len(keys) != 1:
                sys.exit(f"runs of different materials or cell laws pooled into one point: {sorted(keys, key=str)}")
            n = len(js)
            for k in ("mu", "phi"):
                xs = [j[k] for j in js]
                m = sum(xs) / n
                blocking = factor[k] * math.sqrt(sum(j[k + "_err"] ** 2 for j in js)) / n
                between = math.sqrt(sum((x - m) ** 2 for x in xs) / (n - 1) / n) if n > 1 else None
                close(p[k], m, f"{k} at I = {p['I']} ({grp['group']})")
                close(p[k + "_err"], max(blocking, between) if between is not None else blocking,
                      f"{k}_err at I = {p['I']} ({grp['group']})", 1e-9)
            seen += 1
        scaled += sum(f > 1 for f in factor.values())
    # every controlled run of the two folders is in exactly one point
    files = [f for d in ("campaign_table3", "cell") for f in glob.glob(os.path.join(DATA, d, "D_*.json"))]
    controlled = [f for f in files if json.load(open(f)).get("control_ok", True)]
    pooled = [f for grp in out["shear"] for p in grp["points"] for f in p["files"]]
    if sorted(map(os.path.realpath, pooled)) != sorted(map(os.path.realpath, controlled)):
        sys.exit(f"{len(pooled)} runs pooled, {len(controlled)} controlled runs in the folders")
    if out["left_out_failed_control"] != len(files) - len(controlled):
        sys.exit("the count of runs left out for a failed control is wrong")
    if not scaled:
        sys.exit("no group's blocking errors were scaled: the data no longer exercise the scatter factor")
    print(f"procedure D: {seen} points of {len(pooled)} runs merged as documented ({scaled} scatter factors > 1)")


def check_static(g):
    files = sorted(f for f in glob.glob(os.path.join(DATA, "static_creep", "S_N*_k*_s*.json")))
    # a pack is (N, kappa, seed, phi_iso): the fail2 runs on packs a later engine prepared from the
    # default runs' seeds are other packs (their replays at g_f = 0.2 the same protocol), while the
    # same pack twice is refused (tests/bad_inputs.txt)
    pack = lambda f: (lambda j: (j["N"], j["kappa"], j["seed"], j["phi_iso"]))(json.load(open(f)))
    used = {pack(f) for f in files}
    other = [f for f in sorted(glob.glob(os.path.join(DATA, "static_creep", "S_fail2N*_k*_s*.json"))) if pack(f) not in used]
    if not any(pack(f)[:3] == pack(d)[:3] for f in other for d in files):
        sys.exit("no fail2 run on another pack of a default run's seed: the pack identity is not exercised")
    files += other
    g_f = 0.2
    out = fit(g, files + ["--fail-strain", str(g_f)])
    if len(out["static"]) != 1:
        sys.exit(f"the default-protocol runs split into {len(out['static'])} groups")
    byN, step = {}, {}
    for f in files:
        j = json.load(open(f))
        if j.get("ordered"):
            continue
        v = next(c["mu_stat"] for c in j["mu_stat_by_fail_strain"] if abs(c["fail_strain"] - g_f) < 1e-12)
        byN.setdefault(j["N"], []).append(v)
        step.setdefault(j["N"], []).append(j["tau_step"])
    grp = out["static"][0]
    rows = []
    for r in grp["by_N"]:
        xs = byN[r["N"]]
        m = sum(xs) / len(xs)
        close(r["mu_stat_mean"], m, f"mu_stat at N = {r['N']}")
        sem = math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1) / len(xs)) if len(xs) > 1 else None
        if sem is None:
            if r["mu_stat_sem"] is not None:
                sys.exit(f"one sample at N = {r['N']}, yet a standard error {r['mu_stat_sem']}")
        else:
            close(r["mu_stat_sem"], sem, f"its standard error at N = {r['N']}")
        # the mean is known no better than the tau staircase resolves it: a floor of step / sqrt(12 n)
        # (two samples on the same step have sem = 0); a size with one sample has no spread and is left out
        err = max(sem, max(step[r["N"]]) / math.sqrt(12 * len(xs))) if len(xs) > 1 else 0
        if r["N"] >= 500 and err > 0:
            rows.append((1 / math.sqrt(r["N"]), m, err))
    # weighted least squares y = a + b u, closed form
    w = [1 / s ** 2 for _, _, s in rows]
    S, Su, Sy = sum(w), sum(wi * u for wi, (u, _, _) in zip(w, rows)), sum(wi * y for wi, (_, y, _) in zip(w, rows))
    Suu = sum(wi * u * u for wi, (u, _, _) in zip(w, rows))
    Suy = sum(wi * u * y for wi, (u, y, _) in zip(w, rows))
    D = S * Suu - Su ** 2
    a, b = (Suu * Sy - Su * Suy) / D, (S * Suy - Su * Sy) / D
    close(grp["eq14"]["mu_inf"], a, "Eq. 14 mu_inf", 1e-9)
    close(grp["eq14"]["d"], b, "Eq. 14 d", 1e-9)
    close(grp["eq14"]["mu_inf_err"], math.sqrt(Suu / D), "Eq. 14 mu_inf error", 1e-9)
    print(f"procedure S: {len(files)} runs at fail strain {g_f}, Eq. 14 on {len(rows)} sizes as documented")


def check_ensembles(g):
    """A sweep's JSON (a 'runs' list) counts each of its runs once, named file#k."""
    files = sorted(glob.glob(os.path.join(DATA, "sweep", "sweep_*.json")))
    out = fit(g, files)
    pooled = sorted(f for grp in out["shear"] for p in grp["points"] for f in p["files"])
    want = sorted(f"{f}#{k}" for f in files for k, r in enumerate(json.load(open(f))["runs"]) if r.get("control_ok", True))
    if pooled != want:
        sys.exit(f"the sweeps' runs were not each taken once: {len(pooled)} pooled, {len(want)} expected")
    print(f"ensembles: {len(want)} runs of {len(files)} sweep files, each once")


if __name__ == "__main__":
    check_ensembles(sys.argv[1])
    check_shear(sys.argv[1])
    check_static(sys.argv[1])
