#!/usr/bin/env python3
"""Table III (the paper's size study, kappa1, zeta = 0.98) against the N = 4000 and N = 500 campaign.

Usage: scripts/table3_summary.py [DIR] [--granular PATH] [--update | --check]
Reads the paper's Table III from docs/data/paper_values.json (I, N, mu*, dmu/mu*, mu*100, Phi,
dPhi/Phi, Phi100) and the procedure-D results of the
campaign in DIR (default docs/data/campaign_table3: D_N<N>_k<kappa>_s<seed>_I<I>.json, from
`granular campaign docs/data/campaign_table3/plan.toml`). mu* and Phi are `granular fit`'s points
(docs/granular.md: the packs' mean; its error the larger of the blocking errors scaled by the group's
scatter ratio and the between-pack standard error); the fluctuation columns average the packs, with
the larger of the runs' blocking errors (where every run has one) and the between-pack standard
error, the top-percentile columns with the between-pack standard error only; z = (ours - paper) / our error (the paper gives no
error bars in Table III); |z| <= 2 agrees. --update writes the block between the table3_summary.py
markers of docs/validation.md; --check (ctest label docs) fails when it is stale.
"""
import glob
import json
import math
import os
import re
import statistics
import sys

from generated_block import TABLE_III_KEYS, positional, fit_point, pack_point, granular_fit, granular_path, publish, scatter_text, t_crit, wall_text

here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
args = positional(sys.argv[1:])
d = args[0] if args else os.path.join(here, "docs", "data", "campaign_table3")
# ---- the paper's Table III: docs/data/paper_values.json (table_III), typed once (checked cell by cell
# against the paper's LaTeX table at 693bc20, which the repository does not ship)
pv = json.load(open(os.path.join(here, "docs", "data", "paper_values.json")))
paper = {(r["I"], r["N"]): tuple(r[k] for k in TABLE_III_KEYS) + (r.get("ordered", False),)
         for r in pv["table_III"]["rows"]}

# ---- our runs
runs = []
for f in sorted(glob.glob(os.path.join(d, "D_*.json"))):
    m = re.match(r"D_N(\d+)_k([0-9.e+]+)_s(\d+)(?:_z[0-9.e]+)?_I([0-9.e-]+)\.json", os.path.basename(f))
    if m:
        j = json.load(open(f))
        j["_N"], j["_seed"], j["_I"], j["_path"] = int(m.group(1)), int(m.group(3)), float(m.group(4)), f
        runs.append(j)


fit = granular_fit(granular_path(sys.argv), [d]) if runs else {"shear": []}


PAPER_ORDERED = {key for key, row in paper.items() if row[-1]}  # Table III's footnote a: shear-induced ordering (App. C)
cols = [("mu*", "mu", "mu_err", 4), ("dmu/mu*", "mu_rel_fluct", "mu_rel_fluct_err", 4), ("mu*,100", "mu_top1", "mu_top1_err", 4),
        ("Phi", "phi", "phi_err", 5), ("dPhi/Phi", "phi_rel_fluct", "phi_rel_fluct_err", 5), ("Phi,100", "phi_top1", "phi_top1_err", 5)]
out = [f"Table III (`docs/data/paper_values.json`, as in the paper's tex) against `{os.path.relpath(d, here)}` "
       f"(kappa1 = 3.9e4; mean of the packs; mu*, Phi errors from `granular fit`: the larger of the scaled blocking "
       f"error and the between-pack error; fluctuations and top percentiles: the larger of the runs' own errors "
       f"(`*_rel_fluct_err`, `*_top1_err`: docs/granular.md; a run without one, older or below one excursion, takes "
       f"its sibling packs') and the between-pack error; |z| <= 2 agrees):", ""]
