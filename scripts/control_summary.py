#!/usr/bin/env python3
"""Control-parameter independence in the slow regime: does a change of ONE control parameter (barostat
mass c_W, the cell's rate cap, the time step) move procedure D's results beyond their error bars?

Usage: scripts/control_summary.py [--check | --update]   (--update writes the generated block of
docs/validation.md; --check exits 1 when it is out of date)

Reads the variants docs/data/campaign_control/D_N<N>_k<kappa>_s<seed>_I<I>_<tag>.json (plan:
docs/data/campaign_control/plan.toml) and, for each, the default run of the same pack and I: in
docs/data/campaign_fits for N = 1372, kappa2 (the runs the Eq. 6 and 11 fits use), in
docs/data/campaign_table3 for N = 500, kappa1 (Table III's rows). A point is (N, kappa, I). Per pack the difference
d = x(variant) - x(default) has the error sqrt(e_v^2 + e_d^2) (blocking errors of the two runs, taken
as independent); over the packs, the mean difference has the larger of that combined blocking error,
the between-pack standard error of d, and the run-to-run scatter measured by the null variant
(dt x (1 + 1e-9): no physical change, another chaotic trajectory of the same pack): rms of its
differences over the packs, / sqrt(packs). The null variant's own verdict compares each pack's
difference with that pack's two blocking errors alone, which says whether one run's blocking errors
are trustworthy here. Verdict: |z| < 2 ->
"does not move". Fluctuations (Delta mu/mu*, Delta Phi/Phi) use their blocking errors
(*_rel_fluct_err) where both runs of every pack have one (results before session 10 lack them: then
the packs' and the null runs' scatter only).
sigma_22's own fluctuation is the controller's (it is set by c_W by design) and is shown, not judged.
At a point that is a row of the paper's Table III (N = 500, kappa1, I = 3.2e-5: where our Delta mu/mu*
is low), each run's Delta mu/mu* (packs averaged; error the larger of their combined blocking errors
and their between-pack standard error) is also set against the paper's: could a control parameter be
what separates them?
"""
import glob
import json
import math
import os
import re
import sys

from generated_block import has_number, publish, wall_text

here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
CTRL = os.path.join(here, "docs", "data", "campaign_control")
REFS = {(1372, 8400): os.path.join(here, "docs", "data", "campaign_fits"),  # (N, kappa) -> the default runs
        (500, 39000): os.path.join(here, "docs", "data", "campaign_table3")}
TAGS = {  # tag -> what it changes (the plan's options)
    "m0.001": "c_W 0.01 -> 0.001",
    "m0.1": "c_W 0.01 -> 0.1",
    "cap0.01": "rate cap 1e-3 -> 1e-2",
    "dt0.5": "dt -> dt/2",
    "cd0.5": "zeta_c 0.05 -> 0.5",
    "null": "none (dt x (1 + 1e-9))",
}
KEYS = [("mu", "mu_err", "mu*", 4), ("phi", "phi_err", "Phi", 5), ("mu_rel_fluct", "mu_rel_fluct_err", "Delta mu/mu*", 3),
        ("phi_rel_fluct", "phi_rel_fluct_err", "Delta Phi/Phi", 4)]

variants = {}  # ((N, kappa, I), tag) -> [(seed, variant json, default json)]
missing = []
for f in sorted(glob.glob(os.path.join(CTRL, "D_N*_k*_s*_I*_*.json"))):
    m = re.match(r"D_N(\d+)_k(\d+)_s(\d+)_I([0-9.e-]+)_(.+)\.json$", os.path.basename(f))
    if not m:
        continue
    N, kappa, seed, I, tag = int(m.group(1)), int(m.group(2)), int(m.group(3)), float(m.group(4)), m.group(5)
    if (N, kappa) not in REFS:
        missing.append(f"{os.path.basename(f)} (no default campaign for N = {N}, kappa = {kappa})")
        continue
    ref = os.path.join(REFS[(N, kappa)], f"D_N{N}_k{kappa}_s{seed}_I{m.group(4)}.json")
    if not os.path.exists(ref):
        missing.append(os.path.basename(ref))
        continue
    variants.setdefault(((N, kappa, I), tag), []).append((seed, json.load(open(f)), json.load(open(ref))))


def label(pt):
    """a point as the table writes it: N, kappa, I"""
    return f"N = {pt[0]}, κ = {pt[1]:g}, I = {pt[2]:g}"


