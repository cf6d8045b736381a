#!/usr/bin/env python3
"""The fail-strain calibration of procedure S from `granular static --json` outputs.

Usage: static_calibration.py DIR [--granular PATH] [--update | --check]   (reads DIR/S_*.json, writes
DIR/calibration.txt and prints it; --update also replaces the block between the static_calibration.py
markers of docs/validation.md; Eq. 14 goes through `granular fit`, PATH or $FRICTIONLESS_GRANULAR or
build/granular/granular)
Per N and kappa, and per N over both kappas: mean, standard deviation and standard error of mu_stat
at each fail strain that the runs resolve (mu_stat_by_fail_strain, exact replays of the same runs);
shear-ordered samples (bond-order flag, paper Appendix) are counted apart. A plateau is where the
mean moves by less than its standard error between neighbouring fail strains. Verdicts against
Table VI (docs/data/paper_values.json) per N and fail strain, both kappas pooled as the paper does:
z = (ours - paper) / sqrt(sem_ours^2 + (std_paper / sqrt(S_N))^2); |z| <= 2 agrees. Then Eq. 14 per
fail strain (N >= 500) against the paper's mu_inf and d, mu_stat against mu*_0 (the paper: mu_stat >=
mu*_0 at every N) and against procedure D's top-percentile mu*,100 at the lowest I run (Fig. 9's
crosses)."""
import glob
import json
import math
import os
import re
import subprocess
import sys

from generated_block import check_or_update, granular_path, pack_point, t_crit



def chi2_quantile_95(dof):
    """The 95 % quantile of chi^2 with dof degrees of freedom (Wilson-Hilferty: within 1 % for dof >= 2)."""
    a = 2.0 / (9.0 * dof)
    return dof * (1.0 - a + 1.6448536 * math.sqrt(a)) ** 3


def fit_verdict(chi2, dof):
    """Whether a weighted line describes its points within their errors: chi^2 against its 95 % quantile."""
    if dof <= 0:
        return "(no dof: the line passes through its points)"
    q = chi2_quantile_95(dof)
    if chi2 > q:
        return f"(beyond its 95 % quantile {q:.1f}: the line does not describe the points within their errors)"
    return f"(within its 95 % quantile {q:.1f}: the line describes the points)"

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


def variant_of(path):
    """The variant tag of S_<TAG>N<N>_k..._s....json (empty: the default dynamics runs)."""
    m = re.match(r"S_(.*?)N\d+_k", os.path.basename(path))
    return m.group(1).rstrip("_") if m else "?"


def table(runs, fails, table4, label):
    out = []
    out.append("## variant: %s (%d runs; shear-ordered samples left out: %d)" % (
        label, len(runs), sum(1 for r in runs if r.get("ordered"))))
    out.append("%6s %8s %5s %8s %8s %7s %8s %10s %8s" % ("N", "kappa", "seed", "mu_stat", "fail_at", "how", "strain",
                                                         "steps", "wall_s"))
    for r in runs:
        out.append("%6d %8.3g %5d %8.3f %8s %7s %8.3f %10d %8.0f%s" % (
            r["N"], r["kappa"], r["seed"], r["mu_stat"],
            "%.3f" % r["failed_tau"] if r["failed_tau"] is not None else "-", r.get("failure", "-"),
            r["largest_strain_at_an_equilibrated_tau"], r["steps"], r["wall_s"], "  ordered" if r.get("ordered") else ""))
    groups = {}
    for r in runs:
        if r.get("ordered"):
            continue
        groups.setdefault((r["N"], r["kappa"]), []).append(r)
        groups.setdefault((r["N"], "both"), []).append(r)

    def at(rs, f):
        xs = [c["mu_stat"] for r in rs for c in r["mu_stat_by_fail_strain"]
              if c["fail_strain"] == f and c["mu_stat"] is not None]
        return stats(xs) if len(xs) == len(rs) else None

    out.append("")
    out.append("mean mu_stat +- standard error against the fail strain g_f")
    out.append("%6s %8s " % ("N", "kappa") + " ".join("%22s" % ("g_f = %g" % f) for f in fails))
    for (N, k) in sorted(groups, key=lambda t: (t[0], str(t[1]))):
        rs = groups[(N, k)]
        out.append("%6d %8s " % (N, k if k == "both" else "%.3g" % k) + " ".join(fmt(at(rs, f)) for f in fails))
    out.append("")
    out.append("against Table VI (both kappas pooled; z = (ours - paper) / combined standard error)")
    for N in sorted({N for (N, k) in groups}):
        if N not in table4:
            continue
        t = table4[N]
        se_p = t["std"] / math.sqrt(t["S_N"])
        cells = []
        for f in fails:
            st = at(groups[(N, "both")], f)
            if st is None or st[2] is None:
                cells.append("g_f = %g: -" % f)
                continue
            z = (st[0] - t["mu_stat"]) / math.sqrt(st[2] ** 2 + se_p ** 2)
            cells.append("g_f = %g: %.3f, z = %+.1f %s" % (f, st[0], z, "agrees" if abs(z) <= 2 else
                                                           ("low" if z < 0 else "high")))
        out.append("N = %d, mu_stat: paper %.3f +- %.3f (std, %d samples): " % (N, t["mu_stat"], t["std"], t["S_N"]) +
                   "; ".join(cells))
    return out