out.append("| I | N | packs | " + " | ".join(c[0] for c in cols) + " | <sigma22>/P - 1 |")
out.append("|---|---|---|" + "---|" * (len(cols) + 1))
verdicts, not_compared = [], []
groups = {}  # N -> its `granular fit` group
points = {}  # (I, N) -> (its runs, the paper's row or None)
for (I, N) in sorted({(r["_I"], r["_N"]) for r in runs}, reverse=True):
    rs = [r for r in runs if r["_I"] == I and r["_N"] == N and abs(r["kappa"] - 3.9e4) < 1]
    key = min(paper, key=lambda k: abs(math.log(k[0] / I)) + abs(k[1] - N)) if paper else None
    ref = paper.get(key) if key and abs(math.log(key[0] / I)) < 1e-6 and key[1] == N else None
    points[(I, N)] = (rs, ref)
    cells = []
    # an ordered and a disordered state are different materials: no z between them (App. C)
    ours_ordered = any(r.get("ordered") for r in rs)
    known = all("ordered" in r for r in rs)
    unlike = ref is not None and known and ours_ordered != ((I, N) in PAPER_ORDERED)
    if unlike:
        not_compared.append((I, N, "ours shear-ordered, the paper's not" if ours_ordered else "the paper's run shear-ordered, ours not"))
    grp, fp = fit_point(fit, [r["_path"] for r in rs])
    groups.setdefault(N, grp)
    for q, (lab, k, ek, dig) in enumerate(cols):
        if k in ("mu", "phi"):
            m, e = fp[k], fp[k + "_err"]
        else:  # fluctuations, top percentiles: with the runs' own errors where any run has one (pack_point)
            m, e = pack_point(rs, k, ek)[:2]
        if unlike:
            cells.append(f"{m:.{dig}f} ± {e:.{dig}f} (paper {ref[q]:.{dig}f}: not compared)")
            continue
        if ref is None or not (e > 0):
            cells.append(f"{m:.{dig}f} ± {e:.{dig}f}" if e == e else f"{m:.{dig}f}")
            continue
        z = (m - ref[q]) / e
        cells.append(f"{m:.{dig}f} ± {e:.{dig}f} vs {ref[q]:.{dig}f} (z = {z:+.1f})")
        verdicts.append((I, N, lab, z, 100 * (m - ref[q]) / ref[q]))
    s22, s22e, _ = pack_point(rs, "sigma22_mean", "sigma22_mean_err")
    # shear-induced order (paper App. C, Table III's footnote: N = 500, I = 3.2e-4): ours from the runs'
    # final-state bond order (--bond-order), the paper's from its footnote
    tags = []
    if any("ordered" in r for r in rs):
        tags.append(f"ours ordered: {sum(bool(r.get('ordered')) for r in rs)} of {sum('ordered' in r for r in rs)}")
    if (I, N) in PAPER_ORDERED:
        tags.append("paper's run shear-ordered")
    n_cell = f"{N} ({'; '.join(tags)})" if tags else f"{N}"
    out.append(f"| {I:g} | {n_cell} | {len(rs)} | " + " | ".join(cells) + f" | {s22 - 1:+.5f} ± {s22e:.5f} |")
out.append("")
for N, grp in sorted(groups.items(), reverse=True):
    out.append(f"N = {N}: " + scatter_text(grp))
    out.append("")
if verdicts:
    agree = [v for v in verdicts if abs(v[3]) <= 2]
    out.append(f"Verdicts: {len(agree)} of {len(verdicts)} entries agree (|z| <= 2); disagreeing: " +
               (", ".join(f"I = {I:g} N = {N} {lab} (z = {z:+.1f}, {rel:+.1f} %)" for I, N, lab, z, rel in verdicts
                          if abs(z) > 2) or "none") +
               ". A fluctuation or top-percentile entry of one pack whose result has no blocking error of it has no z; "
               "with two packs the between-pack error is a one-degree-of-freedom estimate (itself uncertain by ~70 %): "
               "read those columns' z as indicative.")
else:
    out.append("Verdicts: no run of the campaign has finished yet.")
