#!/usr/bin/env python3
"""README's verdicts are computed ones: every z-score README.md quotes ("z = -2.8", or a list
"z = -2.8, -2.5, -4.2") must appear, to the digits quoted, in a generated block of docs/*.md
(the text between `<!-- NAME begin -->` and `<!-- NAME end -->` that a summary script writes from
the data). Where README names the sizes just before ("N = 256, 500 and 1372 (z = ...") or
"N = 256: to z = ..."), each z must be on a block line of its own N. A z typed into README without
a computed verdict behind it fails (ctest label docs).

    readme_claims.py
"""
import glob
import os
import re
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
NUM = r"[+-]?[0-9]+(?:\.[0-9]+)?"


def norm(s):
    return s.replace("−", "-").replace("+", "")


def main():
    computed = set()
    for doc in glob.glob(os.path.join(ROOT, "docs", "*.md")):
        for _, body in re.findall(r"<!-- (\S+) begin -->(.*?)<!-- \1 end -->", open(doc).read(), re.S):
            computed.update(norm(m) for m in re.findall(r"z = (" + NUM + ")", norm(body)))
    lines = []
    for doc in glob.glob(os.path.join(ROOT, "docs", "*.md")):
        for _, body in re.findall(r"<!-- (\S+) begin -->(.*?)<!-- \1 end -->", open(doc).read(), re.S):
            lines += norm(body).splitlines()
    readme = norm(open(os.path.join(ROOT, "README.md")).read())
    quoted, missing = [], []
    for m in re.finditer(r"z = (" + NUM + r"(?:, " + NUM + r")*)", readme):
        zs = [v.strip() for v in m.group(1).split(",")]
        quoted += zs
        before = readme[max(0, m.start() - 60):m.start()]
        sizes = re.findall(r"N = ([0-9]+(?:(?:, | and )[0-9]+)*)", before)
        ns = re.split(r", | and ", sizes[-1]) if sizes else []
        if len(ns) == len(zs):
            for n, z in zip(ns, zs):
                if not any(re.search(rf"\bN = {n}\b", ln) and f"z = {z}" in ln for ln in lines):
                    missing.append(f"{z} (N = {n})")
        else:
            missing += [z for z in zs if z not in computed]
    if not quoted:
        print("README.md quotes no z-score")
        return 0
    if missing:
        print("README.md quotes z-scores that no generated block of docs/ computes: " + ", ".join(missing))
        return 1
    print(f"README.md: all {len(quoted)} quoted z-scores ({', '.join(quoted)}) are computed verdicts of docs/")
    return 0


if __name__ == "__main__":
    sys.exit(main())