def d_top1(here):
    """Procedure D's top-percentile mu (mu*,100) per N at the lowest I finished, over kappa1 and kappa2 packs
    of the default protocol (docs/data/campaign_table3, campaign_fits, cell): the crosses of Fig. 9."""
    best = {}
    for folder in ("campaign_table3", "campaign_fits", "cell"):
        for f in glob.glob(os.path.join(here, "docs", "data", folder, "D_*.json")):
            j = json.load(open(f))
            if j.get("cell_law") != "inertial" or abs(j.get("cell_mass", 0) - 0.01) > 1e-12 or abs(j["zeta"] - 0.98) > 1e-9 \
                    or j.get("control_ok") is False or j.get("fixed_volume"):
                continue
            best.setdefault(j["N"], []).append(j)
    out = {}
    for N, js in best.items():
        Imin = min(j["I"] for j in js)
        # the packs' mean; its error the larger of their own errors (pack_point's rule) and their scatter
        m, se, n = pack_point([j for j in js if abs(j["I"] - Imin) <= 1e-9 * Imin], "mu_top1", "mu_top1_err")
        out[N] = (Imin, m, se if math.isfinite(se) else None, n)
    return out


def mean_error(row):
    """The error of a size's mean mu_stat as Eq. 14 weighs it (granular/observe/ensemble.cpp fit_eq14):
    max(sem, delta tau / sqrt(12 n)) — samples that all fell on one staircase step still have the
    staircase's resolution; None for a single sample."""
    sem, n = row["mu_stat_sem"], row["samples"]
    if sem is None or n < 2:
        return None
    return max(sem, row.get("mu_stat_resolution", 0.0) / math.sqrt(12.0 * n))


def pack_id(j):
    """a procedure-S run's pack, as `granular fit` tells packs apart: N, kappa, seed and phi_iso (the same
    seed prepared by another engine revision is another pack; the same pack has the same phi_iso to the bit)"""
    return j["N"], j["kappa"], j["seed"], j["phi_iso"]


def fit_at_fail_strain(g, d, gf):
    """`granular fit` of the runs in DIR at fail strain gf (N >= 500 for Eq. 14): the default runs where they
    reach (gf <= their 0.5), beyond it the fail2old runs (the default runs' packs, regenerated bit for bit,
    to a fail strain of 2), and the fail2 runs on packs the default runs did not use (exact replays at
    gf <= 2; a pack is its N, kappa, seed and phi_iso: a seed prepared again by a later engine is another
    pack), one protocol, each pack once; None when no run reaches gf. Shared with scripts/plot_paper_figures.py (Fig. 9).
    Each size's mu_stat_sem is the error Eq. 14 weighs it with (mean_error)."""
    default = glob.glob(os.path.join(d, "S_N*.json"))
    fail2 = glob.glob(os.path.join(d, "S_fail2N*.json"))
    fail2old = glob.glob(os.path.join(d, "S_fail2oldN*.json"))  # the default runs' packs, to g_f = 2
    pack = {f: pack_id(json.load(open(f))) for f in default + fail2}
    used = {pack[f] for f in default}
    files = (default if gf <= 0.5 else fail2old) + [f for f in fail2 if gf > 0.5 or pack[f] not in used]
    if not files:
        return None
    r = subprocess.run([g, "fit"] + sorted(files) + ["--fail-strain", repr(gf), "--N-min", "500", "--json"],
                       capture_output=True, text=True, timeout=120)
    if r.returncode != 0:
        sys.exit(f"granular fit at fail strain {gf} exited {r.returncode}: {r.stderr[-500:]}")
    grps = json.loads(r.stdout)["static"]
    if len(grps) != 1:
        sys.exit(f"fail strain {gf}: the runs form {len(grps)} protocols, not one")
    for row in grps[0]["by_N"]:
        row["mu_stat_sem"] = mean_error(row)  # the error Eq. 14 weighed it with
    return grps[0]


