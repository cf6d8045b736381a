#!/usr/bin/env python3
"""Procedure O (isotropic packs, paper Sec. III.C-D) against the paper: Phi_iso at N = 4000 (five samples
per kappa, Sec. III.D: mean and standard deviation) and the size law Phi_iso(N) = Phi_iso,inf - k_0 N^-1/2
(eq_phiNiso, fitted on kappa1 packs with N >= 500), from every committed procedure-O summary.

Usage: scripts/procedure_o_summary.py [--update | --check]
Folders and their cell law (the JSON files of the earlier eras carry neither a provenance block nor the
scene; their folder's PROVENANCE.md names the law): docs/data/validation (first-order),
docs/data/validation/inertial (inertial), docs/data/static_creep (first-order: calibrate_static.sh's
PREP_OPTS), docs/data/campaign_table3 and docs/data/campaign_fits (inertial; newer files say so in their
`scene`). A group is one (N, kappa, cell law); a seed counts once per group (the first folder above that
has it), since the same seed's initial gas relaxed twice is not an independent pack.
z = (ours - paper) / sqrt(se_ours^2 + se_paper^2): at N = 4000 se_paper = std / sqrt(5); for the size law
se_paper = sqrt(err(Phi_inf)^2 + (err(k_0) / sqrt N)^2). Only packs that reached the paper's equilibrium
criteria count (equilibrium: true). --update writes the block between the procedure_o_summary.py markers of
docs/validation.md; --check (ctest label docs) fails when it is stale.
"""
import glob
import json
import math
import os
import sys

from generated_block import publish

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
FOLDERS = [("docs/data/campaign_table3", "inertial"), ("docs/data/campaign_fits", "inertial"),
           ("docs/data/validation/inertial", "inertial"), ("docs/data/static_creep", "first-order"),
           ("docs/data/validation", "first-order")]
# packs made by a rule the current code no longer has (docs/data/validation/PROVENANCE.md)
EXCLUDED = {"docs/data/validation/O_N1372_k3.9e4_s1.json": "the earlier controller rule (validation/PROVENANCE.md)"}


def law_of(j, folder_law):
    return j.get("scene", {}).get("cell", {}).get("cell_law", folder_law)


def main(argv):
    pv = json.load(open(os.path.join(HERE, "docs", "data", "paper_values.json")))
    iso4000, size = pv["phi_iso_N4000"], pv["eq_phiNiso"]
    groups, seen, not_eq = {}, set(), []
    for folder, folder_law in FOLDERS:
        for f in sorted(glob.glob(os.path.join(HERE, folder, "O_*.json"))):
            if os.path.getsize(f) == 0 or os.path.relpath(f, HERE) in EXCLUDED:
                continue
            j = json.load(open(f))
            law = law_of(j, folder_law)
            if not j.get("equilibrium", False):
                not_eq.append(os.path.relpath(f, HERE))
                continue
            key = (j["N"], round(j["kappa"]), law)
            if (key, j["seed"]) in seen:
                continue
            seen.add((key, j["seed"]))
            j["_file"] = os.path.relpath(f, HERE)
            groups.setdefault(key, []).append(j)
    out = ["Procedure O against the paper (`docs/data/paper_values.json`: phi_iso_N4000, eq_phiNiso; |z| <= 2 agrees):", "",
           "| N | kappa | cell law | packs (seeds) | Phi_iso | z_backbone | rattlers | steps | wall s | against the paper |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    verdicts = []
    for (N, kappa, law) in sorted(groups, key=lambda k: (k[2], k[1], k[0])):
        js = sorted(groups[(N, kappa, law)], key=lambda j: j["seed"])
        xs = [j["phi"] for j in js]
        n = len(xs)
        m = sum(xs) / n
        se = math.sqrt(sum((x - m) ** 2 for x in xs) / (n - 1) / n) if n > 1 else None
        cells = []
        kname = "kappa1" if kappa == 39000 else "kappa2" if kappa == 8400 else None
        if N == 4000 and kname and se is not None:
            p = iso4000[kname]
            zv = (m - p["value"]) / math.hypot(se, p["std"] / math.sqrt(5))
            cells.append(f"Sec. III.D {p['value']} ± {p['std']} (std, 5 samples): z = {zv:+.1f}")
            verdicts.append((N, kappa, law, "Phi_iso(N = 4000)", zv))
        if kappa == 39000 and N >= 500 and se is not None:
            law_v = size["phi_inf"] - size["k0"] / math.sqrt(N)
            law_e = math.hypot(size["phi_inf_err"], size["k0_err"] / math.sqrt(N))
            zv = (m - law_v) / math.hypot(se, law_e)
            cells.append(f"eq_phiNiso {law_v:.5f} ± {law_e:.5f}: z = {zv:+.1f}")
            verdicts.append((N, kappa, law, "eq_phiNiso", zv))
        if se is None:
            cells.append("one pack: no error, no verdict")
        zb = [j["z_backbone"] for j in js]
        rat = [100 * j["rattler_fraction"] for j in js]
        st = [j["steps"] for j in js]
        wall = [j["wall_s"] for j in js]
        out.append(f"| {N} | {kappa:.3g} | {law} | {n} ({', '.join(str(j['seed']) for j in js)}) | "
                   f"{m:.5f}" + (f" ± {se:.5f}" if se is not None else "") + f" | {min(zb):.3f}–{max(zb):.3f} | "
                   f"{min(rat):.2f}–{max(rat):.2f} % | {sum(st) / n / 1e6:.2f} M | {min(wall):.0f}–{max(wall):.0f} | "
                   + "; ".join(cells) + " |")
    out.append("")
    agree = [v for v in verdicts if abs(v[4]) <= 2]
    out.append(f"Verdicts: {len(agree)} of {len(verdicts)} agree" +
               ("; disagreeing: " + "; ".join(f"N = {N}, kappa = {k:.3g}, {law}, {what} (z = {zv:+.1f})"
                                              for N, k, law, what, zv in verdicts if abs(zv) > 2) if len(agree) < len(verdicts) else "")
               + ". Sources: " + ", ".join(sorted({os.path.dirname(j['_file']) for g in groups.values() for j in g})) + "."
               + (" Not at equilibrium, left out: " + ", ".join(not_eq) + "." if not_eq else "")
               + " Left out: " + "; ".join(f"{f} ({why})" for f, why in EXCLUDED.items()) + ".")
    text = "\n".join(out) + "\n"
    publish("procedure_o_summary.py", text, argv, "the procedure-O summaries in docs/data", "scripts/procedure_o_summary.py")


if __name__ == "__main__":
    main(sys.argv[1:])
