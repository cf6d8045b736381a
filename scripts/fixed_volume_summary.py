#!/usr/bin/env python3
"""Fixed-volume against sigma_22-controlled shear at the same Phi (docs/data/fixed_volume, from
scripts/pack_scatter.sh fixed-volume): per pack, the controlled run A (I = 0.1, N = 500, kappa2, strain 5)
and the fixed-volume run B from A's end at A's mean Phi. The test_shear case "fixed-volume and
sigma_22-controlled shear agree at the same Phi" checks one such pair with single-run errors scaled
by a factor; this block measures that factor and the ensembles' agreement over all packs.

z_mu = (mu_B - mu_A) / hypot(err_A, err_B); z_s22 = (sigma22_B - 1) / hypot(err_B, S err_phi_A) with
S = d ln sigma_22 / d Phi at a fixed shear rate = 2 / (Phi^2 nu e I^nu) (Eq. 11, Table V at the packs'
kappa, as the test). rms(z) = 1 when the blocking errors are right.

    fixed_volume_summary.py [DIR] [--update | --check]
"""
import glob
import json
import math
import os
import re
import statistics
import sys

from generated_block import positional, publish

here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
args = positional(sys.argv[1:])
d = args[0] if args else os.path.join(here, "docs", "data", "fixed_volume")
TEST_FACTOR = 2.0  # tests/test_shear.cpp kSingleRunErrorFactor
src = open(os.path.join(here, "tests", "test_shear.cpp")).read()
m = re.search(r"kSingleRunErrorFactor = ([0-9.]+);", src)
if not m or float(m.group(1)) != TEST_FACTOR:
    sys.exit("tests/test_shear.cpp kSingleRunErrorFactor is not the factor this summary reports on")
table_v = json.load(open(os.path.join(here, "docs", "data", "paper_values.json")))["table_V"]["rows"]

pairs = []
for fa in sorted(glob.glob(os.path.join(d, "A_s*.json")), key=lambda p: int(re.search(r"_s(\d+)", p).group(1))):
    fb = fa.replace("A_s", "B_s")
    if not os.path.exists(fb):
        continue
    a, b = json.load(open(fa)), json.load(open(fb))
    if not b["fixed_volume"] or a["fixed_volume"] or abs(b["phi"] - a["phi"]) > 1e-9:
        sys.exit(f"{fb}: not a fixed-volume run at {fa}'s Phi")
    row = min(table_v, key=lambda r: abs(math.log(r["kappa"] / a["kappa"])))
    S = 2 / (a["phi"] ** 2 * row["nu"] * row["e"] * a["I"] ** row["nu"])
    e_mu = math.hypot(a["mu_err"], b["mu_err"])
    e_s = math.hypot(b["sigma22_mean_err"], S * a["phi_err"])
    ratio = lambda r: r["sigma12_abs_mean"] / r["sigma22_mean"]  # noqa: E731
    pairs.append(dict(seed=a["seed"], dmu=b["mu"] - a["mu"], e_mu=e_mu, dratio=ratio(b) - ratio(a),
                      fl_a=a["sigma22_rel_fluct"], fl_b=b["sigma22_rel_fluct"], s22=b["sigma22_mean"] - 1, e_s=e_s, S=S,
                      I=a["I"], N=a["N"], kappa=a["kappa"], strain=a["strain_total"]))
if len(pairs) < 3:
    sys.exit(f"{d}: {len(pairs)} pairs, need >= 3")


def spread(xs):
    """mean, sample standard deviation and standard error of the mean of xs"""
    sd = statistics.stdev(xs)
    return statistics.fmean(xs), sd, sd / math.sqrt(len(xs))


def rms(xs):
    return math.sqrt(statistics.fmean(x * x for x in xs))


def stats(key, ekey):
    xs = [p[key] for p in pairs]
    zs = [p[key] / p[ekey] for p in pairs]
    mean, sd, se = spread(xs)
    return mean, sd, se, rms(zs), sum(abs(z) <= 3 * TEST_FACTOR for z in zs)


p0 = pairs[0]
out = [f"`docs/data/fixed_volume` ({len(pairs)} packs; N = {p0['N']}, kappa = {p0['kappa']:g}, I = {p0['I']:g}, strain "
       f"{p0['strain']:.3g} each; `scripts/pack_scatter.sh fixed-volume`, the protocol of the test_shear case \"fixed-volume and "
       f"sigma_22-controlled shear agree at the same Phi\"; S = d ln sigma_22 / d Phi = {p0['S']:.0f} from Phi(I), Eq. 11):", ""]
out.append("| quantity | mean over packs | s (packs) | rms of z (single-run errors) | packs within the test's 3 x "
           f"{TEST_FACTOR:g} errors |")