def size_law(d, by_variant, paper, g, here):
    """Eq. 14 and Fig. 9 at each fail strain: the default runs where they reach (g <= their 0.5), the fail2
    runs on packs the default runs did not use (exact replays at g <= 2), through `granular fit`."""
    out = ["", "## Eq. 14 and Fig. 9: mu_stat(N) at each fail strain (`granular fit --fail-strain g --N-min 500`; default",
           "## runs, and the fail2 runs on packs the default runs did not use; replays are exact, so both are one protocol)"]
    eq = paper["eq_14"]
    mu0 = paper["mu_star_0"]
    top = d_top1(here)
    for gf in (0.2, 0.5, 1.0, 2.0):
        grp = fit_at_fail_strain(g, d, gf)
        if grp is None:
            continue
        out.append(f"g_f = {gf:g}: " + ", ".join(
            f"N = {row['N']} {row['mu_stat_mean']:.4f}" + (f" +- {row['mu_stat_sem']:.4f}" if row["mu_stat_sem"] is not None else "")
            + f" (n={row['samples']})" for row in grp["by_N"]))
        f13 = grp["eq14"]
        if "mu_inf" in f13:
            z1 = (f13["mu_inf"] - eq["mu_inf"]) / math.hypot(f13["mu_inf_err"], eq["mu_inf_err"])
            z2 = (f13["d"] - eq["d"]) / math.hypot(f13["d_err"], eq["d_err"])
            out.append(f"  Eq. 14 on {f13['sizes']} sizes: mu_inf = {f13['mu_inf']:.4f} +- {f13['mu_inf_err']:.4f} vs "
                       f"{eq['mu_inf']} +- {eq['mu_inf_err']} (z = {z1:+.1f} {'agrees' if abs(z1) <= 2 else 'disagrees'}), "
                       f"d = {f13['d']:.2f} +- {f13['d_err']:.2f} vs {eq['d']} +- {eq['d_err']} (z = {z2:+.1f} "
                       f"{'agrees' if abs(z2) <= 2 else 'disagrees'}), chi2/dof = {f13['chi2']:.2f}/{f13['dof']} "
                       f"{fit_verdict(f13['chi2'], f13['dof'])}")
        else:
            out.append(f"  Eq. 14: {f13.get('note', 'not fitted')}")
        cmp = []
        for row in grp["by_N"]:
            if row["mu_stat_sem"] is None:
                continue
            z0 = (row["mu_stat_mean"] - mu0["value"]) / math.hypot(row["mu_stat_sem"], mu0["err"])
            c = f"N = {row['N']}: mu_stat - mu*_0 = {row['mu_stat_mean'] - mu0['value']:+.4f} (z = {z0:+.1f}, " \
                f"{'mu_stat >= mu*_0 holds' if z0 > -2 else 'mu_stat < mu*_0'})"
            if row["N"] in top:
                I, m, se, n = top[row["N"]]
                if se is not None:
                    zt = (row["mu_stat_mean"] - m) / math.hypot(row["mu_stat_sem"], se)
                    c += f", against D's mu*,100 {m:.4f} +- {se:.4f} (I = {I:g}, {n} packs): z = {zt:+.1f}"
            cmp.append(c)
        if cmp:
            out.append("  " + "; ".join(cmp))
    return out


def mu_stat_at(r, gf):
    """a run's mu_stat at fail strain gf (its own, or the exact replay at a smaller one); None beyond its reach"""
    return r["mu_stat"] if r["fail_strain"] == gf else next(
        (c["mu_stat"] for c in r["mu_stat_by_fail_strain"] if c["fail_strain"] == gf), None)


