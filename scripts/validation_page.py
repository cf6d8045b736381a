#!/usr/bin/env python3
"""One command for every computed block of the docs: runs each summary script that turns committed
data (docs/data/) and the paper's values (docs/data/paper_values.json) into the tables and verdicts
of docs/validation.md, docs/performance.md, docs/reliability.md and tutorials/TEACHER.md, and the
options reference of docs/granular.md and docs/slider.md from the programs' --help, then the README
and provenance checks.

    validation_page.py --check     # exit 1 if any block is out of date or a claim is not computed
    validation_page.py --update    # rewrite every block from the data

--update also redraws the figures (scripts/plot_paper_figures.py, when matplotlib is there); --check
compares the digests of the figures' inputs with the data (scripts/figure_inputs.py).
"""
import os
import subprocess
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
GENERATORS = [  # (script, its arguments); each takes --check / --update
    ("scripts/procedure_o_summary.py", []),
    ("scripts/cell_summary.py", ["docs/data/cell"]),
    ("scripts/control_summary.py", []),
    ("scripts/fixed_volume_summary.py", []),
    ("scripts/static_calibration.py", ["docs/data/static_creep"]),
    ("scripts/table3_summary.py", []),
    ("scripts/fluctuation_windows.py", []),
    ("scripts/fit_summary.py", []),  # runs `granular fit` (FRICTIONLESS_GRANULAR, default build/granular/granular)
    ("scripts/bench_summary.py", []),
    ("scripts/bad_input_summary.py", []),
    ("tutorials/check_tutorials.py", []),
    ("scripts/status_table.py", []),  # README's status table, from the blocks written above
    ("scripts/paper_refs.py", []),  # the paper's numbering: docs/paper_numbering.md and every citation
    ("scripts/options_reference.py", []),  # the options reference of docs/granular.md, docs/slider.md (--help)
]
CHECKS = ["scripts/repo_checks.py", "scripts/readme_claims.py", "scripts/data_provenance.py", "scripts/figure_inputs.py"]  # they only check


def run(script, args):
    """Runs one script, prints its last line, returns True when it passed."""
    r = subprocess.run([sys.executable, os.path.join(ROOT, script)] + args, cwd=ROOT, capture_output=True, text=True)
    out = (r.stdout + r.stderr).strip()
    print(f"[{script}] {out.splitlines()[-1] if out else 'done'}")
    return r.returncode == 0


def main(argv):
    mode = "--update" if "--update" in argv else "--check"
    failed = [s for s, a in GENERATORS if not run(s, [os.path.join(ROOT, x) for x in a] + [mode])]
    if mode == "--update":
        try:
            import matplotlib  # noqa: F401
            if not run("scripts/plot_paper_figures.py", []):
                failed.append("scripts/plot_paper_figures.py")
        except ImportError:
            print("[scripts/plot_paper_figures.py] no matplotlib here: figures not redrawn (scripts/find_python.sh)")
    failed += [s for s in CHECKS if not run(s, [])]
    if failed:
        print("out of date or not computed: " + ", ".join(failed))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
