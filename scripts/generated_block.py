"""The generated blocks of the docs: the text between `<!-- NAME begin -->` and `<!-- NAME end -->`
of a Markdown file is what a summary script computes from the committed data.

    replaced(doc, name, text) -> (old body, new body)
    check_or_update(doc, name, text, argv, data, command) -> True when --check handled it (exits 1 if stale)
"""
import json
import math
import os
import subprocess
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


def positional(argv):
    """The arguments that are not options: --flags, and --granular with its value, left out."""
    out, skip = [], False
    for a in argv:
        if skip:
            skip = False
        elif a == "--granular":
            skip = True
        elif not a.startswith("--"):
            out.append(a)
    return out


def program_path(argv, name):
    """One of the programs (granular, slider) a generator runs: --NAME PATH, $FRICTIONLESS_NAME, or
    build/NAME/NAME."""
    if "--" + name in argv:
        return argv[argv.index("--" + name) + 1]
    here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    return os.environ.get("FRICTIONLESS_" + name.upper(), os.path.join(here, "build", name, name))


def granular_path(argv):
    """The granular binary the generators run `granular fit` with (program_path)."""
    return program_path(argv, "granular")


# Table III's columns in docs/data/paper_values.json (table_III rows), in the paper's order:
# mu*, Delta mu / mu*, mu*,100, Phi, Delta Phi / Phi, Phi,100
TABLE_III_KEYS = ("mu", "dmu_rel", "mu_top1", "phi", "dphi_rel", "phi_top1")


def whole_run(j):
    """Whether a result's wall_s is its whole run's (not only the last invocation of a run resumed from a
    checkpoint that did not keep the earlier time)."""
    return j.get("wall_s_whole_run", "--resume" not in j.get("provenance", {}).get("command", ""))


def wall_text(j):
    """A result's wall seconds as the cost lines print them: ">= X" where whole_run(j) is false."""
    return f"{'' if whole_run(j) else '>= '}{j['wall_s']:.0f}"


def granular_fit(g, args):
    """`granular fit ARGS --json` (docs/granular.md): the merged points, their errors and the fits."""
    cmd = [g, "fit"] + list(args) + ["--json"]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    if r.returncode != 0:
        sys.exit(f"{' '.join(cmd)} exited {r.returncode}: {r.stderr[-600:]}")
    return json.loads(r.stdout)


def default_group(out, N, kappa):
    """The `granular fit` group of N, kappa with the default protocol (zeta 0.98, inertial cell law,
    default mass and rate cap); None when there is none."""
    gs = [g for g in out["shear"] if g["N"] == N and abs(g["kappa"] - kappa) < 1 and abs(g["zeta"] - 0.98) < 1e-9
          and g.get("cell_law") == "inertial" and abs(g.get("cell_mass", 0) - 0.01) < 1e-12 and "max_rate=default" in g["group"]]
    if len(gs) > 1:
        sys.exit(f"more than one default-protocol group for N = {N}, kappa = {kappa}")
    return gs[0] if gs else None


def scatter_text(grp):
    """One line on how a `granular fit` group's blocking errors compare with its packs' scatter (the
    Birge ratio pooled over its points with >= 2 packs) and the factor its points' errors carry."""
    parts = []
    for k, name in (("mu", "mu*"), ("phi", "Phi")):
        s = grp["blocking_scatter"][k]
        if s["dof"] == 0:
            parts.append(f"{name}: no point with two packs, blocking errors unscaled")
        else:
            top = max(grp["points"], key=lambda q: q[k + "_scatter_chi2"])
            # whether one point sets the ratio: the pooled ratio without it
            rest_chi2, rest_dof = s["chi2"] - top[k + "_scatter_chi2"], s["dof"] - (len(top["files"]) - 1)
            rest = (f"; without it {rest_chi2:.1f}/{rest_dof}, ratio {math.sqrt(rest_chi2 / rest_dof):.2f}" if rest_dof > 0
                    else "")
            parts.append(f"{name}: chi2/dof = {s['chi2']:.1f}/{s['dof']}, ratio {s['ratio']:.2f}, errors x {s['factor']:.2f} "
                         f"(largest share: I = {top['I']:g}, chi2 {top[k + '_scatter_chi2']:.1f}{rest})")
    return ("Packs' scatter against their blocking errors (pooled over the points with two or more packs; a "
            "ratio above 1 scales every point's blocking error, one-pack points included): " + "; ".join(parts) + ".")


def fit_point(out, paths):
    """The (group, point) of `granular fit` output OUT whose runs are exactly the result files PATHS (a
    point's packs); exits when none is (the runs were split over groups, or one was left out)."""
    want = sorted(os.path.realpath(p) for p in paths)
    for grp in out["shear"]:
        for q in grp["points"]:
            if sorted(os.path.realpath(f) for f in q["files"]) == want:
                return grp, q
    sys.exit(f"granular fit has no point of exactly these runs: {', '.join(os.path.basename(p) for p in paths)}")


def has_number(j, key):
    """the result J has a finite number for KEY (older results lack *_rel_fluct_err; a withheld
    *_top1_err is null)"""
    return isinstance(j.get(key), (int, float)) and math.isfinite(j[key])


def pack_point(rs, key, err_key=None, source=False):
    """(mean, error, packs) of KEY over the runs RS (the packs of a point): the error is the larger of
    the runs' own errors ERR_KEY combined as a mean's, sqrt(mean(e^2) / n), and the between-pack standard
    error. A run without ERR_KEY (older results lack *_rel_fluct_err, *_top1_err; *_top1_err is withheld
    below one independent excursion) is taken to have its sibling runs' rms error (same material,
    protocol and length); with none, the between-pack error alone (NaN with one pack). Runs without a
    number for KEY are left out. SOURCE: a fourth item says which error the point took ("blocking",
    "between packs" or None where it has none)."""
    rs = [r for r in rs if isinstance(r.get(key), (int, float))]
    n = len(rs)
    if n == 0:
        return (float("nan"), float("nan"), 0) + ((None,) if source else ())
    mean = sum(r[key] for r in rs) / n
    between = math.sqrt(sum((r[key] - mean) ** 2 for r in rs) / (n - 1)) / math.sqrt(n) if n > 1 else float("nan")
    own = [r[err_key] for r in rs if err_key and has_number(r, err_key)]
    if own:
        within = math.sqrt(sum(e * e for e in own) / len(own) / n)
        err, how = (between, "between packs") if n > 1 and between > within else (within, "blocking")
    else:
        err, how = between, ("between packs" if n > 1 else None)
    return (mean, err, n) + ((how,) if source else ())


def t_crit(nu, p=0.975):
    """the p-quantile of Student's t with NU (> 0, not necessarily whole) degrees of freedom: bisection on
    its CDF, integrated by Simpson's rule"""
    pdf = lambda x: math.gamma((nu + 1) / 2) / (math.sqrt(nu * math.pi) * math.gamma(nu / 2)) * (1 + x * x / nu) ** (-(nu + 1) / 2)

    def cdf(t, m=2000):
        h = t / m
        return 0.5 + h / 3 * sum((1 if k in (0, m) else 4 if k % 2 else 2) * pdf(k * h) for k in range(m + 1))
    lo, hi = 0.0, 100.0
    for _ in range(60):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if cdf(mid) < p else (lo, mid)
    return (lo + hi) / 2
