#!/usr/bin/env python3
"""README's verdicts are computed ones: every z-score README.md quotes ("z = -2.8", or a list
"z = -2.8, -2.5, -4.2") must appear, to the digits quoted, in a generated block of docs/*.md
(the text between `<!-- NAME begin -->` and `<!-- NAME end -->` that a summary script writes from
the data). A z typed into README without a computed verdict behind it fails (ctest label docs).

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
    readme = norm(open(os.path.join(ROOT, "README.md")).read())
    quoted = []
    for m in re.finditer(r"z = (" + NUM + r"(?:, " + NUM + r")*)", readme):
        quoted += [v.strip() for v in m.group(1).split(",")]
    missing = [v for v in quoted if v not in computed]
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
