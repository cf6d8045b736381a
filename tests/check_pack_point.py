#!/usr/bin/env python3
"""The error rule of a point made of packs (scripts/generated_block.pack_point), which the Table III,
Eq. 5, cell and static blocks use for fluctuations and top percentiles: the larger of the runs' own
errors combined as a mean's and the between-pack standard error; a run whose own error is missing
(older results, or a top-percentile error withheld below one independent excursion) takes its
siblings' rms error; a single pack without an error has none. Each case's expected value is worked
by hand from the numbers in it."""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
from generated_block import pack_point  # noqa: E402

fails = []


def check(what, got, want, tol=1e-12):
    ok = math.isnan(got) if math.isnan(want) else abs(got - want) <= tol  # a NaN where a number is due fails
    if not ok:
        fails.append(f"{what}: got {got}, want {want}")


# two packs that agree closely, each with its own error 0.003 and 0.004: within = 5e-3 / 2 beats between
rs = [{"x": 1.000, "x_err": 0.003}, {"x": 1.001, "x_err": 0.004}]
m, e, n, how = pack_point(rs, "x", "x_err", source=True)
check("mean", m, 1.0005)
check("within", e, 0.0025)
if (n, how) != (2, "blocking"):
    fails.append(f"two close packs: want (2, blocking), got {(n, how)}")

# two packs far apart: the between-pack standard error |a - b| / 2 = 0.05 wins
m, e, n, how = pack_point([{"x": 1.0, "x_err": 0.003}, {"x": 1.1, "x_err": 0.004}], "x", "x_err", source=True)
check("between", e, 0.05)
if how != "between packs":
    fails.append(f"packs far apart: want between packs, got {how}")

# one run lacks its error (None, as JSON null, or absent): it takes the other's, sqrt(0.004^2 / 2)
for missing in ({"x": 1.001, "x_err": None}, {"x": 1.001}, {"x": 1.001, "x_err": float("nan")}):
    m, e, n, how = pack_point([{"x": 1.000, "x_err": 0.004}, missing], "x", "x_err", source=True)
    check(f"sibling's error ({missing})", e, 0.004 / math.sqrt(2))
    if how != "blocking":
        fails.append(f"sibling's error: want blocking, got {how}")

# no run has an error: the between-pack error alone; one such pack: none at all
m, e, n, how = pack_point([{"x": 1.0}, {"x": 1.1}], "x", "x_err", source=True)
check("no own errors", e, 0.05)
m, e, n, how = pack_point([{"x": 1.0}], "x", "x_err", source=True)
check("one pack, no error", e, float("nan"))
if how is not None:
    fails.append(f"one pack without an error: want None, got {how}")

# runs without the value are left out; the 3-tuple form is the same point
m, e, n = pack_point([{"x": 2.0, "x_err": 0.1}, {"x": None, "x_err": 0.1}], "x", "x_err")
check("value missing: mean", m, 2.0)
check("value missing: error", e, 0.1)
if n != 1:
    fails.append(f"value missing: want 1 pack, got {n}")

if fails:
    sys.exit("pack_point:\n  " + "\n  ".join(fails))
print("pack_point: 8 cases as worked by hand")
