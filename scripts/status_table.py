#!/usr/bin/env python3
"""README's status table, drawn from the verdicts the summary scripts computed: one row per item of
the paper, its status and the spread of its z-scores, read from the generated blocks of
docs/validation.md (each block is rewritten from the data by its own script; validation_page.py
checks them). An item no block judges is listed as not run, with what running it would take.

    status_table.py --check | --update      (README.md's block between <!-- status_table.py begin/end -->)
"""
import math
import os
import re
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
VAL = os.path.join(ROOT, "docs", "validation.md")
README = os.path.join(ROOT, "README.md")
NUM = r"[+-]?[0-9]+(?:\.[0-9]+)?"


def blocks():
    text = open(VAL, encoding="utf-8").read()
    return {name: body for name, body in re.findall(r"<!-- (\S+) begin -->(.*?)<!-- \1 end -->", text, re.S)}


def zs(text):
    return [float(z) for z in re.findall(r"z = (" + NUM + ")", text)]


def spread(z):
    return f"largest \\|z\\| {max(abs(x) for x in z):.1f}" if z else ""


def status(agree, total):
    if total == 0:
        return "no verdict yet"
    return "reproduced" if agree == total else ("partly" if agree >= total / 2 else "not reproduced")


def counted(b, block, pattern):
    """A block's 'Verdicts: k of n agree' line: status, 'k of n agree', the spread of its z."""
    m = re.search(pattern, b.get(block, ""))
    if not m:
        return None
    line = b[block][m.start(): b[block].find("\n", m.start())]
    k, n = int(m.group(1)), int(m.group(2))
    return status(k, n), f"{k} of {n} agree", spread(zs(line))


def table_vi(b):
    """Procedure S at fail strain 2: the z of each N against Table VI at g_f = 2."""
    body = b.get("static_calibration.py", "")
    sec = body[body.find("## variant: fail2 "):]
    sec = sec[:sec.find("\n## ", 5)]
    rows = re.findall(r"N = (\d+), mu_stat: paper [^\n]*?g_f = 2: (" + NUM + r"), z = (" + NUM + r") (\w+)", sec)
    if not rows:
        return None
    z = [float(r[2]) for r in rows]
    k = sum(r[3] == "agrees" for r in rows)  # the block's own verdict (its z is rounded for print)
    per = ", ".join(f"N = {n}: {float(v):.3f}" for n, v, _, _ in rows)
    return status(k, len(z)), f"{k} of {len(z)} sizes agree ({per})", spread(z)


def eq14(b):
    body = b.get("static_calibration.py", "")
    m = re.search(r"\ng_f = 2: [^\n]*\n\s*Eq\. 14 on (\d+) sizes: ([^\n]*)", body)
    if not m:
        return None
    z = zs(m.group(2))
    k = len(re.findall(r"z = " + NUM + r" agrees", m.group(2)))  # the block's own verdicts
    mu = re.search(r"mu_inf = (" + NUM + r" \+- " + NUM + ")", m.group(2))
    d = re.search(r"d = (" + NUM + r" \+- " + NUM + ")", m.group(2))
    # a line that does not describe the points (the block's verdict: chi2 beyond its 95 % quantile) is
    # no reproduction, whatever its parameters' z
    c = re.search(r"chi2/dof = (" + NUM + ")/(\d+)", m.group(2))
    chi2, dof = (float(c.group(1)), int(c.group(2))) if c else (0.0, 0)
    bad_fit = "the line does not describe the points" in m.group(2)
    st = "partly" if bad_fit and status(k, len(z)) == "reproduced" else status(k, len(z))
    fit = f"; χ²/dof = {chi2:g}/{dof}" + (": the line does not describe the points" if bad_fit else "") if c else ""
    return (st, f"{k} of {len(z)} parameters agree on {m.group(1)} sizes (μ_∞ = {mu.group(1).replace('+-', '±')}, "
            f"d = {d.group(1).replace('+-', '±')}{fit})", spread(z))