def null_scatter(pt, key):
    """the run-to-run scatter of one pack's difference: rms of the null variant's differences at the point"""
    ds = [v[key] - r[key] for _, v, r in variants.get((pt, "null"), [])]
    return math.sqrt(sum(d * d for d in ds) / len(ds)) if ds else float("nan")


def pack_mean(values, errors, scatter=float("nan")):
    """the mean over packs of one value per pack, and its error: the larger of the packs' errors combined
    (none when a pack lacks one), the between-pack standard error and a per-pack run-to-run scatter / sqrt(packs)"""
    n = len(values)
    m = sum(values) / n
    within = math.sqrt(sum(e * e for e in errors)) / n if all(math.isfinite(e) for e in errors) else float("nan")
    between = math.sqrt(sum((v - m) ** 2 for v in values) / (n - 1)) / math.sqrt(n) if n > 1 else float("nan")
    errs = [x for x in (within, between, scatter / math.sqrt(n)) if math.isfinite(x)]
    return m, (max(errs) if errs else float("nan"))


def difference(pairs, key, ek, scatter=float("nan")):
    """mean over packs of x(variant) - x(default), its error (see the header), the default's mean"""
    both = ek and all(has_number(v, ek) and has_number(r, ek) for _, v, r in pairs)
    mean, err = pack_mean([v[key] - r[key] for _, v, r in pairs],
                          [math.sqrt(v[ek] ** 2 + r[ek] ** 2) if both else float("nan") for _, v, r in pairs], scatter)
    return mean, err, sum(r[key] for _, _, r in pairs) / len(pairs)


out = []
p = out.append
p("| N, κ, I | change | packs | " + " | ".join(f"{lab}: default → variant (Δ, z)" for _, _, lab, _ in KEYS) + " | Δσ22/σ22 default → variant |")
p("|---|---|---|" + "---|" * len(KEYS) + "---|")
moved, held, unjudged, identical = [], [], [], []
for (pt, tag) in sorted(variants, key=lambda k: (-k[0][0], -k[0][2], list(TAGS).index(k[1]) if k[1] in TAGS else 99, k[1])):
    pairs = variants[(pt, tag)]
    cells = []
    for key, ek, lab, dg in KEYS:
        # the null variant against blocking errors only; the others also against its scatter
        d, e, base = difference(pairs, key, ek, float("nan") if tag == "null" else null_scatter(pt, key))
        var = base + d
        if math.isfinite(e) and e > 0:
            z = d / e
            cells.append(f"{base:.{dg}f} → {var:.{dg}f} ({d:+.{dg}f} ± {e:.{dg}f}, z = {z:+.1f})")
            if tag != "null":  # the null run's own verdict is per pack, below
                (moved if abs(z) >= 2 else held).append((pt, tag, lab, z, e / abs(base)))
        else:
            cells.append(f"{base:.{dg}f} → {var:.{dg}f} ({d:+.{dg}f}, 1 pack: no error)")
            unjudged.append((pt, tag, lab))
    if all(v[k] == r[k] for _, v, r in pairs for k, _, _, _ in KEYS):
        identical.append((pt, tag))
    s0 = sum(r["sigma22_rel_fluct"] for _, _, r in pairs) / len(pairs)
    s1 = sum(v["sigma22_rel_fluct"] for _, v, _ in pairs) / len(pairs)
    p(f"| {label(pt)} | {TAGS.get(tag, tag)} | {len(pairs)} | " + " | ".join(cells) + f" | {s0:.2e} → {s1:.2e} |")
p("")
if not variants:
    p("No variant has finished yet (docs/data/campaign_control/plan.toml).")
