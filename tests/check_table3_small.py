#!/usr/bin/env python3
"""Physics test (issue 16): Table III's smallest row from scratch. Two procedure-O packs of 500
grains at kappa1 = 3.9e4 (seeds 1, 2), each sheared at I = 3.2e-2 over a strain of 5 (procedure D,
the inertial sigma_22 law), must give the paper's mu* and Phi (Table III, N = 500, read from
docs/data/paper_values.json) within 3 combined errors. The errors rest on the between-pack standard
deviation s measured at this point with twelve packs (docs/data/scatter_N500, the packs other than
this test's seeds 1 and 2: 9 degrees of freedom), not on the one degree of freedom of this test's own
two packs: our two-pack mean has s / sqrt(2); the paper gives no error bar, and its N = 500 entries
are means of two D packs (its App. C, of I = 3.2e-4), so its entry has s / sqrt(2) too: combined s.
With the paper's entry taken as exact, the twelve packs' Phi would disagree with it (z = +5,
docs/validation.md, Table III). The packs' isotropic solid fraction Phi_iso must also follow the
paper's size law Phi_iso(N) = Phi_iso,inf - k_0 / sqrt(N) (eq:phiNiso, fitted on kappa1 packs with
N >= 500) within 3 combined errors (ours: the between-pack error; the law's: its parameters' errors).

    check_table3_small.py GRANULAR WORKDIR
"""
import json
import math
import os
import statistics
import subprocess
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")


def run(args, out=None):
    r = subprocess.run(args, capture_output=True, text=True, timeout=900)
    if r.returncode != 0:
        sys.exit(f"`{' '.join(args)}` exited {r.returncode}: {r.stderr[-800:]}")
    return json.loads(r.stdout) if out else None


def pack_spread(key, exclude_seeds):
    """The sample standard deviation of `key` over the scatter set's packs other than exclude_seeds."""
    import csv
    path = os.path.join(ROOT, "docs", "data", "scatter_N500", "summary.csv")
    xs = [float(r[key]) for r in csv.DictReader(open(path))
          if r["procedure"] == "D" and r["status"] == "done" and int(r["seed"]) not in exclude_seeds]
    if len(xs) < 5:
        sys.exit(f"{path}: {len(xs)} packs for the spread of {key}, need >= 5")
    return statistics.stdev(xs), len(xs)


def main(argv):
    g, work = argv[0], argv[1]
    os.makedirs(work, exist_ok=True)
    paper = next(r for r in json.load(open(os.path.join(ROOT, "docs", "data", "paper_values.json")))["table_III"]["rows"]
                 if r["N"] == 500 and abs(r["I"] - 0.032) < 1e-12)
    law = json.load(open(os.path.join(ROOT, "docs", "data", "paper_values.json")))["eq_phiNiso"]
    res, iso = [], []
    for seed in (1, 2):
        pack = os.path.join(work, f"k1_N500_s{seed}.cfg")
        iso.append(run([g, "prepare", "--N", "500", "--seed", str(seed), "--kappa", "3.9e4", "--out", pack, "--json"],
                       out=True)["phi"])
        res.append(run([g, "shear", "--from", pack, "--I", "0.032", "--strain", "5", "--json"], out=True))
    failed = False
    pred = law["phi_inf"] - law["k0"] / math.sqrt(500)
    pred_err = math.hypot(law["phi_inf_err"], law["k0_err"] / math.sqrt(500))
    ours_iso, ours_err = sum(iso) / 2, abs(iso[0] - iso[1]) / 2
    z = (ours_iso - pred) / math.hypot(ours_err, pred_err)
    failed |= abs(z) > 3
    print(f"Phi_iso: ours {ours_iso:.5f} +- {ours_err:.5f} (packs {iso[0]:.5f}, {iso[1]:.5f}) vs the size law "
          f"{pred:.5f} +- {pred_err:.5f}: z = {z:+.2f} {'agrees' if abs(z) <= 3 else 'DISAGREES'}")
    for key, pkey in (("mu", "mu"), ("phi", "phi")):
        xs = [r[key] for r in res]
        mean = sum(xs) / 2
        s, n = pack_spread(key, (1, 2))
        err = math.hypot(s / math.sqrt(2), s / math.sqrt(2))  # ours and the paper's, two packs each
        z = (mean - paper[pkey]) / err
        ok = abs(z) <= 3
        failed |= not ok
        print(f"{key}: ours {mean:.5f} +- {s / math.sqrt(2):.5f} (packs {xs[0]:.5f}, {xs[1]:.5f}; s = {s:.5f} from {n} "
              f"other packs) vs Table III {paper[pkey]} +- {s / math.sqrt(2):.5f}: z = {z:+.2f} "
              f"{'agrees' if ok else 'DISAGREES'}")
    for r in res:
        if not r["control_ok"]:
            print(f"sigma_22 control failed in a run: <sigma22>/P = {r['sigma22_mean']}")
            failed = True
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
