#!/usr/bin/env python3
"""Run the tutorials as a student would and check their numbers against the answer key.

    check_tutorials.py [--all] [--only 01-slider] [--keep DIR] [--answer-key] [--check | --update]

Every ```sh block of tutorials/NN-*/README.md is run, as written, by bash in a fresh folder of the
student's (one per tutorial, the blocks in order, so a pack made in section 2 is there in section
3), with the setup the tutorials state (tutorials/README.md): FL = the repository, PATH with the
two programs, PY = the interpreter of scripts/find_python.sh. A block fails if any command in it
fails. Blocks whose first line carries a `# ~N minutes` comment (N >= 1) are skipped unless --all:
their results are precomputed in the tutorial's folder.

Then each entry of tutorials/answer_key.toml is checked: the number it names (a regex on the
block's output, or a key of a JSON file the block wrote) must lie within `tol` of `expect` (an entry
with `require = true` only needs its pattern in the output: a refusal the text promises). The key
records where each expected value comes from (analytic, the paper, or a measurement with its
command). Then the prose: every number a tutorial's README or TEACHER.md follows with
`<!--key:ID-->` must lie within the entry's `tol` of what the run printed (or within half a unit of
its last digit, where the text rounds more coarsely), and name an entry that exists; a number changed
in the text fails. Finally the repository must be unchanged: no tutorial writes outside the student's folder.

--answer-key prints the answer key as the Markdown table of tutorials/TEACHER.md; --check / --update
compare / write that block (the table is generated from the same file the check uses).
"""
import json
import os
import re
import subprocess
import sys
import tempfile
import time
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from generated_block import check_or_update  # noqa: E402

SLOW = re.compile(r"#\s*~\s*(\d+)\s*min")


def blocks(readme):
    """The ```sh blocks of a README, each as its text."""
    out, cur = [], None
    for line in open(readme):
        if line.startswith("```sh"):
            cur = []
        elif line.startswith("```") and cur is not None:
            out.append("".join(cur))
            cur = None
        elif cur is not None:
            cur.append(line)
    return out


def first_command(block):
    for line in block.splitlines():
        if line.strip() and not line.strip().startswith("#"):
            return line.strip()
    return ""


def environment(build):
    env = dict(os.environ)
    env["FL"] = ROOT
    env["PATH"] = os.pathsep.join([os.path.join(build, "slider"), os.path.join(build, "granular"), env.get("PATH", "")])
    py = subprocess.run([os.path.join(ROOT, "scripts", "find_python.sh")], capture_output=True, text=True)
    if py.returncode != 0:
        sys.exit("check_tutorials: " + py.stderr.strip())
    env["PY"] = py.stdout.strip()
    env["MPLBACKEND"] = "Agg"
    return env


def repo_state():
    """The tracked files' status and the untracked files outside the build folders (git), or None."""
    try:
        r = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "--untracked-files=all"], capture_output=True,
                           text=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired):
        return None
    if r.returncode != 0:
        return None
    return sorted(line for line in r.stdout.splitlines()
                  if not re.match(r"^.. (build[^/]*|out)/", line))


def number(entry, outputs, lab):
    """The number an answer-key entry names, from the block's output or a file it wrote."""
    if "json" in entry:
        path = os.path.join(lab, entry["file"])
        value = json.load(open(path))
        for k in entry["json"].split("."):
            value = value[int(k)] if isinstance(value, list) else value[k]
        return float(value) * entry.get("scale", 1.0)
    out = outputs[entry["block"]]
    m = re.search(entry["pattern"], out, re.MULTILINE)
    if not m:
        raise ValueError(f"pattern {entry['pattern']!r} not found in the output of `{entry['block']}`")
    if entry.get("require"):
        return None
    return float(m.group(1)) * entry.get("scale", 1.0)


SUPER = str.maketrans("⁻⁺⁰¹²³⁴⁵⁶⁷⁸⁹", "-+0123456789")
TAGGED = re.compile(r"([0-9]+(?:\.[0-9]+)?)(?:\s?[·×]\s?10([⁻⁺]?[⁰¹²³⁴⁵⁶⁷⁸⁹]+))?\s?%?<!--key:([A-Za-z0-9_.-]+)-->")


def tagged_numbers(path):
    """(line, text as typed, value, half a unit of its last digit, id) of every tagged number of a file."""
    out = []
    text = open(path, encoding="utf-8").read()
    for m in TAGGED.finditer(text):
        mant, exp = m.group(1), int(m.group(2).translate(SUPER)) if m.group(2) else 0
        digits = len(mant.split(".")[1]) if "." in mant else 0
        out.append((text.count("\n", 0, m.start()) + 1, m.group(0), float(mant) * 10.0 ** exp,
                    0.5 * 10.0 ** (exp - digits), m.group(3)))
    return out


