#!/usr/bin/env python3
"""Verdicts of the inertial sigma_22 law from the procedure-D runs of scripts/validate_cell.sh.

Usage: scripts/cell_summary.py [DIR] [--granular PATH] [--update]   (--update writes DIR/summary.md and the generated
block of docs/validation.md)

Reads docs/data/cell/D_*.json (or the folder given) and prints, with every number computed here:
  1. the barostat-mass scan at I = 3.2e-2 (mu*, Phi, Delta mu/mu*, Delta|s12|/|s12| against c_W),
  2. <sigma_22>/P - 1 at every I (criterion: within 2e-3),
  3. kappa1 against kappa2 (mu* ratio within 2 %, fluctuations within 10 % at I = 3.2e-2),
  4. Table III's N = 1372 columns against the paper,
  5. the zeta study (Sec. III.F.2).
A point averages its packs; mu* and Phi and their errors are `granular fit`'s (docs/granular.md: the
larger of the mean blocking error sqrt(sum e_i^2)/n, scaled by the group's scatter ratio, and the
between-pack standard error std/sqrt(n)); <sigma_22> and the relative fluctuations take the larger
of their unscaled blocking errors (fluctuations: where every run has one) and the between-pack error
(generated_block.pack_point); the top-percentile columns the between-pack error only.
z = (ours - paper) / our error (the paper gives no error bars in Table III).
"""
import glob
import json
import math
import os
import re
import sys

from generated_block import TABLE_III_KEYS, positional, check_or_update, pack_point, fit_point, granular_fit, granular_path, wall_text

args = positional(sys.argv[1:])
here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
d = args[0] if args else os.path.join(here, "docs", "data", "cell")
runs = []
for f in sorted(glob.glob(os.path.join(d, "D_*.json"))):
    m = re.match(r"D_k([0-9.e]+)_s(\d+)_I([0-9.e-]+)(?:_(.*))?\.json", os.path.basename(f))
    if not m:
        continue
    j = json.load(open(f))
    j["_kappa"], j["_seed"], j["_I"], j["_tag"], j["_path"] = m.group(1), int(m.group(2)), float(m.group(3)), m.group(4) or "", f
    runs.append(j)

K2, K1 = "8.4e3", "3.9e4"
# Table III, N = 1372 (kappa1, zeta = 0.98): mu*, dmu/mu*, mu*100, Phi, dPhi/Phi, Phi100, by I, from
# docs/data/paper_values.json (scripts/table3_summary.py checks it against the paper's tex)
PAPER_1372 = {round(r["I"], 12): tuple(r[k] for k in TABLE_III_KEYS)
              for r in json.load(open(os.path.join(here, "docs", "data", "paper_values.json")))["table_III"]["rows"]
              if r["N"] == 1372}


def pick(kappa, I, tag):
    return [r for r in runs if r["_kappa"] == kappa and abs(r["_I"] - I) < 1e-12 and r["_tag"] == tag]


fit = granular_fit(granular_path(sys.argv), [d]) if runs else {"shear": []}


def point(rs, key, err_key=None):
    """mean over packs, error (larger of within and between), number of packs; mu* and Phi are
    `granular fit`'s points (their blocking errors scaled by the group's scatter ratio)"""
    if key in ("mu", "phi") and err_key:
        q = fit_point(fit, [r["_path"] for r in rs])[1]
        return q[key], q[key + "_err"], q["packs"]
    return pack_point(rs, key, err_key)


def fmt(m, e, digits=4):
    return f"{m:.{digits}f} ± {e:.{digits}f}" if math.isfinite(e) else f"{m:.{digits}f}"


out = []
p = out.append
p("# Inertial sigma_22 law, N = 1372, zeta = 0.98 (scripts/validate_cell.sh; verdicts by scripts/cell_summary.py)")
p("")
p("### 1. Barostat mass at I = 3.2e-2 (default c_W = 0.01, zeta_c = 0.05)")
p("| kappa | c_W | packs | mu* | Phi | Delta mu/mu* | Delta|s12|/|s12| | <s22>/P | Delta s22/s22 |")
p("|---|---|---|---|---|---|---|---|---|")
for k in (K2, K1):
    for tag in ("m0.003", "m0.01", "m0.03", "m0.1", "first-order"):
        rs = pick(k, 0.032, tag)
        if not rs:
            continue
        mu, phi = point(rs, "mu", "mu_err"), point(rs, "phi", "phi_err")
        dmu, ds12 = point(rs, "mu_rel_fluct", "mu_rel_fluct_err"), point(rs, "sigma12_abs_rel_fluct", "sigma12_abs_rel_fluct_err")
        s22, f22 = point(rs, "sigma22_mean", "sigma22_mean_err"), point(rs, "sigma22_rel_fluct", "sigma22_rel_fluct_err")
        p(f"| {k} | {tag[1:] if tag.startswith('m') else tag} | {mu[2]} | {fmt(*mu[:2])} | {fmt(*phi[:2], 5)} | "
          f"{fmt(*dmu[:2], 3)} | {fmt(*ds12[:2], 3)} | {fmt(*s22[:2], 5)} | {fmt(*f22[:2], 3)} |")
