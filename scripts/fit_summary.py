#!/usr/bin/env python3
"""Eqs. 6 and 11 (the paper's Tables IV, V) fitted to the committed procedure-D data, three ways, and
the size effect between N = 1372 and 4000 that decides whether N = 1372 may stand for N = 4000.

Usage: scripts/fit_summary.py [--granular PATH] [--update | --check]
Each dataset (a folder of run results and one N, kappa) goes through `granular fit` (docs/granular.md:
points are pack means, errors the larger of the combined blocking errors, scaled by the group's
measured pack scatter, and the packs' standard error), with the paper's exponents fixed (--alpha, --nu) and its curves (--mu-curve, --phi-curve) from
docs/data/paper_values.json (table_IV, table_V, the row of the dataset's kappa). Verdicts:
z = (ours - paper) / sqrt(err_ours^2 + err_paper^2), |z| <= 2 agrees, for mu*_0 and alpha (free fit),
mu*_0 (alpha fixed), Phi_0 and nu (free), Phi_0 (nu fixed); and chi2 / points of our points against
the paper's curve. The paper fits N = 4000; a Phi_0 from N = 1372 is moved to N = 4000 by the paper's
size law (eq_fitphiN: Phi(N) = Phi_1 - k_1 N^-1/2, measured at kappa1, I = 3.2e-5, its smallest I)
before the comparison; the size table compares our N = 4000 - 1372 differences with Table III's; the
Eq. 5 table takes the relative fluctuations at I = 3.2e-5 times sqrt(N), with the larger of the runs'
blocking errors of the fluctuation (`*_rel_fluct_err`, where the results have it) and the packs' scatter.
Errors of fits are absolute (from the points' errors); when 1 < chi2/dof <= 4 they are scaled by
sqrt(chi2/dof) for the verdicts (said in the table); above 4 the form does not describe our points
and the fit counts as a disagreement, with no verdict on its parameters. --update writes the block between the
fit_summary.py markers of docs/validation.md; --check (ctest label docs) fails when it is stale.
"""
import json
import math
import os
import sys

import generated_block
from generated_block import default_group, granular_fit, granular_path, pack_point, publish, scatter_text, whole_run

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
DATASETS = [  # (folder, N, kappa, fitted: False = only in the fluctuation table, Eq. 5)
    ("docs/data/campaign_fits", 1372, 8400.0, True),
    ("docs/data/campaign_fits", 4000, 8400.0, True),
    ("docs/data/campaign_table3", 4000, 39000.0, True),
    ("docs/data/cell", 1372, 39000.0, True),
    ("docs/data/campaign_table3", 500, 39000.0, False),  # Table III's four I: too few points below 0.01 for Eqs. 6, 11
]
I_MAX = 0.01


def wall_text(j):
    """A run's wall time: the whole run's, or '>= X s' where it was resumed from a checkpoint that did
    not keep the earlier invocations' time (wall_s_whole_run false, or absent in a resumed run's JSON)."""
    return f"{generated_block.wall_text(j)} s" + ("" if whole_run(j) else " (resumed; the last invocation's)")


def paper_row(table, kappa):
    return next(r for r in table["rows"] if abs(r["kappa"] - kappa) < 1)


def run_fit(g, folder, v, p):
    return granular_fit(g, [os.path.join(HERE, folder), "--I-max", str(I_MAX), "--alpha", str(v["alpha"]), "--nu", str(p["nu"]),
                            "--mu-curve", f"{v['mu0']},{v['c']},{v['alpha']}", "--phi-curve", f"{p['phi0']},{p['e']},{p['nu']}"])


def z(ours, err, paper, perr):
    return (ours - paper) / math.sqrt(err ** 2 + perr ** 2)


def verdict(zv):
    return f"z = {zv:+.1f}, " + ("agrees" if abs(zv) <= 2 else "disagrees")


