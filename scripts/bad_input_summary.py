#!/usr/bin/env python3
"""The size of the bad-input suite in docs/reliability.md, counted from tests/bad_inputs.txt (one case
per line with ';;'; families are its '# --- ' sections), so the docs never state a stale count.

Usage: scripts/bad_input_summary.py [--update | --check]
"""
import os
import sys

from generated_block import publish

here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
families, total = [], 0
for line in open(os.path.join(here, "tests", "bad_inputs.txt")):
    if line.startswith("# --- "):
        families.append([line[6:].strip(), 0])
    elif ";;" in line and not line.startswith("#"):
        total += 1
        if families:
            families[-1][1] += 1
text = (f"{total} cases over both programs, by family: " +
        "; ".join(f"{name} ({n})" for name, n in families if n) + ".\n")
publish("bad_input_summary.py", text, sys.argv, "tests/bad_inputs.txt", "scripts/bad_input_summary.py",
        doc="docs/reliability.md")
