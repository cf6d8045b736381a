#!/usr/bin/env python3
"""Replay the golden runs (tests/golden/golden.toml) and compare them with their committed results.

    check_golden.py BUILD_DIR [--update]

Each run's command is run in a scratch folder (the runs in order: the pack of the first is the input
of the next); its JSON on stdout is compared with a committed result key by key. Each engine (force
loop and instruction set, provenance.engine) has its own: tests/golden/<name>.json for the one that
made it, tests/golden/<name>@<kernel>-<simd_target>.json for the others committed (the default loop
of CPUs without AVX-512: scalar on AVX2 or the baseline). Where the running engine has one, every key
must be identical (a run is reproducible bit for bit per seed); on an engine with none, and for the
slider (whose libm may round otherwise on another CPU), within the key's tolerance of the first.
--update writes the results as the running engine's golden ones (say why in the commit; e.g.
FRICTIONLESS_SIMD=avx2 check_golden.py build --update for that engine's).
"""
import json
import os
import shlex
import subprocess
import sys
import tempfile
import tomllib

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "golden")


def main(argv):
    build = os.path.abspath(argv[0])
    update = "--update" in argv
    plan = tomllib.load(open(os.path.join(HERE, "golden.toml"), "rb"))
    progs = {"granular": os.path.join(build, "granular", "granular"), "slider": os.path.join(build, "slider", "slider")}
    work = tempfile.mkdtemp(prefix="fl-golden-")
    failures = []
    for run in plan["run"]:
        args = shlex.split(run["command"].replace("@WORK@", work))
        args[0] = progs[args[0]]
        r = subprocess.run(args, cwd=work, capture_output=True, text=True, timeout=600)
        if r.returncode != 0:
            failures.append(f"{run['name']}: `{run['command']}` exited {r.returncode}: {r.stderr[-800:]}")
            continue
        got = json.loads(r.stdout)
        engine = got.get("provenance", {}).get("engine")
        path = os.path.join(HERE, run["name"] + ".json")
        want = json.load(open(path)) if os.path.exists(path) else None
        if engine is not None and want is not None and want.get("provenance", {}).get("engine") != engine:
            own = os.path.join(HERE, f"{run['name']}@{engine['kernel']}-{engine['simd_target']}.json")
            if update or os.path.exists(own):  # else no result for this engine: the first's, within tolerance
                path, want = own, None if update else json.load(open(own))
        if update:
            keep = {k: got[k] for k in run["keys"]}
            keep["provenance"] = {k: got["provenance"][k] for k in ("version", "engine") if k in got.get("provenance", {})}
            keep["command"] = run["command"]
            open(path, "w").write(json.dumps(keep, indent=2) + "\n")
            print(f"[golden] {run['name']}: written")
            continue
        # identical only where the result names its engine (the slider's libm may round differently
        # on another CPU, so it is always checked within tolerance)
        exact = engine is not None and want.get("provenance", {}).get("engine") == engine
        for k, tol in run["keys"].items():
            a, b = got[k], want[k]
            ok = (a == b) if exact else abs(a - b) <= tol
            if not ok:
                failures.append(f"{run['name']}: {k} = {a!r}, golden {b!r} "
                                f"({'must be identical on the same engine' if exact else f'tolerance {tol}'})")
        print(f"[golden] {run['name']}: {'identical' if exact else 'within tolerance'} check of "
              f"{', '.join(run['keys'])} ({'same' if exact else 'other'} engine {got.get('provenance', {}).get('engine')})")
    if failures:
        print("golden runs FAILED:\n" + "\n".join(failures))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