out.append("|---|---|---|---|---|")
st = {key: stats(key, ekey) for key, ekey in (("dmu", "e_mu"), ("s22", "e_s"))}
for lab, key in (("mu_B - mu_A", "dmu"), ("<sigma_22>_B / P - 1", "s22")):
    mean, sd, se, zr, inside = st[key]
    out.append(f"| {lab} | {mean:+.4f} ± {se:.4f} (z = {mean / se:+.1f}) | {sd:.4f} | {zr:.2f} | {inside} of {len(pairs)} |")
ym, ysd, yse = spread([p["dratio"] for p in pairs])
out.append(f"| <abs(sigma_12)>/<sigma_22>, B - A | {ym:+.4f} ± {yse:.4f} (z = {ym / yse:+.1f}) | {ysd:.4f} | (no per-run "
           "error) | |")
out.append("")
fa = statistics.fmean(p["fl_a"] for p in pairs)
fb = statistics.fmean(p["fl_b"] for p in pairs)
rms_mu, rms_s = st["dmu"][3], st["s22"][3]
verdict = lambda mean, se: "agrees" if abs(mean / se) <= 2 else "disagrees"  # noqa: E731
out.append(f"Single runs of strain {p0['strain']:.3g} here have blocking errors about {0.5 * (rms_mu + rms_s):.1f}x too small "
           f"(rms of z {rms_mu:.2f} for mu, {rms_s:.2f} for sigma_22); the test scales them by {TEST_FACTOR:g}. Averaged over "
           f"the packs, the two ensembles agree where the mean's |z| <= 2: mu {verdict(st['dmu'][0], st['dmu'][2])}, "
           f"sigma_22 = P {verdict(st['s22'][0], st['s22'][2])}, the ratio of the mean stresses {verdict(ym, yse)}. "
           "mu is the mean of the per-sample ratio abs(sigma_12)/sigma_22: at fixed volume sigma_22 fluctuates by "
           f"{100 * fb:.0f} % (under the sigma_22 law by {100 * fa:.0f} %), and the mean of the ratio then differs from the "
           "ratio of the means: compare the ensembles on the latter.")
# The barostat mass at I = 0.32 over packs (docs/data/mass_scatter, scripts/pack_scatter.sh mass): the
# scale of the test_shear case "inertial sigma_22 law at I = 0.32 ... barostat mass changes 4x".
md = os.path.join(here, "docs", "data", "mass_scatter")
mp = []
for fa in sorted(glob.glob(os.path.join(md, "D_s*_m0.005.json")), key=lambda p: int(re.search(r"_s(\d+)_", p).group(1))):
    fb = fa.replace("_m0.005", "_m0.02")
    if os.path.exists(fb):
        mp.append((json.load(open(fa)), json.load(open(fb))))
if len(mp) >= 3:
    a0 = mp[0][0]
    out.append("")
    out.append(f"The barostat mass at I = {a0['I']:g} (`docs/data/mass_scatter`, {len(mp)} packs; N = {a0['N']}, kappa = "
               f"{a0['kappa']:g}, strain {a0['strain_total']:.3g}, c_W = 0.005 against 0.02 from each pack; "
               "`scripts/pack_scatter.sh mass`, the protocol of the test_shear case \"inertial sigma_22 law at I = 0.32\", whose "
               "scale is the rms of these differences):")
    out.append("")
    out.append("| light - heavy | mean over packs | rms (about 0) | rms of z (single-run errors) |")
    out.append("|---|---|---|---|")
    for lab, key in (("mu*", "mu"), ("Phi", "phi")):
        ds = [a[key] - b[key] for a, b in mp]
        zs = [(a[key] - b[key]) / math.hypot(a[key + "_err"], b[key + "_err"]) for a, b in mp]
        mean, _, se = spread(ds)
        out.append(f"| {lab} | {mean:+.5f} ± {se:.5f} (z = {mean / se:+.1f}) | {rms(ds):.5f} | {rms(zs):.2f} |")
    z22 = [(r["sigma22_mean"] - 1) / r["sigma22_mean_err"] for pair in mp for r in pair]
    out.append("")
    out.append(f"<sigma_22>/P - 1 in these {len(z22)} runs: rms of z {rms(z22):.2f}, "
               f"largest |z| {max(abs(z) for z in z22):.2f}. A mean difference with |z| <= 2 means the mass does not move "
               "that quantity; an rms of z above 1 means that one run's blocking error understates its scatter.")
publish("fixed_volume_summary.py", "\n".join(out) + "\n", sys.argv, os.path.relpath(d, here), "scripts/fixed_volume_summary.py")