# The paper gives Table III no error bars and may have run one pack per entry: then its entry is one draw
# from the spread of packs, and the z above (the paper's value taken as exact) is the strictest reading.
# Where we have >= 3 packs, a disagreeing entry is also placed in our packs' spread: the Student-t
# prediction of one more pack, t = (paper - mean) / (s sqrt(1 + 1/n)) with n - 1 degrees of freedom
# (s: the packs' sample standard deviation, each pack's run-length noise included; a paper run longer
# than ours would scatter less, so this is the lenient reading). Descriptive: the verdicts stay the z's.
spread = []
for I, N, lab, z, rel in verdicts:
    rs, row = points[(I, N)]
    q, k, dig = next((q, c[1], c[3]) for q, c in enumerate(cols) if c[0] == lab)
    vals = [r[k] for r in rs if isinstance(r.get(k), (int, float))]
    if abs(z) <= 2 or len(vals) < 3:
        continue
    n = len(vals)
    mean = sum(vals) / n
    sd = math.sqrt(sum((v - mean) ** 2 for v in vals) / (n - 1))
    ref = row[q]
    t, tc = (ref - mean) / (sd * math.sqrt(1 + 1 / n)), t_crit(n - 1)
    spread.append(f"I = {I:g} N = {N} {lab}: packs " + ", ".join(f"{v:.{dig}f}" for v in vals) +
                  f" (s = {sd:.{dig}f}), paper {ref:.{dig}f}: t = {t:+.1f} against +-{tc:.2f} ({n - 1} dof, 95 %): " +
                  ("inside the packs' spread" if abs(t) <= tc else "outside the packs' spread"))
if spread:
    out.append("")
    out.append("The paper's entry as one more pack (Table III has no error bars; if an entry is one run, it is one draw "
               "from the packs' spread; Student-t prediction from our packs, descriptive, the verdicts stay the z's): " +
               "; ".join(spread) + ".")
if not_compared:
    out.append("")
    out.append("Not compared (one state shear-ordered, the other not: different materials, paper App. C): " +
               "; ".join(f"I = {I:g}, N = {N} ({why})" for I, N, why in not_compared) + ".")
# The between-pack scatter of one point measured with many packs (docs/data/scatter_N500): the spread
# that the physics test check_table3_small.py puts on its two-pack mean, and the paper's entry read two
# ways: exact, and as a two-pack mean (the paper ran two D packs at N = 500: its App. C) drawn from it.
scatter = sorted(glob.glob(os.path.join(here, "docs", "data", "scatter_N500", "D_*.json")))
if scatter:
    js = [json.load(open(f)) for f in scatter]
    I_s, N_s = js[0]["I"], js[0]["N"]
    ref = paper[(I_s, N_s)]
    parts = []
    for lab, key, q, dig in (("mu*", "mu", 0, 5), ("Phi", "phi", 3, 5), ("dmu/mu*", "mu_rel_fluct", 1, 4),
                             ("mu*,100", "mu_top1", 2, 4), ("dPhi/Phi", "phi_rel_fluct", 4, 5), ("Phi,100", "phi_top1", 5, 5)):
        xs, es = [j[key] for j in js], [j.get(key + "_err") for j in js]
        n = len(xs)
        mean, sd = statistics.fmean(xs), statistics.stdev(xs)
        se = sd / math.sqrt(n)
        z_exact = (mean - ref[q]) / se
        z_two = (mean - ref[q]) / math.hypot(se, sd / math.sqrt(2))
        own = [e for e in es if isinstance(e, (int, float)) and e > 0]
        blk = (f"; the runs' mean own error {sum(own) / n:.{dig}f}, s / error {sd * n / sum(own):.2f}" if len(own) == n else "")
        parts.append(f"{lab} {mean:.{dig}f} ± {se:.{dig}f} (s = {sd:.{dig}f}{blk}) against {ref[q]}: "
                     f"{100 * (mean - ref[q]) / ref[q]:+.1f} %, z = {z_exact:+.1f} with the paper's entry exact, "
                     f"{z_two:+.1f} with it a two-pack mean drawn from this spread")
    out.append("")
    out.append(f"Between-pack scatter at N = {N_s}, I = {I_s:g} (`docs/data/scatter_N500`, {len(js)} packs of strain "
               f"{js[0]['strain_total']:.3g}, kappa1; the physics test check_table3_small.py takes s from the packs other "
               "than its own two; the paper ran two D packs per point at N = 500, as its App. C says of I = 3.2e-4): " +
               "; ".join(parts) + ".")
out.append("")
out.append("Cost (wall s / particle-steps / threads, as run beside other jobs on this 2-core machine; >= where resumed "
           "from a checkpoint that did not keep the earlier time): " + ", ".join(
    f"N {r['_N']}/I {r['_I']:g}/s{r['_seed']}: {wall_text(r)} s / "
    f"{r['steps'] * r['N']:.3g} / {r.get('threads', 1)}" for r in runs))
text = "\n".join(out) + "\n"
publish("table3_summary.py", text, sys.argv, os.path.relpath(d, here), "scripts/table3_summary.py")