def samples(b):
    """How many fail-strain-2 samples each size of Table VI has (the paper: 4, 4, 6, 6, 6, 10, 2)."""
    body = b.get("static_calibration.py", "")
    m = re.search(r"\ng_f = 2: ([^\n]*)", body)
    if not m:
        return None
    have = dict(re.findall(r"N = (\d+) " + NUM + r" \+- " + NUM + r" \(n=(\d+)\)", m.group(1)))
    want = [("2048", 6), ("2916", 6), ("4000", 10), ("8788", 2)]
    done = all(int(have.get(n, 0)) >= w for n, w in want)
    text = ", ".join(f"N = {n}: {have.get(n, 0)} of {w}" for n, w in want)
    return ("reproduced" if done else "running"), f"samples at fail strain 2: {text}", ""


L = "docs/validation.md"
ROWS = [  # (paper item, link, how its status is computed, or the 'not run' text)
    ("Φ_iso of procedure O (Sec. III.C)", L,
     lambda b: counted(b, "procedure_o_summary.py", r"Verdicts: (\d+) of (\d+) agree")),
    ("Table III: μ\\*, Φ, fluctuations, top percentiles (N = 500, 4000)", L,
     lambda b: counted(b, "table3_summary.py", r"Verdicts: (\d+) of (\d+) entries agree")),
    ("Tables IV, V: μ\\*(I), Φ(I) (Eqs. 6, 11); Eqs. 5, 10, 12", L,
     lambda b: counted(b, "fit_summary.py", r"Verdicts: (\d+) of (\d+) agree")),
    ("Table VI: μ_stat, N = 256 … 4000 (fail strain 2)", L, table_vi),
    ("Eq. 14: μ_stat(N) = μ_∞ + d N^−1/2 (fail strain 2)", L, eq14),
    ("Table VI's other rows: N = 2048, 2916, 8788; N = 4000 to 10 samples", L, samples),
    ("Eqs. 16–19: Φ_stat(N) and Φ_iso(N) as fits", "", "not run: the packs exist (Φ_stat at τ_max, Φ_iso per N are in the S and O results); no fit written yet"),
    ("Fig. 13: force distributions (KS tests, S against D, κ and ζ effects)", "", "not run: our p(f) comes from the earlier N = 1372 sweep only"),
    ("Figs. 3–4: velocity profiles and the fading of localisation at N = 4000", "", "not run at N = 4000 (drawn from the earlier N = 1372 sweep)"),
    ("App. C: shear ordering of N = 500 at I = 3.2·10⁻⁴", "", "not run: our runs stop at strain 2; the paper's ordering comes after ~5"),
]


def table():
    b = blocks()
    out = ["<!-- status_table.py begin -->", "| paper item | status | verdicts | spread |", "|---|---|---|---|"]
    for item, link, how in ROWS:
        name = f"[{item}]({link})" if link else item
        if isinstance(how, str):
            out.append(f"| {name} | not run | {how} | |")
            continue
        r = how(b)
        if r is None:
            out.append(f"| {name} | no verdict yet | its block has none | |")
        else:
            out.append(f"| {name} | {r[0]} | {r[1]} | {r[2]} |")
    out.append("<!-- status_table.py end -->")
    return "\n".join(out)


def main(argv):
    text = open(README, encoding="utf-8").read()
    a, e = "<!-- status_table.py begin -->", "<!-- status_table.py end -->"
    if a not in text:
        print("README.md has no status_table.py block")
        return 1
    i, j = text.index(a), text.index(e) + len(e)
    new = table()
    if "--update" in argv:
        open(README, "w", encoding="utf-8").write(text[:i] + new + text[j:])
        print("README.md: status table written from docs/validation.md's verdicts")
        return 0
    if text[i:j] != new:
        print("README.md: the status table is out of date with docs/validation.md (run scripts/status_table.py --update)")
        return 1
    print("README.md: the status table matches docs/validation.md's verdicts")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
