#!/usr/bin/env python3
"""Does the strain window set the measured fluctuations? (Table III's Delta mu / mu* at I = 3.2e-5)

Usage: scripts/fluctuation_windows.py [--update | --check]
Reads the time series of procedure-D runs at I = 3.2e-5 (kappa1): the N = 4000 campaign runs
(docs/data/campaign_table3/D_N4000_k39000_s<seed>_I3.2e-05.series.csv), the N = 500 control study's
variants (docs/data/campaign_control, strain 1: barostat mass, null) and the N = 500 reruns of
docs/data/fluctuations (the campaign's N = 500 runs, retraced with --series:
the script checks that the rerun's progress lines equal the committed run's log line for line).
For each series, over its steady part (from the campaign run's own strain_transient):
  - the correlation strain of mu: the integrated autocorrelation, summed to its first zero crossing,
    times the sample strain;
  - Delta mu / mu* (the standard deviation of the instantaneous samples over the mean) over the whole
    steady window and over windows of strain w (the windows' mean, relative to the whole).
If mu decorrelates within a strain far below the run's length and short windows give the whole
window's Delta mu / mu*, the run length is not what sets it (the paper ran up to strain ~4).
Then, from the results (docs/data/campaign_table3) and Table III (docs/data/paper_values.json), the
upper tail's shape k = (mu*,100 / mu* - 1) / (Delta mu / mu*) per row, ours per pack and the paper's:
whether a row's fluctuation differs in width alone (same k) or in its excursions (descriptive).
--update writes the block between the fluctuation_windows.py markers of docs/validation.md;
--check (ctest label docs) fails when it is stale.
"""
import bisect
import json
import math
import os
import re
import sys

from fl_csv import read_columns
from generated_block import publish

here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
t3 = os.path.join(here, "docs", "data", "campaign_table3")
fl = os.path.join(here, "docs", "data", "fluctuations")


def mean(x):
    return sum(x) / len(x)


def rel_fluct(x):
    m = mean(x)
    return math.sqrt(sum((v - m) ** 2 for v in x) / len(x)) / m


