#!/usr/bin/env python3
"""Mark a student's answers against the kit's answer key (tutorials/answer_key.toml), with the key's
own tolerances: the numbers a correct run prints, so a student whose run was right is marked right.

    grade.py ANSWERS.toml            # one line per answer, then "k of n right"; exit 1 if any is wrong
    grade.py --template > mine.toml  # every question's id and what it asks, for the student to fill in

ANSWERS.toml holds one table, [answers], of id = number (the ids of the key: `grade.py --template`).
An id the key does not have, or a value that is not a number, is an error (exit 2), not a zero.
"""
import math
import os
import sys
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))


def load_key(path=os.path.join(HERE, "answer_key.toml")):
    return {e["id"]: e for e in tomllib.load(open(path, "rb"))["answer"] if "id" in e and not e.get("require")}


def template(key):
    lines = ["# Tutorial answers: fill in the numbers your runs printed, then: tutorials/grade.py THIS_FILE", "[answers]"]
    for i, e in key.items():
        lines.append(f"# {e['tutorial']} {e.get('where', '')}: {e['quantity']}")
        lines.append(f"# {i} = ")
    return "\n".join(lines) + "\n"


def grade(answers, key):
    """(lines, right, wrong) for the answers given; raises ValueError for an unknown id or a non-number."""
    lines, right, wrong = [], 0, 0
    for i, v in answers.items():
        if i not in key:
            raise ValueError(f"'{i}' is not a question of the answer key (grade.py --template lists them)")
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise ValueError(f"'{i}' = {v!r} is not a number")
        e = key[i]
        ok = abs(v - e["expect"]) <= e["tol"]
        right += ok
        wrong += not ok
        lines.append(f"{'right' if ok else 'WRONG'}  {e['tutorial']} {e.get('where', '')}: {e['quantity']} = {v:g} "
                     f"(key {e['expect']:g} ± {e['tol']:.2g})")
    return lines, right, wrong


def main(argv):
    key = load_key()
    if "--template" in argv:
        print(template(key), end="")
        return 0
    if len(argv) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    try:
        answers = tomllib.load(open(argv[0], "rb")).get("answers")
        if not isinstance(answers, dict):
            raise ValueError(f"{argv[0]} has no [answers] table")
        lines, right, wrong = grade(answers, key)
    except (OSError, tomllib.TOMLDecodeError, ValueError) as e:
        print(f"grade.py: error: {e}", file=sys.stderr)
        return 2
    print("\n".join(lines))
    print(f"{right} of {right + wrong} right" + (f" ({len(key) - right - wrong} questions not answered)" if len(key) > right + wrong else ""))
    return 1 if wrong else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
