#!/usr/bin/env python3
"""Side by side with LAMMPS (issue 14): `granular export-lammps` writes a state and a deck with the
same contact law; LAMMPS' virial pressure tensor of that state must equal our contact stress
(`granular analyze`, read from the same data file) to 1e-9 of its largest component — the Hertz
law (grains at rest) and the damping mapped to LAMMPS' tsuji law (a sheared state with its
velocities, where the viscous forces carry part of the stress); and the pack tiled 2 x 2 x 2 by
`--replicate 2` (the start of a deck far beyond one machine's procedure O), whose stress is the pack's.
Then procedure D side by side: the
deck of `export-lammps --shear-I 0.032 --strain 5` (Lees-Edwards shear, sigma_yy held at P by the
first-order rate law) and our `granular shear` (the inertial sigma_22 law) on the same N = 500 pack must
give the same steady mu* and Phi within 3 combined errors (after our transient; LAMMPS' error: the
largest blocking level with >= 16 blocks): two codes and two cell laws, one material.
Exit 77 (ctest: skipped) without lmp.

    check_lammps.py GRANULAR PACK SHEAR_PACK WORKDIR
"""
import json
import math
import os
import shutil
import subprocess
import sys


def run(args, cwd):
    r = subprocess.run(args, cwd=cwd, capture_output=True, text=True, timeout=300)
    if r.returncode != 0:
        sys.exit(f"`{' '.join(args)}` exited {r.returncode}: {(r.stdout + r.stderr)[-800:]}")
    return r.stdout


def lammps_pressure(cwd):
    out = run(["lmp", "-in", "in.granular", "-log", "none", "-echo", "none"], cwd).splitlines()
    k = next(i for i, line in enumerate(out) if line.split()[:1] == ["Step"])
    v = [float(x) for x in out[k + 1].split()[3:9]]  # pxx pyy pzz pxy pxz pyz
    return v


def ours(g, cwd):
    j = json.loads(run([g, "analyze", "state.data", "--kappa", "8400", "--json"], cwd))
    s = j["sigma_contact"]
    return [s[0][0], s[1][1], s[2][2], s[0][1], s[0][2], s[1][2]]


def blocking_error(x):
    """The largest standard error of the mean over blocking levels with at least 16 blocks."""
    best = 0.0
    while len(x) >= 16:
        n = len(x)
        m = sum(x) / n
        best = max(best, math.sqrt(sum((a - m) ** 2 for a in x) / (n - 1) / n))
        x = [(x[2 * i] + x[2 * i + 1]) / 2 for i in range(n // 2)]
    return best


def sheared_side_by_side(g, pack, work):
    d = os.path.join(work, "shear")
    os.makedirs(d, exist_ok=True)
    run([g, "export-lammps", "--from", pack, "--out-dir", d, "--shear-I", "0.032", "--strain", "5"], work)
    run(["lmp", "-in", "in.granular", "-log", "none", "-echo", "none"], d)
    rows = [[float(v) for v in line.split()] for line in open(os.path.join(d, "series.dat")) if not line.startswith("#")]
    o = json.loads(run([g, "shear", "--from", pack, "--I", "0.032", "--strain", "5", "--json"], work))
    ok = True
    for col, key in ((5, "mu"), (2, "phi")):
        x = [r[col] for r in rows if r[1] >= o["strain_transient"]]
        m, e = sum(x) / len(x), blocking_error(x)
        z = (m - o[key]) / math.hypot(e, o[key + "_err"])
        ok &= abs(z) <= 3
        print(f"procedure D, N = 500, I = 0.032: {key} LAMMPS {m:.5f} +- {e:.5f}, ours {o[key]:.5f} +- {o[key + '_err']:.5f}: "
              f"z = {z:+.2f} {'agrees' if abs(z) <= 3 else 'DIFFERS'}")
    syy = [r[3] for r in rows if r[1] >= o["strain_transient"]]
    print(f"  LAMMPS <sigma_yy>/P = {sum(syy) / len(syy):.4f} +- {blocking_error(syy):.4f} (ours {o['sigma22_mean']:.5f})")
    return ok


def main(argv):
    g, pack, shear_pack, work = argv
    if shutil.which("lmp") is None:
        print("lmp (Debian package lammps) not found: skipped")
        return 77
    os.makedirs(work, exist_ok=True)
    run([g, "shear", "--from", pack, "--I", "0.1", "--strain", "1", "--out", os.path.join(work, "sheared.cfg")], work)
    failed = False
    pressures = {}
    for name, src, extra in (("Hertz (grains at rest)", pack, ["--no-velocities"]),
                             ("Hertz + tsuji damping (sheared state)", os.path.join(work, "sheared.cfg"), []),
                             ("Hertz, the pack tiled 2 x 2 x 2 (at rest)", pack, ["--no-velocities", "--replicate", "2"])):
        d = os.path.join(work, f"deck{len(pressures)}")
        os.makedirs(d, exist_ok=True)
        run([g, "export-lammps", "--from", src, "--out-dir", d] + extra, work)
        a, b = lammps_pressure(d), ours(g, d)
        pressures[name] = a
        scale = max(abs(x) for x in b)
        dev = max(abs(x - y) for x, y in zip(a, b)) / scale
        ok = dev <= 1e-9
        failed |= not ok
        print(f"{name}: LAMMPS {['%.12g' % x for x in a]}\n{' ' * len(name)}  ours   {['%.12g' % x for x in b]}\n"
              f"{' ' * len(name)}  largest difference {dev:.2e} of the largest component: {'agrees' if ok else 'DIFFERS'}")
    # a periodic pack tiled is the same material state: LAMMPS finds the same stress tensor for 8 N grains
    one, tiled = pressures["Hertz (grains at rest)"], pressures["Hertz, the pack tiled 2 x 2 x 2 (at rest)"]
    dev = max(abs(x - y) for x, y in zip(one, tiled)) / max(abs(x) for x in one)
    print(f"tiled 2 x 2 x 2 against the pack itself (LAMMPS stress): largest difference {dev:.2e}: "
          f"{'same state' if dev <= 1e-9 else 'DIFFERS'}")
    failed |= dev > 1e-9
    failed |= not sheared_side_by_side(g, shear_pack, work)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