def corr_samples(x):
    """integrated autocorrelation time in samples: 1/2 + sum of rho(k) up to its first zero crossing"""
    m = mean(x)
    d = [v - m for v in x]
    c0 = sum(v * v for v in d)
    tau = 0.5
    for k in range(1, len(d) // 2):
        rho = sum(d[i] * d[i + k] for i in range(len(d) - k)) / c0
        if rho <= 0:
            break
        tau += rho
    return tau


def retraced(series, log):
    """(equal, compared): the committed run's progress lines ('[shear] strain S / T  mu = M  phi = F')
    against the rerun's series. A line shows the latest sample at its instant, which lies within half
    a unit of S's last printed digit: a line is compared when a sample precedes that interval and
    none falls inside it (the line then shows the last sample before it), up to the rerun's last sample."""
    g, mu, phi = series["strain"], series["mu"], series["phi"]
    equal = compared = 0
    for line in open(log):
        m = re.match(r"\[shear\] strain (\S+) / \S+\s+mu = (\S+)\s+phi = (\S+)", line)
        if not m:
            continue
        label = m.group(1)
        digits = len(label.split(".")[1]) if "." in label else 0
        half = 0.5 * 10.0 ** (-digits) if "e" not in label else 0.5e-4 * float(label)
        lo, hi = float(label) - half, float(label) + half
        if hi > g[-1]:
            break
        a, b = bisect.bisect_left(g, lo), bisect.bisect_left(g, hi)  # g ascends: samples below lo, below hi
        if b > a or a == 0:  # a sample inside the interval, or none before it
            continue
        k = a - 1
        compared += 1
        equal += f"{mu[k]:.4f}" == m.group(2) and f"{phi[k]:.5f}" == m.group(3)
    return equal, compared


lines = []
p = lines.append
long_windows, corr = [], []  # the window ratios at w >= 0.4, and each series' correlation strain
cases = [  # (label, series, the committed campaign run: its transient, and its log for a rerun)
    ("N = 4000, seed 1 (the campaign run)", os.path.join(t3, "D_N4000_k39000_s1_I3.2e-05.series.csv"),
     os.path.join(t3, "D_N4000_k39000_s1_I3.2e-05"), False),
    ("N = 4000, seed 2 (the campaign run)", os.path.join(t3, "D_N4000_k39000_s2_I3.2e-05.series.csv"),
     os.path.join(t3, "D_N4000_k39000_s2_I3.2e-05"), False),
    ("N = 500, seed 1 (rerun with a series)", os.path.join(fl, "D_N500_k39000_s1_I3.2e-05.series.csv"),
     os.path.join(t3, "D_N500_k39000_s1_I3.2e-05"), True),
    ("N = 500, seed 2 (rerun with a series)", os.path.join(fl, "D_N500_k39000_s2_I3.2e-05.series.csv"),
     os.path.join(t3, "D_N500_k39000_s2_I3.2e-05"), True),
]
for f in sorted(os.listdir(t3)):  # N = 500 campaign runs that kept their series (seeds 3, 4)
    m = re.match(r"(D_N500_k39000_s(\d+)_I3\.2e-05)\.series\.csv$", f)
    if m and os.path.exists(os.path.join(t3, m.group(1) + ".json")):
        cases.append((f"N = 500, seed {m.group(2)} (the campaign run)", os.path.join(t3, f), os.path.join(t3, m.group(1)), False))
ctrl = os.path.join(here, "docs", "data", "campaign_control")
for f in sorted(os.listdir(ctrl)) if os.path.isdir(ctrl) else []:  # the N = 500 control study's variants (strain 1)
    m = re.match(r"(D_N500_k39000_s(\d+)_I3\.2e-05_(.+))\.series\.csv$", f)
    if m and os.path.exists(os.path.join(ctrl, m.group(1) + ".json")):
        cases.append((f"N = 500, seed {m.group(2)}, control variant {m.group(3)} (docs/data/campaign_control)",
                      os.path.join(ctrl, f), os.path.join(ctrl, m.group(1)), False))
p("Time series at I = 3.2e-5 (kappa1): mu's correlation strain and Delta mu / mu* over strain windows "
  "(the windows' mean, relative to the whole steady window).")
p("")
for label, series, run, rerun in cases:
    if not os.path.exists(series):
        continue
    res = json.load(open(run + ".json"))
    s = read_columns(series)
    g0 = res["strain_transient"]
    mu = [m for g, m in zip(s["strain"], s["mu"]) if g >= g0]
    dg = res["sample_strain"]
    whole = rel_fluct(mu)
    tau = corr_samples(mu)
    span = len(mu) * dg
    note = ""
    if rerun:
        same, compared = retraced(s, run + ".log")
        note = f"; retraces the committed run: its samples equal {same} of the {compared} progress lines of the committed log they can be matched with"
        mine = os.path.splitext(os.path.splitext(series)[0])[0] + ".json"
        if os.path.exists(mine):
            keys = ["steps", "strain_transient", "mu", "mu_err", "mu_rel_fluct", "mu_top1", "phi", "phi_rel_fluct", "z"]
            r2 = json.load(open(mine))
            equal = [k for k in keys if r2.get(k) == res.get(k)]
            note += f", and its result {len(equal)} of the committed one's {len(keys)} values " + ", ".join(keys) + " bit for bit"
    windows = []
    for w in (0.02, 0.05, 0.1, 0.2, 0.4, 0.8):
        n = int(round(w / dg))
        parts = [mu[k:k + n] for k in range(0, len(mu) - n + 1, n)]
        if len(parts) >= 2:
            ratio = mean([rel_fluct(q) for q in parts]) / whole
            windows.append(f"{w:g}: {ratio:.3f} ({len(parts)})")
            if w >= 0.4:
                long_windows.append(ratio)
    corr.append((label.split(" (")[0], tau * dg))
    p(f"- {label}: steady strain {g0:.2f} to {g0 + span:.2f} ({len(mu)} samples{note}); Delta mu / mu* = {whole:.4f} "
      f"(the campaign run over its whole steady part: {res['mu_rel_fluct']:.4f}); correlation strain "
      f"{tau * dg:.4f} ({tau:.1f} samples, {span / (tau * dg):.0f} correlation strains in the window); "
      f"windows of strain w: " + ", ".join(windows))
if long_windows:
    p("")
    dev = max(abs(1 - r) for r in long_windows)
    p(f"Summary: correlation strains {', '.join(f'{n} {c:.4f}' for n, c in dict(corr).items())}; "
      f"windows of strain 0.4 and 0.8 give {min(long_windows):.3f} to {max(long_windows):.3f} of the whole steady window's "
      f"Delta mu / mu* ({len(long_windows)} ratios): past a strain of 0.4 the window changes the measured fluctuation by "
      f"{100 * dev:.1f} % at most, so a run's length (a steady strain of ~1.7 here, up to ~4 in the paper) does not set it.")
# The upper tail's shape: k = (mu*,100 / mu* - 1) / (Delta mu / mu*), the top percentile's excess in
# standard deviations (a Gaussian gives 2.665), ours per pack (campaign_table3) against the paper's
# (Table III); descriptive, not a verdict: a run's top percentile spans few independent excursions.
paper = json.load(open(os.path.join(here, "docs", "data", "paper_values.json")))["table_III"]["rows"]
tails = []
results = []  # (N, I, result) of every campaign_table3 run, read once
for f in sorted(os.listdir(t3)):
    m = re.match(r"D_N(\d+)_k39000_s\d+_I([0-9.e-]+)\.json$", f)
    if m:
        results.append((int(m.group(1)), float(m.group(2)), json.load(open(os.path.join(t3, f)))))
for row in sorted(paper, key=lambda r: (r["N"], -r["I"])):
    ours = [(r["mu_top1"] / r["mu"] - 1) / r["mu_rel_fluct"] for N, I, r in results
            if N == row["N"] and math.isclose(I, row["I"], rel_tol=1e-6) and r.get("mu_top1") and r.get("mu_rel_fluct")]
    if ours:
        tails.append((row, (row["mu_top1"] / row["mu"] - 1) / row["dmu_rel"], ours))
if tails:
    p("")
    p("The upper tail's shape, k = (mu*,100 / mu* - 1) / (Delta mu / mu*): how many standard deviations the top percentile "
      "lies above the mean (a Gaussian gives 2.665); ours per pack (docs/data/campaign_table3), the paper's from its Table III "
      "(descriptive, not judged: a run's top percentile spans few independent excursions):")
    p("")
    p("| N | I | k, paper | k, ours (packs) | paper - ours |")
    p("|---|---|---|---|---|")
    for row, kp, ours in tails:
        note = " (the paper's run is shear-ordered)" if row.get("ordered") else ""
        p(f"| {row['N']} | {row['I']:g} | {kp:.2f}{note} | {', '.join(f'{k:.2f}' for k in ours)} | {kp - mean(ours):+.2f} |")
    cmp = [(kp - mean(o), row) for row, kp, o in tails if not row.get("ordered")]
    d, row = max(cmp, key=lambda c: abs(c[0]))
    rest = max(abs(c[0]) for c in cmp if c[1] is not row)
    spread = max(max(o) - min(o) for _, _, o in tails if len(o) > 1)
    p("")
    p(f"The largest difference is at N = {row['N']}, I = {row['I']:g} ({d:+.2f}; at the other {len(cmp) - 1} disordered rows "
      f"at most {rest:.2f}; packs of ours at one row differ by up to {spread:.2f}): "
      + (f"there the paper's top percentile stands further above its mean than ours does, by more than our packs differ — "
         f"a hint, not a finding, that the paper's series held rarer, larger upward excursions than ours rather than a "
         f"broader distribution of the same shape" if abs(d) > spread else
         "within what our packs at one row differ by: the tail's shape does not tell the two apart") + ".")
publish("fluctuation_windows.py", "\n".join(lines) + "\n", sys.argv, "the time series of docs/data/campaign_table3 and docs/data/fluctuations",
        "scripts/fluctuation_windows.py")
