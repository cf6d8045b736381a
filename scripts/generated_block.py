"""The generated blocks of the docs: the text between `<!-- NAME begin -->` and `<!-- NAME end -->`
of a Markdown file is what a summary script computes from the committed data.

    replaced(doc, name, text) -> (old body, new body)
    check_or_update(doc, name, text, argv, data, command) -> True when --check handled it (exits 1 if stale)
"""
import os
import sys


def replaced(doc, name, text):
    body = open(doc).read()
    a, b = f"<!-- {name} begin -->", f"<!-- {name} end -->"
    return body, body[: body.index(a) + len(a)] + "\n" + text + body[body.index(b):]


def check_or_update(doc, name, text, argv, data, command):
    """--check: exit with the reason when the block differs (ctest label docs); --update: write it."""
    body, new = replaced(doc, name, text)
    rel = os.path.relpath(doc, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    if "--check" in argv:
        if new != body:
            sys.exit(f"{rel}: the {name} block is out of date with {data} (run {command} --update)")
        print(f"{rel}: the {name} block matches the data")
        return True
    if "--update" in argv:
        open(doc, "w").write(new)
    return False


def publish(name, text, argv, data, command, doc="docs/validation.md"):
    """The end of a generator: --check / --update the block NAME of DOC (relative to the repository),
    or print the text when neither is asked."""
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", doc)
    if not check_or_update(path, name, text, argv, data, command):
        print(text, end="")


def granular_path(argv):
    """The granular binary the generators run `granular fit` with: --granular PATH, $FRICTIONLESS_GRANULAR,
    or build/granular/granular."""
    if "--granular" in argv:
        return argv[argv.index("--granular") + 1]
    here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    return os.environ.get("FRICTIONLESS_GRANULAR", os.path.join(here, "build", "granular", "granular"))


def whole_run(j):
    """Whether a result's wall_s is its whole run's (not only the last invocation of a run resumed from a
    checkpoint that did not keep the earlier time)."""
    return j.get("wall_s_whole_run", "--resume" not in j.get("provenance", {}).get("command", ""))


def wall_text(j):
    """A result's wall seconds as the cost lines print them: ">= X" where whole_run(j) is false."""
    return f"{'' if whole_run(j) else '>= '}{j['wall_s']:.0f}"