def check_prose(key, values, files):
    """Every tagged number of the files' text against the value its entry measured (values: id -> value;
    an id without a value was not run here and is skipped)."""
    by_id = {e["id"]: e for e in key["answer"] if "id" in e}
    failures, checked = [], 0
    for f in files:
        for line, typed, v, half, tid in tagged_numbers(f):
            where = f"{os.path.relpath(f, ROOT)}:{line}: '{typed}'"
            e = by_id.get(tid)
            if e is None:
                failures.append(f"{where} names no entry of the answer key")
                continue
            if tid not in values:
                continue  # its block did not run here (another tutorial, or a precomputed one)
            tol = max(e["tol"], half)
            checked += 1
            if abs(v - values[tid]) > tol * (1 + 1e-9):
                failures.append(f"{where}: the text says {v:g}, the run printed {values[tid]:.6g} (tolerance {tol:.2g})")
    return failures, checked


def answer_table(key):
    rows = ["| tutorial | question / section | quantity | expected | tolerance | where the value comes from |",
            "|---|---|---|---|---|---|"]
    for e in key["answer"]:
        expect, tol = ("refused", "–") if e.get("require") else (f"{e['expect']:.6g}", f"± {e['tol']:.2g}")
        rows.append(f"| {e['tutorial']} | {e.get('where', '')} | {e['quantity']} | {expect} | {tol} | {e['source']} |")
    return "\n".join(rows) + "\n"


def main(argv):
    key = tomllib.load(open(os.path.join(HERE, "answer_key.toml"), "rb"))
    if "--answer-key" in argv or "--check" in argv or "--update" in argv:
        table = answer_table(key)
        if "--answer-key" in argv:
            print(table, end="")
            return 0
        if not check_or_update(os.path.join(HERE, "TEACHER.md"), "answer-key", table, argv, "tutorials/answer_key.toml",
                               "tutorials/check_tutorials.py"):
            print("tutorials/TEACHER.md: answer-key block written")
        return 0
    build = os.environ.get("FL_BUILD", os.path.join(ROOT, "build"))
    only = argv[argv.index("--only") + 1] if "--only" in argv else None
    keep = argv[argv.index("--keep") + 1] if "--keep" in argv else None
    env = environment(build)
    before = repo_state()
    tutorials = sorted(d for d in os.listdir(HERE) if re.match(r"\d\d-", d) and (only is None or d == only))
    outputs, labs, failures, skipped = {}, {}, [], []
    base = keep or tempfile.mkdtemp(prefix="fl-tutorials-")
    for t in tutorials:
        lab = os.path.join(base, t)
        os.makedirs(lab, exist_ok=True)
        labs[t] = lab
        for b in blocks(os.path.join(HERE, t, "README.md")):
            head = first_command(b)
            slow = SLOW.search(b.splitlines()[0] if b else "")
            if slow and "--all" not in argv:
                skipped.append(f"{t}: `{head}` (~{slow.group(1)} min, precomputed)")
                continue
            t0 = time.time()
            r = subprocess.run(["bash", "-e", "-o", "pipefail", "-c", b], cwd=lab, env=env, capture_output=True, text=True,
                               timeout=900)
            dt = time.time() - t0
            outputs[head] = r.stdout + r.stderr
            status = "ok" if r.returncode == 0 else f"FAILED (exit {r.returncode})"
            print(f"[tutorials] {t}: `{head}` {status} in {dt:.1f} s", flush=True)
            if r.returncode != 0:
                failures.append(f"{t}: `{head}` exited {r.returncode}:\n{(r.stdout + r.stderr)[-1500:]}")
    values = {}
    for e in key["answer"]:
        if e["tutorial"] not in labs:
            continue
        if e["block"] not in outputs:
            if any(e["block"] in s for s in skipped):
                continue
            failures.append(f"answer key: no block starts with `{e['block']}` in {e['tutorial']} (the text and the key disagree)")
            continue
        try:
            v = number(e, outputs, labs[e["tutorial"]])
        except (OSError, ValueError, KeyError, IndexError) as ex:
            failures.append(f"{e['tutorial']} {e['quantity']}: {ex}")
            continue
        if v is None:  # a required text, found
            print(f"[tutorials] {e['tutorial']} {e['quantity']}: ok")
            continue
        if "id" in e:
            values[e["id"]] = v
        ok = abs(v - e["expect"]) <= e["tol"]
        print(f"[tutorials] {e['tutorial']} {e['quantity']}: {v:.6g} (key {e['expect']:.6g} ± {e['tol']:.2g}) "
              f"{'ok' if ok else 'OUTSIDE'}")
        if not ok:
            failures.append(f"{e['tutorial']} {e['quantity']}: {v:.6g}, the answer key says {e['expect']:.6g} ± {e['tol']:.2g}")
    prose, checked = check_prose(key, values, [os.path.join(HERE, t, "README.md") for t in tutorials] +
                                 [os.path.join(HERE, "TEACHER.md")])
    failures += prose
    print(f"[tutorials] {checked} numbers of the tutorials' text checked against what the blocks printed")
    after = repo_state()
    if before is not None and after != before:
        changed = sorted(set(after) ^ set(before))
        failures.append("the tutorials wrote into the repository: " + ", ".join(changed[:10]))
    for s in skipped:
        print(f"[tutorials] skipped {s}")
    if failures:
        print("\n".join(["", "tutorial check FAILED:"] + failures))
        return 1
    print(f"[tutorials] all {sum(len(blocks(os.path.join(HERE, t, 'README.md'))) for t in tutorials) - len(skipped)} blocks ran "
          f"as written; the answer key holds (student folders in {base})")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