def power_law_fit(pts):
    """weighted least squares of log y = log c - beta log N over PTS [(N, y, err)]: (beta, its error,
    chi2, dof); the error from the points' errors alone (the caller scales it by chi2 as the fits do)"""
    X = [math.log(n) for n, _, _ in pts]
    Y = [math.log(y) for _, y, _ in pts]
    W = [(y / e) ** 2 for _, y, e in pts]  # the error of log y is e / y
    S, Sx, Sy = sum(W), sum(w * x for w, x in zip(W, X)), sum(w * y for w, y in zip(W, Y))
    Sxx, Sxy = sum(w * x * x for w, x in zip(W, X)), sum(w * x * y for w, x, y in zip(W, X, Y))
    D = S * Sxx - Sx * Sx
    b, a = (S * Sxy - Sx * Sy) / D, (Sxx * Sy - Sx * Sxy) / D
    chi2 = sum(w * (y - a - b * x) ** 2 for w, x, y in zip(W, X, Y))
    return -b, math.sqrt(S / D), chi2, len(pts) - 2


def free_exponent_lines(fl_points, pv):
    """Eq. 5's exponent left free (Delta mu/mu* = B N^-beta): ours over every size with an error, and
    without the smallest; the paper's own Table III entries at I = 3.2e-5 (no errors: a value only).
    Descriptive: the paper's 1/2 rests on five sizes (two of them, 2048 and 2916, not in its tables)."""
    lines = []
    paper = {r["N"]: r for r in pv["table_III"]["rows"] if abs(math.log10(r["I"] / 3.2e-5)) < 1e-3}
    for key, pkey, name in (("mu_rel_fluct", "dmu_rel", "Delta mu / mu*"), ("phi_rel_fluct", "dphi_rel", "Delta Phi / Phi")):
        pts = sorted(fl_points[key])
        if len(pts) < 3:
            continue
        parts = []
        for sub, what in ((pts, "all %d points" % len(pts)), (pts[1:], "without N = %d" % pts[0][0])):
            if len(sub) < 2:
                continue
            beta, eb, chi2, dof = power_law_fit([(n, m, e) for n, _, m, e in sub])
            sizes = f"{what} (N, kappa = {', '.join(f'{n} {k:.2g}' for n, k, _, _ in sub)})"  # a size may hold both kappas
            if dof > 0 and chi2 / dof > 4:  # the fits' rule (docstring): the form does not describe the points
                parts.append(f"{sizes}: one power law does not describe them (chi2 = {chi2:.1f} for {dof} dof; "
                             f"its beta {beta:.3f})")
                continue
            if dof > 0 and chi2 / dof > 1:
                eb *= math.sqrt(chi2 / dof)
            fit = f"chi2 = {chi2:.1f} for {dof} dof" if dof > 0 else "two points"
            parts.append(f"{sizes}: beta = {beta:.3f} ± {eb:.3f} ({fit}; {(beta - 0.5) / eb:+.1f} errors from 1/2)")
        pn = sorted(n for n in paper if n in {q[0] for q in pts})
        if len(pn) >= 2:  # equal weights: each entry's "error" its value, so every log has weight 1
            pb = power_law_fit([(n, paper[n][pkey], paper[n][pkey]) for n in pn])[0]
            parts.append(f"the paper's Table III entries at the same sizes (unweighted, no errors): beta = {pb:.3f}")
        lines.append(f"- {name} = c N^-beta, the exponent free: " + "; ".join(parts) + ".")
    if lines:
        lines = ["", "The exponent of Eq. 5 left free (descriptive, not a verdict: the paper's 1/2 is fitted on five sizes, "
                     "two of them not in its tables; our N = 1372 point is kappa2):"] + lines
    return lines