def welch(a, b):
    """b's mean against a's, Welch's t (with a few packs a set's standard error is itself uncertain):
    (stats(a), stats(b), t, its 95 % critical value, dof), or None when the two have no spread"""
    sa, sb = stats(a), stats(b)
    se = math.hypot(sa[2], sb[2])
    if not se > 0:
        return None
    nu = se ** 4 / (sa[2] ** 4 / (sa[3] - 1) + sb[2] ** 4 / (sb[3] - 1))
    return sa, sb, (sb[0] - sa[0]) / se, t_crit(nu), nu


def resolved_welch(a, b):
    """welch(a, b) where both sets reach the fail strain (no None) with two packs or more, else None"""
    return welch(a, b) if None not in a + b and len(a) >= 2 and len(b) >= 2 else None


def pack_sets(by_variant, gf=0.5):
    """Do two sets of packs of one protocol agree? At fail strain gf (the default runs' own), per N and kappa,
    the default runs' packs against the fail2 runs' own packs (those the default runs did not use: prepared
    again from the same seeds by a later engine; their replays at gf are the default protocol)."""
    default, fail2 = by_variant.get("", []), by_variant.get("fail2", [])
    used = {pack_id(r) for r in default}
    lines = []
    for N, k in sorted({(r["N"], r["kappa"]) for r in default}):
        a = [mu_stat_at(r, gf) for r in default if (r["N"], r["kappa"]) == (N, k) and not r.get("ordered")]
        b = [mu_stat_at(r, gf) for r in fail2 if (r["N"], r["kappa"]) == (N, k) and not r.get("ordered")
             and pack_id(r) not in used]
        w = resolved_welch(a, b)
        if w is None:
            continue
        sa, sb, t, tc, nu = w
        lines.append(f"N = {N}, kappa = {k:.3g}, mu_stat at g_f = {gf:g}: the default runs' packs {sa[0]:.4f} +- {sa[2]:.4f} "
                     f"(n={sa[3]}), the fail2 runs' own packs {sb[0]:.4f} +- {sb[2]:.4f} (n={sb[3]}): difference "
                     f"{sb[0] - sa[0]:+.4f}, {t:+.2f} standard errors; Welch's t against +-{tc:.2f} ({nu:.1f} dof, 95 %): "
                     f"{'the two sets agree' if abs(t) <= tc else 'the two sets of packs differ'}")
    if not lines:
        return []
    return ["", "## two sets of packs, one protocol: the default runs' packs against the fail2 runs' own (prepared again",
            "## from the same seeds by a later engine), at the default runs' fail strain"] + lines


def fail2old_pairs(by_variant, gf=0.5):
    """The default runs' packs run again by a later engine (fail2old): (default run, fail2old run, mu_stat of
    each at gf) per pack, shear-ordered samples and runs that do not reach gf left out."""
    by_pack = {pack_id(r): r for r in by_variant.get("", []) if not r.get("ordered")}
    pairs = [(by_pack[pack_id(r)], r) for r in by_variant.get("fail2old", []) if pack_id(r) in by_pack and not r.get("ordered")]
    return [(x, y, mu_stat_at(x, gf), mu_stat_at(y, gf)) for x, y in pairs
            if None not in (mu_stat_at(x, gf), mu_stat_at(y, gf))]


def mean_difference(diffs):
    """'mean difference D +- SE (Z standard errors)' of paired differences (no error with one pair)"""
    line = f"mean difference {sum(diffs) / len(diffs):+.4f}"
    if len(diffs) >= 2:
        sd = stats(diffs)
        line += f" +- {sd[2]:.4f} ({sd[0] / sd[2]:+.1f} standard errors)" if sd[2] else " (no spread)"
    return line


