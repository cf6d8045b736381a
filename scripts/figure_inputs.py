#!/usr/bin/env python3
"""Are the figures of docs/figures up to date with the data? scripts/plot_paper_figures.py writes
docs/figures/inputs.json: a digest (sha256) of every result file it reads, folder by folder; this
check recomputes the digests from the committed data (no matplotlib needed) and names the folders
whose results changed since the figures were drawn.

    figure_inputs.py --check     # exit 1 when a folder's results differ from the drawn ones
"""
import glob
import hashlib
import json
import os
import sys

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
MANIFEST = os.path.join(HERE, "docs", "figures", "inputs.json")
# the result files the figures are drawn from (plot_paper_figures.py's docstring), by folder
INPUTS = {
    "docs/data/paper_values.json": ["."],
    "docs/data/campaign_fits": ["D_*.json"],
    "docs/data/campaign_table3": ["D_*.json", "D_*.series.csv", "ck_D_N4000_k39000_s*_I3.2e-05.cfg.samples"],  # Fig. 1 in progress: the N = 4000 kappa1 checkpoints
    "docs/data/cell": ["D_*.json"],
    "docs/data/static_creep": ["S_*.json", "S_*.csv"],
    "docs/data/sweep": ["sweep_*.json", "profiles_I*.csv"],
    "docs/data/static": ["S_*.json"],
}


def digests():
    out = {}
    for folder, patterns in INPUTS.items():
        path = os.path.join(HERE, folder)
        files = [path] if patterns == ["."] else sorted(f for p in patterns for f in glob.glob(os.path.join(path, p)))
        h = hashlib.sha256()
        for f in files:
            h.update(os.path.relpath(f, HERE).encode())
            h.update(hashlib.sha256(open(f, "rb").read()).digest())
        out[folder] = {"files": len(files), "sha256": h.hexdigest()}
    return out


def write():
    with open(MANIFEST + ".tmp", "w") as f:
        json.dump({"_what": "digests of the figures' input files when scripts/plot_paper_figures.py drew them "
                            "(checked by scripts/figure_inputs.py --check)", "inputs": digests()}, f, indent=1)
        f.write("\n")
    os.replace(MANIFEST + ".tmp", MANIFEST)


def main():
    if not os.path.exists(MANIFEST):
        sys.exit("docs/figures/inputs.json is missing: run scripts/plot_paper_figures.py")
    drawn = json.load(open(MANIFEST))["inputs"]
    now = digests()
    stale = [k for k in now if drawn.get(k) != now[k]]
    if stale:
        sys.exit("docs/figures are out of date with " + ", ".join(f"{k} ({now[k]['files']} files now)" for k in stale)
                 + ": run /usr/bin/python3 scripts/plot_paper_figures.py")
    print(f"docs/figures: drawn from the current data ({sum(v['files'] for v in now.values())} input files)")


if __name__ == "__main__":
    main()
