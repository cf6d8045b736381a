#!/usr/bin/env python3
"""One numbering of the paper (Peyneau & Roux 2008, its arXiv/LaTeX text): docs/data/paper_numbering.json
maps every numbered equation, table and figure to its LaTeX label and what it is; docs/paper_numbering.md
shows that map (a generated block). The check (ctest label docs) reads README.md, docs/*.md and the
tutorials' Markdown: every "Eq. N" / "Eqs. N and M" / "Fig. N" / "Figs. N–M" / "Table N" must name
an entry of the map, and the text around a citation of one or two entries (WINDOW characters either
side) must mention what each is about (one of its "words"), so that a citation of the wrong number
fails; a list of three or more ("Figs. 1–10") is checked for existence only.

    paper_refs.py --check | --update
"""
import glob
import json
import os
import re
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
MAP = os.path.join(ROOT, "docs", "data", "paper_numbering.json")
PAGE = os.path.join(ROOT, "docs", "paper_numbering.md")
WINDOW = 160
ROMAN = ["I", "II", "III", "IV", "V", "VI", "VII", "VIII", "IX", "X"]
SEP = r"(?:\s?[,–-]\s?|\s(?:and|or|to)\s)"
PATTERNS = {
    "equations": re.compile(r"\bEqs?\.\s?\(?(\d+(?:\)?" + SEP + r"\(?\d+)*)"),
    "figures": re.compile(r"\bFigs?\.\s?(\d+(?:" + SEP + r"\d+)*)"),
    "tables": re.compile(r"\bTables?\s((?:IV|VI|V|III|II|I)\b(?:" + SEP + r"(?:IV|VI|V|III|II|I)\b)*)"),
}


def numbers(kind, span):
    """The entries a citation span names; a range N–M names every number in it."""
    if kind == "tables":
        toks = re.findall(r"IV|VI|V|III|II|I", span)
        vals = [ROMAN.index(t) + 1 for t in toks]
    else:
        vals = [int(t) for t in re.findall(r"\d+", span)]
    out = []
    for i, v in enumerate(vals):
        out.append(v)
        if i + 1 < len(vals) and re.search(re.escape(str(vals[i])) + r"\s?[–-]\s?" + re.escape(str(vals[i + 1])), span if kind != "tables" else ""):
            out += list(range(v + 1, vals[i + 1]))
    return out


def entries(m):
    idx = {}
    for kind in ("equations", "tables", "figures"):
        for e in m[kind]:
            n = ROMAN.index(e["n"]) + 1 if kind == "tables" else e["n"]
            idx[(kind, n)] = e
    return idx


def documents():
    files = [os.path.join(ROOT, "README.md")] + sorted(glob.glob(os.path.join(ROOT, "docs", "*.md")))
    files += sorted(glob.glob(os.path.join(ROOT, "tutorials", "**", "*.md"), recursive=True))
    return [f for f in files if os.path.abspath(f) != os.path.abspath(PAGE)]


def check_citations(idx):
    bad, count = [], 0
    for f in documents():
        text = open(f, encoding="utf-8").read()
        for kind, pat in PATTERNS.items():
            for mt in pat.finditer(text):
                around = text[max(0, mt.start() - WINDOW): mt.end() + WINDOW]
                line = text.count("\n", 0, mt.start()) + 1
                ns = numbers(kind, mt.group(1))
                for n in ns:
                    count += 1
                    e = idx.get((kind, n))
                    where = f"{os.path.relpath(f, ROOT)}:{line}: '{mt.group(0)}'"
                    if e is None:
                        bad.append(f"{where}: the paper has no {kind[:-1]} {n}")
                    elif len(ns) <= 2 and not any(w.lower() in around.lower() for w in e["words"]):
                        bad.append(f"{where}: {kind[:-1]} {n} is {e['what']} ({e['label']}), which the text around it does not mention")
    return bad, count


def page(m):
    lines = ["<!-- paper_refs.py begin -->", "| kind | number | LaTeX label | what it is |", "|---|---|---|---|"]
    for kind, name in (("equations", "Eq."), ("tables", "Table"), ("figures", "Fig.")):
        for e in m[kind]:
            lines.append(f"| {name} | {e['n']} | `{e['label']}` | {e['what']} |")
    lines.append("<!-- paper_refs.py end -->")
    return "\n".join(lines)


def main(argv):
    m = json.load(open(MAP, encoding="utf-8"))
    block = page(m)
    old = open(PAGE, encoding="utf-8").read()
    a, b = old.index("<!-- paper_refs.py begin -->"), old.index("<!-- paper_refs.py end -->") + len("<!-- paper_refs.py end -->")
    if "--update" in argv:
        open(PAGE, "w", encoding="utf-8").write(old[:a] + block + old[b:])
    elif old[a:b] != block:
        print("docs/paper_numbering.md: the map's table is out of date (run scripts/paper_refs.py --update)")
        return 1
    bad, count = check_citations(entries(m))
    if bad:
        print(f"{len(bad)} of {count} citations of the paper do not match its numbering (docs/paper_numbering.md):")
        print("\n".join(bad))
        return 1
    print(f"all {count} citations of the paper's equations, tables and figures in README, docs and tutorials name "
          "an entry of its numbering and what it is")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
