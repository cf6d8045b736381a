#!/usr/bin/env python3
"""The kit's marking can fail: grade.py marks the key's own values right and a value moved past its
tolerance wrong (naming it), refuses an unknown question; the prose check of check_tutorials.py
fails a tagged number changed in the text, and one that names no entry."""
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
TUT = os.path.join(HERE, "..", "tutorials")
sys.path.insert(0, TUT)
import check_tutorials  # noqa: E402
import grade  # noqa: E402

key = grade.load_key()
work = tempfile.mkdtemp(prefix="fl-key-")


def run_grade(answers):
    p = os.path.join(work, "a.toml")
    with open(p, "w") as f:
        f.write("[answers]\n" + "".join(f'{k} = {v!r}\n' for k, v in answers.items()))
    return subprocess.run([sys.executable, os.path.join(TUT, "grade.py"), p], capture_output=True, text=True)


right = {i: float(e["expect"]) for i, e in key.items()}
r = run_grade(right)
assert r.returncode == 0 and f"{len(right)} of {len(right)} right" in r.stdout, r.stdout + r.stderr
bad = dict(right, t2_phi=right["t2_phi"] + 2 * key["t2_phi"]["tol"])
r = run_grade(bad)
assert r.returncode == 1 and "WRONG" in r.stdout and "Φ of the N = 256 seed-1 pack" in r.stdout, r.stdout + r.stderr
r = run_grade({"no_such_question": 1.0})
assert r.returncode == 2 and "not a question" in r.stderr, r.stdout + r.stderr

full = check_tutorials.tomllib.load(open(os.path.join(TUT, "answer_key.toml"), "rb"))
doc = os.path.join(work, "README.md")
with open(doc, "w", encoding="utf-8") as f:
    f.write("Φ is 0.650<!--key:t2_phi--> here, e_N = 3.3·10⁻³<!--key:t2_eN--> there, and 1.0<!--key:nothing-->.\n")
fails, checked = check_tutorials.check_prose(full, {"t2_phi": 0.6329, "t2_eN": 0.00327623}, [doc])
assert checked == 2, checked
assert any("the text says 0.65" in x for x in fails), fails
assert not any("3.3" in x for x in fails), fails   # rounded to two digits: within half a unit of its last
assert any("names no entry" in x for x in fails), fails
print("grade.py marks right and wrong answers and refuses unknown ones; the prose check fails a changed or untied number")
