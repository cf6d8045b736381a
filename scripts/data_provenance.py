#!/usr/bin/env python3
"""Every data file of docs/data names the command that made it (issue 16): each JSON result either
carries `provenance.command` (every output of the current programs does) or lies in a folder whose
PROVENANCE.md names, in backquotes, a script of scripts/ or a `granular`/`slider` command that made
it. ctest label docs.

    data_provenance.py
"""
import glob
import json
import os
import re
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")


def folder_names_command(folder):
    p = os.path.join(folder, "PROVENANCE.md")
    if not os.path.exists(p):
        return False
    text = open(p).read()
    for cmd in re.findall(r"`([^`]+)`", text):
        words = cmd.split()
        for w in words:
            if w.startswith("scripts/") and os.path.exists(os.path.join(ROOT, w)):
                return True
        if words and words[0] in ("granular", "build/granular/granular", "slider", "build/slider/slider"):
            return True
    return False


def main():
    data = os.path.join(ROOT, "docs", "data")
    bad, n_self, n_folder = [], 0, 0
    for p in sorted(glob.glob(os.path.join(data, "**", "*.json"), recursive=True)):
        if os.path.basename(p) in ("paper_values.json", "paper_numbering.json"):  # the paper's, typed once: no command made them
            continue
        try:
            j = json.load(open(p))
        except (OSError, ValueError) as e:
            bad.append(f"{os.path.relpath(p, ROOT)}: unreadable ({e})")
            continue
        if isinstance(j, dict) and isinstance(j.get("provenance"), dict) and j["provenance"].get("command"):
            n_self += 1
        elif folder_names_command(os.path.dirname(p)):
            n_folder += 1
        else:
            bad.append(f"{os.path.relpath(p, ROOT)}: no provenance.command and no PROVENANCE.md naming a command")
    if bad:
        print("data files without provenance:\n" + "\n".join(bad))
        return 1
    print(f"docs/data: {n_self} results name their command, {n_folder} more by their folder's PROVENANCE.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