def shift(k, key, ek, tags):
    """largest |x(c_W) - x(0.01)| / combined error over the given c_W tags"""
    ref = pick(k, 0.032, "m0.01")
    if not ref:
        return float("nan")
    r0, worst = point(ref, key, ek), 0.0
    for tag in tags:
        rs = pick(k, 0.032, tag)
        if rs:
            r1 = point(rs, key, ek)
            c = math.hypot(r0[1], r1[1])
            if math.isfinite(c) and c > 0:
                worst = max(worst, abs(r1[0] - r0[0]) / c)
    return worst


for k in (K2, K1):
    for key, ek in (("mu", "mu_err"), ("phi", "phi_err"), ("mu_rel_fluct", None), ("sigma12_abs_rel_fluct", None)):
        light, full = shift(k, key, ek, ("m0.003",)), shift(k, key, ek, ("m0.003", "m0.03", "m0.1"))
        if full < 2:
            v = "independent of the barostat mass over c_W = 0.003 ... 0.1"
        elif light < 2:
            v = "converged for c_W <= 0.01 (0.003 against 0.01), but moves for heavier cells"
        else:
            v = "DEPENDS on the barostat mass even for the lightest cells"
        p(f"- kappa {k}, {key}: |x(0.003) - x(0.01)| = {light:.2f}, largest over 0.003 ... 0.1 = {full:.2f} combined errors -> {v}")
p("")
p("### 2. <sigma_22>/P - 1 at every I (criterion |.| < 2e-3)")
p("| kappa | I | packs | <s22>/P - 1 | verdict |")
p("|---|---|---|---|---|")
for k in (K2, K1):
    for I, tag in ((3.2e-4, ""), (3.2e-3, ""), (3.2e-2, "m0.01"), (0.1, ""), (0.32, ""), (0.56, "")):
        rs = pick(k, I, tag)
        if not rs:
            continue
        m, e, n = point(rs, "sigma22_mean", "sigma22_mean_err")
        if abs(m - 1) < 2e-3 and e < 2e-3:
            verdict = "within 2e-3"
        elif abs(m - 1) < 2 * e:
            verdict = f"consistent with P ({abs(m - 1) / e:.1f} errors) but the error exceeds 2e-3: longer runs needed"
        else:
            verdict = f"MISSES P ({abs(m - 1) / e:.1f} errors)"
        p(f"| {k} | {I:g} | {n} | {m - 1:+.5f} ± {e:.5f} | {verdict} |")
p("")
p("### 3. kappa1 against kappa2 (paper Sec. III.F.1: mu* within 2 %, fluctuations alike)")
p("| I | mu*(k1)/mu*(k2) - 1 | Delta mu/mu* k1 / k2 - 1 | Delta|s12|/|s12| k1 / k2 - 1 |")
p("|---|---|---|---|")
for I, tag in ((3.2e-4, ""), (3.2e-3, ""), (3.2e-2, "m0.01"), (0.1, ""), (0.32, ""), (0.56, "")):
    a, b = pick(K1, I, tag), pick(K2, I, tag)
    if not a or not b:
        continue
    m1, m2 = point(a, "mu", "mu_err"), point(b, "mu", "mu_err")
    r = m1[0] / m2[0] - 1
    re_ = math.hypot(m1[1] / m2[0], m1[0] * m2[1] / m2[0] ** 2)
    f1, f2 = point(a, "mu_rel_fluct")[0], point(b, "mu_rel_fluct")[0]
    g1, g2 = point(a, "sigma12_abs_rel_fluct")[0], point(b, "sigma12_abs_rel_fluct")[0]
    fv = "within 10 %" if abs(f1 / f2 - 1) < 0.1 else "beyond 10 %"
    gv = "within 10 %" if abs(g1 / g2 - 1) < 0.1 else "beyond 10 %"
    p(f"| {I:g} | {r:+.4f} ± {re_:.4f} ({'within 2 %' if abs(r) < 0.02 else 'beyond 2 %'}) | {f1 / f2 - 1:+.3f} ({fv}) | {g1 / g2 - 1:+.3f} ({gv}) |")