for pt in sorted({k[0] for k in variants}, key=lambda pt: (-pt[0], -pt[2])):
    if (pt, "null") in variants:
        # each pack's null difference in units of its two runs' blocking errors (the errors a single run reports)
        nulls = variants[(pt, "null")]
        zs = {lab: [(v[key] - r[key]) / math.hypot(v[ek], r[ek]) for _, v, r in nulls]
              for key, ek, lab, _ in KEYS if all(has_number(v, ek) and has_number(r, ek) for _, v, r in nulls)}
        worst = max(abs(z) for v in zs.values() for z in v)
        p(f"- {label(pt)}: the null run (no physical change) differs from the default, pack by pack, by " +
          "; ".join(f"{lab} z = " + ", ".join(f"{z:+.1f}" for z in v) for lab, v in zs.items()) +
          " in units of the two runs' blocking errors: " +
          ("consistent with them" if worst < 2 else
           f"one run's blocking error understates the run-to-run scatter (|z| up to {worst:.1f}; "
           f"{len(variants[(pt, 'null')])} pair(s) of runs: an indication, not a measured factor)") +
          "; the variants are judged against the null runs' scatter too")
    h = [x for x in held if x[0] == pt]
    mv = [x for x in moved if x[0] == pt]
    if (h or mv) and (pt, "null") not in variants:
        p(f"- {label(pt)}: no null run here yet: the differences below are judged against the blocking errors (and the "
          f"packs' scatter) only, which the null runs at other points show can be too small")
    if mv:
        p(f"- {label(pt)}: MOVES beyond 2 errors: " + "; ".join(f"{lab} under {TAGS.get(t, t)} (z = {z:+.1f})" for _, t, lab, z, _ in mv)
          + (f"; the other {len(h)} comparisons do not move" if h else "")
          + f" ({len(mv)} of {len(mv) + len(h)} beyond |z| = 2, where chance alone gives ~{0.0455 * (len(mv) + len(h)):.1f})")
    elif h:
        res = ", ".join(f"{lab} {100 * max(r for _, _, l2, _, r in h if l2 == lab):.2g} %" for lab in dict.fromkeys(x[2] for x in h))
        p(f"- {label(pt)}: no result moves beyond 2 errors under {', '.join(dict.fromkeys(TAGS.get(x[1], x[1]) for x in h))}"
          f" ({len(h)} comparisons, |z| ≤ {max(abs(x[3]) for x in h):.1f}); resolution (largest error of a difference,"
          f" relative): {res}")
    same = [t for J, t in identical if J == pt]
    if same:
        p(f"- {label(pt)}: identical to the default to the last digit under " + ", ".join(TAGS.get(t, t) for t in same) +
          " (the change never acts at this point: e.g. a rate cap the cell never reaches)")
    u = [x for x in unjudged if x[0] == pt]
    if u:
        p(f"- {label(pt)}: not judged (one pack, no error bar): " + ", ".join(f"{lab} under {TAGS.get(t, t)}" for _, t, lab in u))
# Where a point is one of Table III's rows (kappa1), each run's Delta mu/mu* against the paper's: does any
# control parameter bring it there? (the variant's packs averaged; error the larger of their blocking
# errors combined and their between-pack standard error)
table3 = json.load(open(os.path.join(here, "docs", "data", "paper_values.json")))["table_III"]["rows"]
for pt in sorted({k[0] for k in variants}, key=lambda q: (-q[0], -q[2])):
    row = next((r for r in table3 if r["N"] == pt[0] and pt[1] == 39000 and math.isclose(r["I"], pt[2], rel_tol=1e-6)), None)
    if not row:
        continue
    defaults = {seed: r for (q, _), prs in variants.items() if q == pt for seed, _, r in prs}  # seed -> the default run
    runs = [("the default runs", list(defaults.values()))]
    runs += [(TAGS.get(t, t), [v for _, v, _ in variants[(pt, t)]]) for t in TAGS if (pt, t) in variants]
    judged = []  # (what, mean, error, z)
    for what, rs in runs:
        m, e = pack_mean([r["mu_rel_fluct"] for r in rs], [r.get("mu_rel_fluct_err", float("nan")) for r in rs])
        judged.append((what, m, e, len(rs), (m - row["dmu_rel"]) / e if e > 0 else float("nan")))
    near = [w for w, _, _, _, z in judged if abs(z) < 2]
    p(f"- {label(pt)} is a row of Table III: the paper's Delta mu/mu* {row['dmu_rel']:.4f} against " +
      ", ".join(f"{w} {m:.3f} ± {e:.3f} ({n} pack{'s' if n > 1 else ''}; z = {z:+.1f})" for w, m, e, n, z in judged) +
      (": none within 2 errors of the paper's" if not near else
       ": within 2 errors of the paper's only under " + ", ".join(near)))
if missing:
    p("- default runs missing for: " + ", ".join(sorted(set(missing))))
p("")
p("Cost of each variant (wall s, one core; >= where resumed from a checkpoint that did not keep the earlier time): " + ", ".join(
    f"N{pt[0]}/s{s}/I{pt[2]:g}/{t}: {wall_text(v)} ({v['steps']:.2e} steps)"
    for (pt, t), prs in sorted(variants.items(), key=lambda k: (-k[0][0][0], -k[0][0][2], k[0][1])) for s, v, _ in prs))
publish("control_summary.py", "\n".join(out) + "\n", sys.argv, "docs/data/campaign_control, docs/data/campaign_fits and docs/data/campaign_table3",
        "scripts/control_summary.py")
