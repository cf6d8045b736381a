#!/usr/bin/env python3
"""Side by side with LAMMPS (issue 14): `granular export-lammps` writes a state and a deck with the
same contact law; LAMMPS' virial pressure tensor of that state must equal our contact stress
(`granular analyze`, read from the same data file) to 1e-9 of its largest component — the Hertz
law (grains at rest) and the damping mapped to LAMMPS' tsuji law (a sheared state with its
velocities, where the viscous forces carry part of the stress). Exit 77 (ctest: skipped) without lmp.

    check_lammps.py GRANULAR PACK WORKDIR
"""
import json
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


def main(argv):
    g, pack, work = argv
    if shutil.which("lmp") is None:
        print("lmp (Debian package lammps) not found: skipped")
        return 77
    os.makedirs(work, exist_ok=True)
    run([g, "shear", "--from", pack, "--I", "0.1", "--strain", "1", "--out", os.path.join(work, "sheared.cfg")], work)
    failed = False
    for name, src, extra in (("Hertz (grains at rest)", pack, ["--no-velocities"]),
                             ("Hertz + tsuji damping (sheared state)", os.path.join(work, "sheared.cfg"), [])):
        d = os.path.join(work, name.split()[0] + ("_v" if not extra else ""))
        os.makedirs(d, exist_ok=True)
        run([g, "export-lammps", "--from", src, "--out-dir", d] + extra, work)
        a, b = lammps_pressure(d), ours(g, d)
        scale = max(abs(x) for x in b)
        dev = max(abs(x - y) for x, y in zip(a, b)) / scale
        ok = dev <= 1e-9
        failed |= not ok
        print(f"{name}: LAMMPS {['%.12g' % x for x in a]}\n{' ' * len(name)}  ours   {['%.12g' % x for x in b]}\n"
              f"{' ' * len(name)}  largest difference {dev:.2e} of the largest component: {'agrees' if ok else 'DIFFERS'}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
