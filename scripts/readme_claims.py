#!/usr/bin/env python3
"""README's verdicts are computed ones: every z-score README.md quotes ("z = -2.8", or a list
"z = -2.8, -2.5, -4.2") must appear, to the digits quoted, on a line of a generated block of
docs/*.md (the text between `<!-- NAME begin -->` and `<!-- NAME end -->` that a summary script
writes from the data) that is about the same thing:

- the same quantity: the last quantity README names before the z (alpha, mu*_0, Phi*_0, Delta Phi/Phi,
  mu_stat, ...; SUBJECTS below) must be the last one the block line names before its z;
- the same size: where README names the sizes just before ("N = 256, 500 and 1372 (z = ..." or
  "N = 256: to z = ..."), each z on a block line of its own N;
- the same fail strain: where README names one ("the default fail strain (0.5) ... z = ..." or
  "z = -1.7 at a fail strain of 2"), the block line's last g_f before the z is that one.

A z typed into README without a computed verdict behind it, or matched only by another quantity's,
size's or fail strain's verdict, fails (ctest label docs). So does a value with its error README
quotes ("0.6409 ± 0.0002") that no block line holds to README's digits (0.64087 ± 0.00015 rounds to
it), a distance in errors ("2.7 errors above") or a relative difference ("0.9 % high": a block's
"+0.9 %") that no block states.

    readme_claims.py [--root DIR]     (DIR holds README.md and docs/; default the repository)
"""
import argparse
import glob
import os
import re
import sys

NUM = r"[+-]?[0-9]+(?:\.[0-9]+)?"
# (name, how README writes it, how a block line writes it); the last one named before a z is its subject
SUBJECTS = [
    ("Phi*_0", r"Φ\\?\*_0", r"Phi\*_0"),
    ("Phi_0", r"Φ_0", r"\bphi0\b"),
    ("mu*_0", r"μ\\?\*_0", r"\bmu0\b"),
    ("mu_stat", r"μ_stat", r"\bmu_stat\b"),
    ("mu*,100", r"μ\\?\*,100", r"mu\*,100"),
    ("Phi,100", r"Φ,100", r"\bPhi,100\b"),
    ("dmu/mu*", r"Δμ/μ\\?\*", r"\bB\b|dmu/mu\*|Delta mu/mu\*"),
    ("dPhi/Phi", r"ΔΦ/Φ", r"\bA\b|dPhi/Phi|Delta Phi/Phi"),
    ("alpha", r"α", r"\balpha\b"),
    ("nu", r"ν", r"\bnu\b"),
    ("mu*", r"μ\\?\*", r"\bmu\*"),
    ("Phi", r"Φ", r"\bPhi\b"),
]
README_WINDOW = 250   # characters before a z where its quantity and fail strain are looked for


def norm(s):
    # "+-" (the blocks' plain-text ±) first: dropping the + of signs would leave "x - e"
    return s.replace("+-", "±").replace("−", "-").replace("+", "")


def last_subject(text, column):
    """The quantity named last in text (latest end; the longest name where two end together)."""
    best = None
    for name, *forms in SUBJECTS:
        for m in re.finditer(forms[column], text):
            key = (m.end(), m.end() - m.start())
            if best is None or key > best[0]:
                best = (key, name)
    return best[1] if best else None


def fail_strain(before, after):
    """README's fail strain for a z: one named just after it ("at a fail strain of 2"), else the last before."""
    pat = r"fail strain (?:\(|of )(" + NUM + ")"
    m = re.search(pat, after)
    if m:
        return float(m.group(1))
    found = re.findall(pat, before)
    return float(found[-1]) if found else None


def same_rounded(quoted, computed):
    """Is `computed` `quoted` to the digits quoted, within half a unit of its last digit? (0.64087 is
    0.6409; 0.641 is 0.6410; an error 0.00015 may be quoted 0.0002 or 0.0001)"""
    digits = len(quoted.split(".")[1]) if "." in quoted else 0
    return abs(float(computed) - float(quoted)) <= 0.5 * 10.0 ** -digits * (1 + 1e-9)