def main(argv):
    g = granular_path(argv)
    pv = json.load(open(os.path.join(HERE, "docs", "data", "paper_values.json")))
    size_law = pv["eq_fitphiN"]
    out = ["Fits of Eqs. 6 (mu*(I)) and 11 (Phi(I)) on I <= 0.01 (`granular fit`, paper values from `docs/data/paper_values.json`; "
           "|z| <= 2 agrees):", ""]
    verdicts = []
    groups = {}
    fits = {}  # (folder, kappa) -> `granular fit` output (one call per folder and paper row)
    for folder, N, kappa, fitted in DATASETS:
        v, p = paper_row(pv["table_IV"], kappa), paper_row(pv["table_V"], kappa)
        has_runs = any(f.startswith("D_") and f.endswith(".json") for f in os.listdir(os.path.join(HERE, folder)))
        if (folder, kappa) not in fits:
            fits[(folder, kappa)] = run_fit(g, folder, v, p) if has_runs else {"shear": []}
        grp = default_group(fits[(folder, kappa)], N, kappa)
        groups[(N, kappa)] = grp
        if not fitted:
            continue
        label = f"N = {N}, kappa = {kappa:.3g} (`{folder}`)"
        pts = [q for q in grp["points"] if q["I"] <= I_MAX] if grp else []
        out.append(f"**{label}**: " + (f"{len(pts)} point(s) with I <= {I_MAX:g}" if grp else "no finished run yet") +
                   (": " + ", ".join(f"I = {q['I']:g} ({q['packs']} packs) mu* {q['mu']:.4f} ± {q['mu_err']:.4f}, "
                                     f"Phi {q['phi']:.5f} ± {q['phi_err']:.5f}" for q in pts) if pts else "") + ".")
        if not grp:
            out.append("")
            continue
        cost = []
        for q in grp["points"]:
            js = [json.load(open(f)) for f in q["files"]]
            cost.append(f"I = {q['I']:g}: " + ", ".join(f"{wall_text(j)} / {j['steps'] * j['N'] / 1e9:.3g}e9 particle-steps"
                                                      f" ({j.get('threads', 1)} thread{'s' if j.get('threads', 1) > 1 else ''})" for j in js))
        out.append("")
        out.append(scatter_text(grp))
        out.append("")
        out.append("Cost per pack (wall time as run, beside other jobs on this 2-core machine): " + "; ".join(cost) + ".")
        e8, e11 = grp["eq6"], grp["eq11"]
        shift = size_law["k1"] * (1 / math.sqrt(N) - 1 / math.sqrt(4000)) if N != 4000 else 0.0
        shift_err = size_law["k1_err"] * abs(1 / math.sqrt(N) - 1 / math.sqrt(4000))
        rows = []
        for name, fitted, paper_keys in (("Eq. 6 free", e8["free"], ("mu0", "alpha")),
                                         ("Eq. 6, alpha fixed at %g" % v["alpha"], e8.get("exponent_fixed", {}), ("mu0",)),
                                         ("Eq. 11 free", e11["free"], ("phi0", "nu")),
                                         ("Eq. 11, nu fixed at %g" % p["nu"], e11.get("exponent_fixed", {}), ("phi0",))):
            if "note" in fitted or not fitted:
                rows.append(f"| {name} | {fitted.get('note', '-')} | |")
                continue
            scale = math.sqrt(fitted["chi2"] / fitted["dof"]) if fitted["dof"] > 0 and fitted["chi2"] > fitted["dof"] else 1.0
            ref = v if name.startswith("Eq. 6") else p
            keys = ("mu0", "c", "alpha") if name.startswith("Eq. 6") else ("phi0", "e", "nu")
            par = ", ".join(f"{k} = {fitted[k]:.4g} ± {fitted[k + '_err']:.2g}" for k in keys if fitted[k + "_err"] > 0 or k != keys[2])
            cells = []
            if fitted["dof"] > 0 and fitted["chi2"] / fitted["dof"] > 4:
                rows.append(f"| {name} | {par}; chi2/dof = {fitted['chi2']:.2f}/{fitted['dof']} | the form does not fit our points "
                            f"(chi2/dof > 4): no verdict on its parameters |")
                verdicts.append((label, name, "chi2/dof", float("inf")))
                continue
            for k in paper_keys:
                ours = fitted[k] + (shift if k == "phi0" else 0.0)
                err = math.hypot(fitted[k + "_err"] * scale, shift_err if k == "phi0" else 0.0)
                zv = z(ours, err, ref[k], ref[k + "_err"])
                cells.append(f"{k}{' (moved to N = 4000: %+.5f)' % shift if k == 'phi0' and shift else ''} "
                             f"{ours:.4f} vs {ref[k]:.4f} ± {ref[k + '_err']:.4f}: {verdict(zv)}")
                verdicts.append((label, name, k, zv))
            corr = ""
            if "correlation" in fitted:
                corr = f"; corr({keys[0]}, {keys[2]}) = {fitted['correlation'][0][2]:+.2f}"
            rows.append(f"| {name} | {par}; chi2/dof = {fitted['chi2']:.2f}/{fitted['dof']}{corr}"
                        f"{' (errors scaled by %.2f)' % scale if scale > 1 else ''} | " + "; ".join(cells) + " |")
        for name, c in (("Eq. 6 (mu*): our points against the paper's curve", e8["against_curve"]),
                        ("Eq. 11 (Phi): our points against the paper's curve", e11["against_curve"])):
            if c["points"]:
                rows.append(f"| {name} | chi2 = {c['chi2']:.1f} over {c['points']} points (no parameter fitted) | "
                            f"worst point I = {c['I_worst']:g}, {c['max_abs_z']:.1f} errors off" +
                            (" (not moved for the size effect: N = 1372 against the N = 4000 curve)" if name.startswith("Eq. 11") and N != 4000 else "") + " |")
        out.append("")
        out.append("| fit | parameters | against the paper (Tables IV, V) |")
        out.append("|---|---|---|")
        out += rows
        out.append("")
    # the size effect: the same kappa at N = 1372 and 4000, the same I, against the paper's own Table III
    # difference at that I (kappa1 rows; the paper gives no error bars there, so z uses ours)
    t3 = {(round(math.log10(r["I"]), 4), r["N"]): r for r in pv["table_III"]["rows"]}
    out.append("Size effect: N = 4000 minus N = 1372 at the same kappa and I, against the same difference in the "
               "paper's Table III (kappa1; the paper: mu* independent of N for N >~ 1000, Phi rising as N^-1/2 by an "
               "amount that grows as I falls):")
    size_rows = []
    for kappa in (8400.0, 39000.0):
        a, b = groups.get((1372, kappa)), groups.get((4000, kappa))
        if not a or not b:
            continue
        bI = {round(math.log10(q["I"]), 4): q for q in b["points"]}
        for q in a["points"]:
            key = round(math.log10(q["I"]), 4)
            r = bI.get(key)
            if not r or (key, 1372) not in t3 or (key, 4000) not in t3:
                continue
            cells = []
            for k, dig in (("mu", 4), ("phi", 5)):
                d = r[k] - q[k]
                ref = t3[(key, 4000)][k] - t3[(key, 1372)][k]
                zv = (d - ref) / math.hypot(q[k + "_err"], r[k + "_err"])
                cells.append(f"{d:+.{dig}f} ± {math.hypot(q[k + '_err'], r[k + '_err']):.{dig}f} vs {ref:+.{dig}f}: {verdict(zv)}")
                verdicts.append((f"size effect kappa = {kappa:.3g}", f"I = {q['I']:g}", f"{k}(4000) - {k}(1372)", zv))
            size_rows.append(f"| {kappa:.3g} | {q['I']:g} | " + " | ".join(cells) + " |")
    if size_rows:
        out += ["", "| kappa | I | mu*(4000) - mu*(1372), ours vs paper | Phi(4000) - Phi(1372), ours vs paper |",
                "|---|---|---|---|"] + size_rows
    else:
        out.append("no I with both sizes at one kappa yet.")
    # Eq. 5 (and its Phi analogue) at I = 3.2e-5: the relative fluctuations times sqrt(N) against the
    # paper's prefactors (kappa1); the error is the larger of the runs' blocking errors and the packs' scatter
    out.append("")
    out.append("Fluctuations at I = 3.2e-5 (Eq. 5: Delta mu / mu* = B N^-1/2, B = %g ± %g; eq_flucrelphi: "
               "Delta Phi / Phi = A N^-1/2, A = %g ± %g; kappa1 in the paper):" % (
                   pv["eq_flucrelmu"]["B"], pv["eq_flucrelmu"]["B_err"], pv["eq_flucrelphi"]["A"], pv["eq_flucrelphi"]["A_err"]))
    fl_rows = []
    fl_points = {"mu_rel_fluct": [], "phi_rel_fluct": []}  # (N, kappa, value, error) for the free exponent
    for (N, kappa), grp in sorted(groups.items()):
        if not grp:
            continue
        for q in grp["points"]:
            if abs(math.log10(q["I"] / 3.2e-5)) > 1e-3:
                continue
            js = [json.load(open(f)) for f in q["files"]]
            for key, law, name in (("mu_rel_fluct", pv["eq_flucrelmu"], "B"), ("phi_rel_fluct", pv["eq_flucrelphi"], "A")):
                # the larger of the runs' own blocking errors of the fluctuation (combined as a mean's) and
                # the packs' standard error, both times sqrt(N)
                m, se, n, how = pack_point(js, key, key + "_err", source=True)
                if how is not None and m > 0 and se > 0 and math.isfinite(se):  # a power-law point: log m, weight (m/se)^2
                    fl_points[key].append((N, kappa, m, se))
                m, se = m * math.sqrt(N), se * math.sqrt(N)
                packs = f"{n} packs" if n > 1 else "one pack"
                if how is None:
                    fl_rows.append(f"| {N} | {kappa:.3g} | {name} | {m:.3f} (one pack, no blocking error in its result) | "
                                   f"{law[name]} ± {law[name + '_err']} | no error, no verdict |")
                    continue
                zv = (m - law[name]) / math.hypot(se, law[name + "_err"])
                fl_rows.append(f"| {N} | {kappa:.3g} | {name} | {m:.3f} ± {se:.3f} ({packs}; {how}) | {law[name]} ± {law[name + '_err']} | {verdict(zv)} |")
                verdicts.append((f"N = {N}, kappa = {kappa:.3g}", "I = 3.2e-5", f"{name} sqrt(N)", zv))
    if fl_rows:
        out += ["", "| N | kappa | prefactor | ours: (relative fluctuation) sqrt(N) | paper | verdict |", "|---|---|---|---|---|---|"] + fl_rows
        out += free_exponent_lines(fl_points, pv)
    else:
        out.append("no run at I = 3.2e-5 has finished yet.")
    # Eq. 12: Phi*_0 = Phi_0 (kappa1, N = 4000 fit) corrected for the finite N by eq_fitphiN
    out.append("")
    g1 = groups.get((4000, 39000.0))
    e12 = pv["eq_phi0macro"]
    fit12 = None
    if g1:
        for kind in ("free", "exponent_fixed"):
            f = g1["eq11"].get(kind, {})
            if "phi0" in f and not (f["dof"] > 0 and f["chi2"] / f["dof"] > 4):  # a form that fits its points
                fit12 = (kind, f)
                break
    if fit12:
        kind, f = fit12
        corr = size_law["k1"] / math.sqrt(4000)
        ours = f["phi0"] + corr
        err = math.hypot(f["phi0_err"], size_law["k1_err"] / math.sqrt(4000))
        zv = z(ours, err, e12["value"], e12["err"])
        out.append(f"Eq. 12: Phi*_0 = Phi_0 (kappa1, N = 4000, Eq. 11 {kind.replace('_', ' ')}) + k_1 / sqrt(4000) = "
                   f"{f['phi0']:.5f} + {corr:.5f} = {ours:.5f} ± {err:.5f} vs {e12['value']} ± {e12['err']}: {verdict(zv)}.")
        verdicts.append(("Eq. 12", "Phi*_0", "kappa1", zv))
    else:
        out.append("Eq. 12 (Phi*_0): needs an Eq. 11 fit at N = 4000, kappa1 that describes its points (at least 3 points "
                   "with I <= 0.01, chi2/dof <= 4).")
    out.append("")
    agree = [x for x in verdicts if abs(x[3]) <= 2]
    out.append(f"Verdicts: {len(agree)} of {len(verdicts)} agree" +
               ("; disagreeing: " + "; ".join(f"{l}, {n}, {k}" + (f" (z = {zv:+.1f})" if zv != float("inf") else " > 4")
                                              for l, n, k, zv in verdicts if abs(zv) > 2)
                if len(agree) < len(verdicts) else "") + ".")
    text = "\n".join(out) + "\n"
    publish("fit_summary.py", text, argv, "docs/data/campaign_fits, campaign_table3, cell", "scripts/fit_summary.py")


if __name__ == "__main__":
    main(sys.argv[1:])
