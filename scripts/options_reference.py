#!/usr/bin/env python3
"""Every option of every command, documented: the `--help` of `slider` and of each `granular`
subcommand (their option, type, default and one-line meaning, as the programs themselves print
them), written as the "Options reference" blocks of docs/slider.md and docs/granular.md. The
programs' help is the source of truth; the docs cannot drift from it, nor omit an option.

Usage: scripts/options_reference.py [--granular PATH] [--slider PATH] [--update | --check]
--update writes the blocks between the options_reference.py markers; --check (ctest label docs)
fails when a block differs from what the programs print (an option added, renamed or re-described).
"""
import re
import subprocess
import sys

from generated_block import program_path, publish


def help_text(binary, name, args):
    """the help a user sees for `name args --help`, with the program's path shown as its name"""
    p = subprocess.run([binary] + args + ["--help"], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"options_reference.py: `{name} {' '.join(args)} --help` failed ({p.returncode}): {p.stderr.strip()}")
    text = p.stdout.replace(binary, name)
    return "\n".join(line.rstrip() for line in text.strip("\n").split("\n"))


def subcommands(binary):
    """the subcommands `granular --help` lists, in its order"""
    text = help_text(binary, "granular", [])
    names, inside = [], False
    for line in text.split("\n"):
        if line.startswith("Subcommands:"):
            inside = True
            continue
        m = re.match(r"  ([a-z][a-z0-9-]*)\s", line)
        if inside and m:
            names.append(m.group(1))
    if not names:
        sys.exit("options_reference.py: `granular --help` lists no subcommands")
    return names


def block(entries):
    """entries: [(heading, help text)] -> the block's markdown"""
    out = ["Generated from the programs' own `--help` by `scripts/options_reference.py` (ctest label docs "
           "checks it): every option with its type, default (`=...`) and meaning."]
    for heading, text in entries:
        out += ["", f"### `{heading}`", "", "```text", text, "```"]
    return "\n".join(out) + "\n"


def main(argv):
    g, s = program_path(argv, "granular"), program_path(argv, "slider")
    entries = [("granular", help_text(g, "granular", []))]
    entries += [(f"granular {sc}", help_text(g, "granular", [sc])) for sc in subcommands(g)]
    publish("options_reference.py", block(entries), argv, "`granular --help`", "scripts/options_reference.py",
            doc="docs/granular.md")
    publish("options_reference.py", block([("slider", help_text(s, "slider", []))]), argv, "`slider --help`",
            "scripts/options_reference.py", doc="docs/slider.md")


if __name__ == "__main__":
    main(sys.argv[1:])