def verdicts(lines):
    """Each z-score of the block lines with what the line says it is about: (z, subject, g_f, line)."""
    out = []
    for ln in lines:
        for m in re.finditer(r"z = (" + NUM + ")", ln):
            head = ln[:m.start()]
            gf = re.findall(r"g_f = (" + NUM + ")", head)
            out.append((m.group(1), last_subject(head, 1), float(gf[-1]) if gf else None, ln))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--root", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    root = ap.parse_args().root
    lines = []
    for doc in sorted(glob.glob(os.path.join(root, "docs", "*.md"))):
        for _, body in re.findall(r"<!-- (\S+) begin -->(.*?)<!-- \1 end -->", open(doc).read(), re.S):
            lines += norm(body).splitlines()
    table = verdicts(lines)
    readme = norm(open(os.path.join(root, "README.md")).read())
    quoted, missing = [], []
    for m in re.finditer(r"z = (" + NUM + r"(?:, " + NUM + r")*)", readme):
        zs = [v.strip() for v in m.group(1).split(",")]
        quoted += zs
        before = readme[max(0, m.start() - README_WINDOW):m.start()]
        after = readme[m.end():m.end() + 40].split("z =")[0]
        subject = last_subject(before, 0)
        gf = fail_strain(before, after)
        sizes = re.findall(r"N = ([0-9]+(?:(?:, | and )[0-9]+)*)", readme[max(0, m.start() - 60):m.start()])
        ns = re.split(r", | and ", sizes[-1]) if sizes else []
        ns = ns if len(ns) == len(zs) else [None] * len(zs)
        for n, z in zip(ns, zs):
            ok = any(vz == z and vs == subject and (gf is None or vg == gf) and
                     (n is None or re.search(rf"\bN = {n}\b", ln)) for vz, vs, vg, ln in table)
            if not ok:
                missing.append(f"{z} ({subject or 'no quantity named'}" + (f", N = {n}" if n else "") +
                               (f", fail strain {gf:g}" if gf is not None else "") + ")")
    # values with errors, and distances in errors, as README rounds them
    pairs = {(x, e) for ln in lines for x, e in re.findall(r"(" + NUM + r") (?:±|\+-) (" + NUM + ")", ln)}
    distances = {d for ln in lines for d in re.findall(r"(" + NUM + r") errors\b", ln)}
    values = []
    for m in re.finditer(r"(" + NUM + r") ± (" + NUM + r")\b", readme):
        x, e = m.groups()
        values.append(f"{x} ± {e}")
        if not any(same_rounded(x, bx) and same_rounded(e, be) for bx, be in pairs):
            missing.append(f"{x} ± {e} (no block holds it)")
    for m in re.finditer(r"(" + NUM + r") errors\b", readme):
        values.append(f"{m.group(1)} errors")
        if m.group(1) not in distances:
            missing.append(f"{m.group(1)} errors (no block states it)")
    percents = {p for ln in lines for p in re.findall(r"(-?[0-9]+(?:\.[0-9]+)?) %", ln)}  # norm() dropped the +
    for m in re.finditer(r"(" + NUM + r") % (high|low)\b", readme):
        signed = ("" if m.group(2) == "high" else "-") + m.group(1)
        values.append(f"{m.group(1)} % {m.group(2)}")
        if signed not in percents:
            missing.append(f"{m.group(1)} % {m.group(2)} (no block states {'+' if m.group(2) == 'high' else '-'}{m.group(1)} %)")
    if not quoted and not values:
        print("README.md quotes no z-score and no value with an error")
        return 0
    if missing:
        print("README.md quotes numbers that no generated block of docs/ computes (z-scores: for the same "
              "quantity, size and fail strain): " + ", ".join(missing))
        return 1
    print(f"README.md: all {len(quoted)} quoted z-scores ({', '.join(quoted)}) are computed verdicts of docs/ "
          f"for the quantity, size and fail strain README names, and its {len(values)} values with errors and "
          f"distances in errors ({', '.join(values)}) are in its blocks")
    return 0


if __name__ == "__main__":
    sys.exit(main())
