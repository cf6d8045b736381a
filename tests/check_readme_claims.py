#!/usr/bin/env python3
"""scripts/readme_claims.py accepts a quoted z only where a generated block computes it for the
quantity, size and fail strain README names, and a value with its error or a distance in errors only
where a block holds it to README's digits: on a small README and docs/ written here, quotes of computed
numbers pass, and quotes borrowing another quantity's, size's or fail strain's verdict, or typed ones, fail."""
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
CHECKER = os.path.join(HERE, "..", "scripts", "readme_claims.py")
BLOCK = """# validation
<!-- fits begin -->
| Eq. 6 free | mu0 = 0.1057 ± 0.0019, alpha = 0.471 ± 0.036 | mu0 0.1057 vs 0.1000 ± 0.0030: z = +1.6, agrees; alpha 0.4710 vs 0.3900 ± 0.0200: z = +2.0, agrees |
Eq. 12: Phi*_0 = Phi_0 + k_1 / sqrt(4000) = 0.64087 ± 0.00015 vs 0.641 ± 0.0005: z = -0.2, agrees.
Verdicts: disagreeing: N = 500, kappa = 3.9e+04, I = 3.2e-5, B sqrt(N) (z = -2.5).
Verdicts: disagreeing: I = 0.032 N = 4000 mu* (z = +3.1, +0.9 %).
| Eq. 6: our points against the paper's curve | chi2 = 14.9 over 7 points | worst point I = 1e-05, 2.7 errors off |
<!-- fits end -->
<!-- static begin -->
N = 256, mu_stat: paper 0.246 +- 0.022: g_f = 0.2: 0.201, z = -3.4 low; g_f = 0.5: 0.212, z = -2.8 low
N = 500, mu_stat: paper 0.210 +- 0.007: g_f = 0.2: 0.182, z = -3.1 low; g_f = 0.5: 0.191, z = -1.6 agrees
<!-- static end -->
outside a block: alpha z = +3.3
"""
CASES = [  # (README text, expected exit status, what it shows)
    ("the free fit's α = 0.47 ± 0.04 sits at the edge (z = +2.0).", 0, "alpha's own verdict"),
    ("Eq. 12's Φ\\*_0 = 0.6409 (z = −0.2).", 0, "Phi*_0's verdict, minus sign as README types it"),
    ("Δμ/μ\\* at N = 500 is low (z = −2.5).", 0, "B sqrt(N) is Eq. 5's Delta mu/mu*, N matching"),
    ("with the default fail strain (0.5) μ_stat is low at N = 256 and 500 (z = −2.8, −1.6).", 0,
     "a list of z's, each on its own N's line at g_f = 0.5"),
    ("μ_stat at N = 256 rises (N = 256: to z = −2.8 at a fail strain of 0.5).", 0, "fail strain named after the z"),
    ("the free fit's μ\\*_0 is high (z = +2.0).", 1, "mu0's z is +1.6: +2.0 is alpha's"),
    ("Φ\\*_0 agrees (z = +1.6).", 1, "+1.6 is mu0's"),
    ("Δμ/μ\\* at N = 256 is low (z = −2.5).", 1, "the -2.5 is N = 500's"),
    ("with the default fail strain (0.5) μ_stat is low at N = 256 (z = −3.4).", 1, "-3.4 is at g_f = 0.2"),
    ("μ_stat is low at N = 256 and 500 (z = −1.6, −2.8).", 1, "sizes swapped"),
    ("α is high (z = +3.3).", 1, "not in a generated block"),
    ("it agrees (z = −0.2).", 1, "no quantity named"),
    ("Φ\\*_0 = 0.6409 ± 0.0002 against the paper's 0.6410 ± 0.0005 (z = −0.2).", 0,
     "values with errors as the block's 0.64087 ± 0.00015 and 0.641 ± 0.0005 round"),
    ("Φ\\*_0 = 0.6412 ± 0.0002 (z = −0.2).", 1, "a typed value no block holds"),
    ("Φ\\*_0 = 0.6409 ± 0.0004 (z = −0.2).", 1, "a typed error no block holds"),
    ("μ\\* at 10⁻⁵ lies 2.7 errors above the paper's curve.", 0, "a distance in errors the block states"),
    ("μ\\* at 10⁻⁵ lies 3.1 errors above the paper's curve.", 1, "a typed distance in errors"),
    ("at N = 4000, 3.2·10⁻² it is 0.9 % high.", 0, "a relative difference the block states"),
    ("at N = 4000, 3.2·10⁻² it is 0.9 % low.", 1, "the block's +0.9 % is high"),
    ("at N = 4000, 3.2·10⁻² it is 1.2 % high.", 1, "a typed relative difference"),
]


def main():
    bad = []
    with tempfile.TemporaryDirectory() as root:
        os.mkdir(os.path.join(root, "docs"))
        with open(os.path.join(root, "docs", "validation.md"), "w") as f:
            f.write(BLOCK)
        for text, want, why in CASES:
            with open(os.path.join(root, "README.md"), "w") as f:
                f.write("# README\n\n" + text + "\n")
            r = subprocess.run([sys.executable, CHECKER, "--root", root], capture_output=True, text=True)
            status = "ok" if r.returncode == want else "WRONG"
            print(f"{status}: exit {r.returncode} (want {want}) for {text!r}: {why}")
            if r.returncode != want:
                bad.append(text)
    if bad:
        print(f"{len(bad)} of {len(CASES)} cases judged wrongly")
        return 1
    print(f"all {len(CASES)} cases judged as they should be")
    return 0


if __name__ == "__main__":
    sys.exit(main())