def same_packs(by_variant, gf=0.5):
    """Packs or engine? The fail2old runs are this engine's runs on the default runs' own packs (regenerated
    bit for bit by the revisions that made them): pack by pack against the default runs (the earlier engine,
    the same pack: a chaotic run on another engine is another trajectory of it), and, with this engine, the
    default runs' packs against the fail2 runs' own."""
    used = {pack_id(r) for r in by_variant.get("", [])}
    every = fail2old_pairs(by_variant, gf)
    lines = []
    for N, k in sorted({(y["N"], y["kappa"]) for _, y, _, _ in every}):
        pairs = [(y, va, vb) for _, y, va, vb in every if (y["N"], y["kappa"]) == (N, k)]
        b = [vb for _, _, vb in pairs]
        each = ", ".join(f"seed {y['seed']} {va:.3f} -> {vb:.3f}" for y, va, vb in pairs)
        line = (f"N = {N}, kappa = {k:.3g}, mu_stat at g_f = {gf:g}, the same packs on the earlier engine -> this one: {each}; "
                + mean_difference([vb - va for _, va, vb in pairs]))
        new = [mu_stat_at(r, gf) for r in by_variant.get("fail2", []) if (r["N"], r["kappa"]) == (N, k) and not r.get("ordered")
               and pack_id(r) not in used]
        w = resolved_welch(b, new)
        if w is not None:
            sa, sb, t, tc, nu = w
            line += (f"; this engine, the default runs' packs {sa[0]:.4f} +- {sa[2]:.4f} (n={sa[3]}) against the fail2 runs' "
                     f"own {sb[0]:.4f} +- {sb[2]:.4f} (n={sb[3]}): {t:+.2f} standard errors, Welch's t against +-{tc:.2f} "
                     f"({nu:.1f} dof): {'the two sets agree' if abs(t) <= tc else 'the two sets of packs differ'}")
        lines.append(line)
    if not lines:
        return []
    return ["## packs or engine: the default runs' packs, regenerated bit for bit, run again by this engine (fail2old)"] + lines


def earlier_engines(here, by_variant, gf=0.5):
    """Packs or engine, the other way round: an earlier engine revision REV runs the fail2 runs' own packs
    (docs/data/static_engine_REV, scripts/static_engine_check.sh), pack by pack against the fail2 runs; then
    every pack run by both an earlier and a later engine (these and the fail2old pairs), one paired t test
    of later minus earlier: does the engine move mu_stat?"""
    fail2 = {pack_id(r): r for r in by_variant.get("fail2", []) if not r.get("ordered")}
    every = [(va, vb) for _, _, va, vb in fail2old_pairs(by_variant, gf)]  # (earlier, later) mu_stat of one pack
    lines = []
    for folder in sorted(glob.glob(os.path.join(here, "docs", "data", "static_engine_*"))):
        rev = os.path.basename(folder)[len("static_engine_"):]
        runs = [json.load(open(f)) for f in sorted(glob.glob(os.path.join(folder, "S_*.json")))]
        for N, k in sorted({(r["N"], r["kappa"]) for r in runs}):
            pairs = [(r, fail2[pack_id(r)]) for r in runs if (r["N"], r["kappa"]) == (N, k) and pack_id(r) in fail2
                     and not r.get("ordered") and None not in (mu_stat_at(r, gf), mu_stat_at(fail2[pack_id(r)], gf))]
            if not pairs:
                continue
            values = [(mu_stat_at(x, gf), mu_stat_at(y, gf)) for x, y in pairs]
            each = ", ".join(f"seed {x['seed']} {va:.3f} -> {vb:.3f}" for (x, _), (va, vb) in zip(pairs, values))
            lines.append(f"N = {N}, kappa = {k:.3g}, mu_stat at g_f = {gf:g}, the fail2 runs' packs on the earlier engine {rev} -> "
                         f"the fail2 runs' engine: {each}; " + mean_difference([vb - va for va, vb in values]))
            every += values
    if not lines:
        return []
    diffs = [b - a for a, b in every]
    sd = stats(diffs)
    verdict = ""
    if sd[2]:
        t, tc = sd[0] / sd[2], t_crit(len(diffs) - 1)
        verdict = (f" +- {sd[2]:.4f}: {t:+.2f} standard errors, paired t against +-{tc:.2f} ({len(diffs) - 1} dof, 95 %): "
                   + ("the engine moves mu_stat" if abs(t) > tc else "no engine effect shown"))
    return ["## packs or engine, the other way round: the fail2 runs' packs, prepared again bit for bit by this engine,",
            "## run by an earlier engine (scripts/static_engine_check.sh)"] + lines + [
        f"every pack run by an earlier and a later engine (these and the fail2old packs, {len(diffs)} packs), mu_stat at "
        f"g_f = {gf:g}, later minus earlier: mean {sd[0]:+.4f}{verdict}"]