p("")
p("### 4. Table III, N = 1372, against the paper (kappa1; our kappa2 rows for comparison)")
p("| kappa | I | packs | mu* (paper) | Delta mu/mu* (paper) | mu*,100 (paper) | Phi (paper) | Delta Phi/Phi (paper) | Phi,100 (paper) |")
p("|---|---|---|---|---|---|---|---|---|")
for k in (K1, K2):
    for I, tag in ((3.2e-5, ""), (3.2e-4, ""), (3.2e-3, ""), (3.2e-2, "m0.01")):
        rs = pick(k, I, tag)
        if not rs:
            continue
        pp = PAPER_1372[round(I, 12)]
        cells = []
        for (key, ek), ref in zip((("mu", "mu_err"), ("mu_rel_fluct", "mu_rel_fluct_err"), ("mu_top1", "mu_top1_err"), ("phi", "phi_err"),
                                    ("phi_rel_fluct", "phi_rel_fluct_err"), ("phi_top1", "phi_top1_err")), pp):
            m, e, n = point(rs, key, ek)
            z = (m - ref) / e if math.isfinite(e) and e > 0 else float("nan")
            cells.append(f"{m:.4f} ({ref}; z = {z:+.1f})" if math.isfinite(z) else f"{m:.4f} ({ref})")
        p(f"| {k} | {I:g} | {len(rs)} | " + " | ".join(cells) + " |")
p("")
p("### 5. zeta study at kappa2 (paper Sec. III.F.2: mu* varies by < 1 % for I < 1e-3, by > 10 % for I > 0.1;")
p("Phi by < 0.1 % for I < 0.01, by up to 30 % for I > 0.1)")
p("| I | zeta | packs | mu* | Phi |")
p("|---|---|---|---|---|")
for I in (1e-3, 0.1, 0.32):
    mus, phis = [], []
    for z, tag in ((0.98, "" if I >= 0.1 else "zeta0.98"), (0.55, "zeta0.55"), (0.25, "zeta0.25"), (0.05, "zeta0.05")):
        rs = pick(K2, I, tag)
        if rs:
            m, f = point(rs, "mu", "mu_err"), point(rs, "phi", "phi_err")
            mus.append(m)
            phis.append(f)
            p(f"| {I:g} | {z} | {len(rs)} | {fmt(*m[:2])} | {fmt(*f[:2], 5)} |")
    if len(mus) == 4:
        lo, hi = min(m[0] for m in mus), max(m[0] for m in mus)
        err = max(m[1] for m in mus)
        var, pvar = (hi - lo) / lo, (max(f[0] for f in phis) - min(f[0] for f in phis)) / min(f[0] for f in phis)
        ihi = max(range(4), key=lambda i: mus[i][0])
        ilo = min(range(4), key=lambda i: mus[i][0])
        comb = math.hypot(mus[ihi][1], mus[ilo][1])
        if I < 0.05:
            if var < 0.01:
                v = "agrees with the paper's < 1 % (stated for I < 1e-3)"
            elif hi - lo < 2 * comb:
                v = (f"the spread is within 2 combined errors ({100 * 2 * comb / lo:.1f} %): consistent with the paper's"
                     " < 1 % (stated for I < 1e-3), errors too large to confirm it")
            else:
                v = "exceeds the paper's 1 % (stated for I < 1e-3)"
        elif I > 0.1:
            v = "agrees with the paper's > 10 %" if var > 0.10 else "below the paper's > 10 %"
        else:
            v = "between the paper's two regimes (its > 10 % is stated for I > 0.1)"
        p(f"- I = {I:g}: mu* varies by {100 * var:.1f} % over zeta = 0.05 ... 0.98 (largest single error {100 * err / lo:.1f} %),"
          f" Phi by {100 * pvar:.2f} % -> {v}")
p("")
p("Cost of each run (wall s, one core; >= where resumed from a checkpoint that did not keep the earlier time): " + ", ".join(
    f"{r['_kappa']}/s{r['_seed']}/I{r['_I']:g}{('/' + r['_tag']) if r['_tag'] else ''}: {wall_text(r)}" for r in runs))
text = "\n".join(out)
doc = os.path.join(here, "docs", "validation.md")
if check_or_update(doc, "cell_summary.py", text.split("\n", 1)[1].strip() + "\n", sys.argv, "docs/data/cell",
                   "scripts/cell_summary.py"):
    sys.exit(0)
if "--update" in sys.argv:
    open(os.path.join(d, "summary.md"), "w").write(text + "\n")
print(text)
