#!/usr/bin/env python3
"""granular analyze reports the forces of the positions it reads, not the ones a file stores: a pack
with one grain pushed 0.004 of a cell into its neighbours has a net force of order its overlaps'
Hertz force, while its stored forces (of the equilibrium before the edit) say 1e-4.

    check_analyze_recomputes.py GRANULAR PACK WORKDIR
"""
import json
import os
import subprocess
import sys

g, pack, work = sys.argv[1:4]
os.makedirs(work, exist_ok=True)
lines = open(pack).read().split("\n")
i = next(k for k, l in enumerate(lines) if l.startswith("grains"))
row = lines[i + 1].split()
x = 0 if " v1 " in lines[0] else 1  # v2 and later: the grain's id first, then s1
row[x] = (float.fromhex(row[x]) + 0.004).hex()
lines[i + 1] = " ".join(row)
edited = os.path.join(work, "edited.cfg")
open(edited, "w").write("\n".join(lines))
res = {}
for name, f in (("pack", pack), ("edited", edited)):
    r = subprocess.run([g, "analyze", f, "--json"], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"analyze {f} exited {r.returncode}: {r.stderr}")
    res[name] = json.loads(r.stdout)["max_force_residual"]
if not res["pack"] < 1e-3:
    sys.exit(f"the equilibrated pack's residual is {res['pack']}, not an equilibrium's")
if not res["edited"] > 1.0:
    sys.exit(f"the edited pack's residual is {res['edited']}: the stored forces were reported, not the positions'")
print(f"residual of the pack {res['pack']:.3g}, of the edited pack {res['edited']:.3g} (its positions' forces)")