def pack_revisions(here, by_variant, gf=0.5):
    """Packs or engine, a third way: an earlier revision REV's procedure O prepares packs of further seeds
    (docs/data/static_packs_REV, scripts/static_engine_check.sh ROLE=packs), run by a later engine; with the
    fail2old runs (the default runs' own packs, which REV's procedure O made, on a later engine) they are
    the earlier revisions' packs, set against the fail2 runs' own, all run by later engines."""
    lines = []
    fail2 = [r for r in by_variant.get("fail2", []) if not r.get("ordered")]
    old = [r for r in by_variant.get("fail2old", []) if not r.get("ordered")]
    for folder in sorted(glob.glob(os.path.join(here, "docs", "data", "static_packs_*"))):
        runs = [json.load(open(f)) for f in sorted(glob.glob(os.path.join(folder, "S_*.json")))]
        for N, k in sorted({(r["N"], r["kappa"]) for r in runs}):
            mine = [r for r in runs + old if (r["N"], r["kappa"]) == (N, k) and not r.get("ordered")]
            a = [mu_stat_at(r, gf) for r in mine]
            b = [mu_stat_at(r, gf) for r in fail2 if (r["N"], r["kappa"]) == (N, k)]
            w = resolved_welch(a, b)
            if w is None:
                continue
            sa, sb, t, tc, nu = w
            each = ", ".join(f"seed {r['seed']} {mu_stat_at(r, gf):.3f}" for r in mine)
            lines.append(f"N = {N}, kappa = {k:.3g}, mu_stat at g_f = {gf:g}, on later engines: the packs of the earlier "
                         f"revisions ({each}) {sa[0]:.4f} +- {sa[2]:.4f} (n={sa[3]}), the fail2 runs' own {sb[0]:.4f} +- "
                         f"{sb[2]:.4f} (n={sb[3]}): difference {sb[0] - sa[0]:+.4f}, {t:+.2f} standard errors; Welch's t "
                         f"against +-{tc:.2f} ({nu:.1f} dof, 95 %): "
                         + ("the two sets agree" if abs(t) <= tc else "the two sets of packs differ"))
    if not lines:
        return []
    return ["## packs or engine, a third way: the earlier revisions' packs (the default runs' own, and more seeds",
            "## prepared by that revision: scripts/static_engine_check.sh ROLE=packs) against the fail2 runs' own"] + lines


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--") and a != granular_path(sys.argv)]
    d = args[0]
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    paper = json.load(open(os.path.join(here, "docs", "data", "paper_values.json")))
    table4 = {r["N"]: r for r in paper["table_VI"]["rows"]}
    by_variant = {}
    for f in sorted(glob.glob(os.path.join(d, "S_*.json"))):
        by_variant.setdefault(variant_of(f), []).append(json.load(open(f)))
    out = ["# procedure S: mu_stat against the fail strain (scripts/static_calibration.py %s)" % os.path.relpath(d, here)]
    for v in sorted(by_variant):
        runs = by_variant[v]
        fails = sorted({c["fail_strain"] for r in runs for c in r["mu_stat_by_fail_strain"]})
        r0 = runs[0]
        label = "%s (method %s, shear law %s%s, max rate %g)" % (
            v or "default", r0.get("method", "dynamics"), r0.get("shear_law", "?"),
            (", I_S = %g, dtau_S = %g" % (r0["creep_rate"], r0["creep_stress"])) if "creep_rate" in r0 else "",
            r0["max_rate"])
        out.append("")
        out += table(runs, fails, table4, label)
    out += pack_sets(by_variant) + same_packs(by_variant) + earlier_engines(here, by_variant) + pack_revisions(here, by_variant)
    out += size_law(d, by_variant, paper, granular_path(sys.argv), here)
    text = "\n".join(out) + "\n"
    doc = os.path.join(here, "docs", "validation.md")
    rel = os.path.relpath(d, here)
    if check_or_update(doc, "static_calibration.py", "```\n" + text + "```\n", sys.argv, rel,
                       "scripts/static_calibration.py " + rel):
        return
    open(os.path.join(d, "calibration.txt"), "w").write(text)
    print(text, end="")


if __name__ == "__main__":
    main()
