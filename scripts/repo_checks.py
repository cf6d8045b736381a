#!/usr/bin/env python3
"""Checks that keep a fresh clone usable (ctest label docs):

- self-contained: no tracked file refers to the developers' material beside the checkout (the
  folder named "shared" next to the repository, which a user's clone does not have);
- lean: the committed data under docs/data stay within BUDGET_MB (checkpoints of finished runs, run
  logs and raw series that no figure or verdict reads are not committed; .gitignore says which).

    repo_checks.py [--root DIR]
"""
import os
import subprocess
import sys

BUDGET_MB = 32.0   # docs/data after the trim of the logs and superseded raw series (26.7 MB then)
# spelled in pieces so that this file does not match itself
FORBIDDEN = ["../" + "shared", "shared" + "/peers", "shared" + "/paper", "shared" + "/spec", "shared" + "/design"]


def tracked(root):
    try:
        out = subprocess.run(["git", "-C", root, "ls-files", "-z"], capture_output=True, check=True).stdout
        return [f for f in out.decode().split("\0") if f]
    except (OSError, subprocess.CalledProcessError):  # not a git checkout: every file but the build trees
        files = []
        for d, dirs, names in os.walk(root):
            dirs[:] = [x for x in dirs if x not in (".git", "out") and not x.startswith("build")]
            files += [os.path.relpath(os.path.join(d, n), root) for n in names]
        return files


def main(argv):
    root = argv[argv.index("--root") + 1] if "--root" in argv else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    files = tracked(root)
    bad = []
    for f in files:
        p = os.path.join(root, f)
        if not os.path.isfile(p) or os.path.getsize(p) > 20_000_000:
            continue
        text = open(p, "rb").read().decode("utf-8", "replace")
        for n, line in enumerate(text.splitlines(), 1):
            if any(s in line for s in FORBIDDEN):
                bad.append(f"{f}:{n}: {line.strip()[:120]}")
    size = sum(os.path.getsize(os.path.join(root, f)) for f in files
               if f.startswith("docs/data/") and os.path.isfile(os.path.join(root, f))) / 1e6
    ok = True
    if bad:
        ok = False
        print(f"{len(bad)} line(s) refer to files outside the repository (a fresh clone lacks them):")
        print("\n".join(bad[:30]))
    if size > BUDGET_MB:
        ok = False
        print(f"docs/data holds {size:.1f} MB, over its budget of {BUDGET_MB:.0f} MB: commit results and the inputs of "
              "figures and verdicts, not checkpoints of finished runs, logs or unread series")
    if ok:
        print(f"self-contained: no file of {len(files)} refers outside the repository; docs/data {size:.1f} MB "
              f"(budget {BUDGET_MB:.0f} MB)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
