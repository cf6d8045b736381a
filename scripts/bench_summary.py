#!/usr/bin/env python3
"""The performance numbers of docs/performance.md, computed from the benchmark data.

Usage: scripts/bench_summary.py [--update | --check]
Reads docs/data/granular_bench.txt (scripts/bench_granular.sh) and docs/data/cost_table.csv
(scripts/cost_table.sh); prints the tables and verdicts (medians over the repeated runs, with the
range); --update writes them between the markers of docs/performance.md, --check (ctest label docs)
fails when that block is not what the committed data give.
Verdicts against issue 13's targets: >= 5x LAMMPS per particle-step on one thread, >= 1.8x on two
threads at N >= 4000 (from the interleaved rounds of section 5 where the data have them, beside the
machine's ceiling: two independent one-thread runs side by side), a 2-thread run under load at most
1.2x the 1-thread time under the same load.
"""
import csv
import glob
import os
import statistics
import sys

from generated_block import publish

here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
bench = os.path.join(here, "docs", "data", "granular_bench.txt")
# the cost tables, one per machine: cost_table.csv, then the other machines' cost_table_*.csv
costs = [os.path.join(here, "docs", "data", "cost_table.csv")] + sorted(glob.glob(os.path.join(here, "docs", "data", "cost_table_*.csv")))
# One full run of scripts/bench_granular.sh starts at its "# granular bench, DATE, REV, K cores: CPU" line;
# runs are pooled per machine (the CPU named there), never across machines, and per revision where a
# machine was measured at more than one.
runs = []  # {"header", "machine", "rev", "group", "latency": [...], "rows": [...]}
for line in open(bench):
    line = line.strip()
    if not line:
        continue
    if line.startswith("# granular bench"):
        header = line.lstrip("# ")
        rev = header.split(",")[2].strip().replace("-dirty", "") if header.count(",") >= 3 else "?"
        runs.append({"header": header, "machine": header.split("cores:", 1)[-1].strip(), "rev": rev, "latency": [], "rows": []})
        continue
    if line.startswith("# core-to-core one-way latency"):
        runs[-1]["latency"] += [float(x) for x in line.split(":", 1)[1].split()]
        continue
    if line.startswith("#"):
        continue
    f = line.split()
    runs[-1]["rows"].append({"run": len(runs) - 1, "what": f[0], "N": int(f[1]), "threads": int(f[2]), "kernel": f[3], "simd": f[4],
                             "ns": float(f[5]), "rss": float(f[6]) if len(f) > 6 and f[6] != "-" else None})
# a machine measured at several revisions is summarised once per revision (a change may have moved its numbers)
revisions = {}
for r in runs:
    revisions.setdefault(r["machine"], set()).add(r["rev"])
for r in runs:
    r["group"] = r["machine"] + (f", revision {r['rev']}" if len(revisions[r["machine"]]) > 1 else "")
groups = list(dict.fromkeys(r["group"] for r in runs))  # in the order the data file first names them


def med(xs):
    return statistics.median(xs) if xs else float("nan")


def rng(xs):
    return f"{min(xs):.1f}-{max(xs):.1f}" if len(xs) > 1 else (f"{xs[0]:.1f}" if xs else "-")


out = []
p = out.append


def summarize(group):
    """The tables and verdicts of one group's runs (a machine, or a machine at one revision)."""
    mine = [r for r in runs if r["group"] == group]
    rows = [row for r in mine for row in r["rows"]]
    latency = [x for r in mine for x in r["latency"]]

    def sel(**kw):
        return [r["ns"] for r in rows if all(r[k] == v for k, v in kw.items())]

    if len(groups) > 1:
        p(f"### {group}")
        p("")
    p(f"Data: `docs/data/granular_bench.txt`, {len(mine)} full run(s) of the script on this machine (" +
      "; ".join(r["header"] for r in mine) + "), pooled: medians of all repetitions, range in brackets.")
    p("")
    p("**Force loops** (N = 4000 sheared state, 1 thread, ns per particle-step):")
    p("")
    p("| kernel | instruction set | ns/particle-step | runs |")
    p("|---|---|---|---|")
    for kernel, simd in [("scalar", None), ("simd", "baseline"), ("simd", "avx2"), ("simd", "avx512"), ("simd-rsqrt", "avx512")]:
        xs = [r["ns"] for r in rows if r["what"] == "kernel" and r["kernel"] == kernel and (simd is None or r["simd"] == simd)]
        if xs:
            p(f"| {kernel} | {simd or 'baseline (the reference)'} | {med(xs):.1f} [{rng(xs)}] | {len(xs)} |")
    p("")
    p("**Size and threads** (default kernel; peak memory of the process):")
    p("")
    p("| N | 1 thread | 2 threads | speed-up | peak memory [MB] |")
    p("|---|---|---|---|---|")
    sizes = sorted({r["N"] for r in rows if r["what"] == "size"})
    mem = {}
    for N in sizes:
        one, two = sel(what="size", N=N, threads=1), sel(what="size", N=N, threads=2)
        rss = max(r["rss"] for r in rows if r["what"] == "size" and r["N"] == N and r["rss"])
        mem[N] = rss
        p(f"| {N} | {med(one):.1f} | {med(two):.1f} | {med(one) / med(two):.2f} | {rss / 1024:.0f} |")
    if len(sizes) >= 2:
        a, b = sizes[-2], sizes[-1]
        p("")
        p(f"Memory per grain (from N = {a} to {b}): {(mem[b] - mem[a]) * 1024 / (b - a):.0f} bytes.")
    if latency:
        p("")
        p(f"A cache line between cores 0 and 1 (scripts/core_to_core.cpp, one way): {med(latency):.0f} ns [{rng(latency)}], "
          f"{len(latency)} measurements.")
    g1, l1 = sel(what="granular", threads=1), sel(what="lammps", threads=1)
    g2, l2 = sel(what="granular", threads=2), sel(what="lammps", threads=2)
    verdicts = []
    if g1 and l1:
        pairs = [l / g for l, g in zip(l1, g1)]  # each LAMMPS run against the granular run just before it
        r1 = med(pairs)
        per_run = [med(sel(what="lammps", threads=1, run=k)) / med(sel(what="granular", threads=1, run=k))
                   for k in sorted({r["run"] for r in rows if r["what"] == "lammps"})]
        p("")
        p(f"**LAMMPS side by side** (N = 4000, interleaved, {len(g1)} pairs): 1 thread {med(g1):.1f} [{rng(g1)}] ns against "
          f"LAMMPS {med(l1):.1f} [{rng(l1)}] ns; the median of the {len(pairs)} interleaved pairs' ratios: **{r1:.2f}x**; 2 threads {med(g2):.1f} [{rng(g2)}] against 2 ranks "
          f"{med(l2):.1f} [{rng(l2)}]: {med(l2) / med(g2):.2f}x.")
        verdicts.append(f"one thread >= 5x LAMMPS: {'met' if r1 >= 5 else 'not met'} (median of the interleaved pairs {r1:.2f}x; per run "
                        + ", ".join(f"{x:.2f}x" for x in per_run) +
                        f"; pairs {min(pairs):.2f}-{max(pairs):.2f}, {sum(x >= 5 for x in pairs)} of {len(pairs)} at 5x or more)")
    # The two-core ceiling (section 5): in each round one thread alone, two threads, and two one-thread
    # runs side by side; per round the speed-up t1/t2 and the side-by-side throughput t1 (1/ta + 1/tb).
    ceiling, interleaved, halves = {}, {}, {}
    for N in sorted({r["N"] for r in rows if r["what"] == "alone"}):
        for k in sorted({r["run"] for r in rows if r["what"] == "alone" and r["N"] == N}):
            one, two = sel(what="alone", N=N, run=k), sel(what="team", N=N, run=k)
            side = sel(what="side", N=N, run=k)
            rounds = min(len(one), len(two), len(side) // 2)
            for i in range(rounds):
                interleaved.setdefault(N, []).append(one[i] / two[i])
                ceiling.setdefault(N, []).append(one[i] * (1 / side[2 * i] + 1 / side[2 * i + 1]))
                # an equal split waits for the slower core: 2 t1 / max(ta, tb)
                halves.setdefault(N, []).append(2 * one[i] / max(side[2 * i], side[2 * i + 1]))
    if ceiling:
        p("")
        p("**The machine's two-core ceiling** (interleaved rounds of one thread alone, two threads, and two independent "
          "one-thread runs side by side, which share no data: no split of one run's work over the two cores can beat their "
          "combined throughput). Medians over the rounds, range in brackets: " +
          "; ".join(f"N = {N}: two threads {med(interleaved[N]):.2f}x [{rng(interleaved[N])}], the two side-by-side runs "
                    f"{med(ceiling[N]):.2f}x [{rng(ceiling[N])}] one thread's throughput, {med(halves[N]):.2f}x "
                    f"[{rng(halves[N])}] for an equal split, which waits for the slower of the two ({len(ceiling[N])} rounds)"
                    for N in ceiling) + ".")
    big = [N for N in sizes if N >= 4000]
    if big:
        # the interleaved rounds where there are some (a VM's slow phase hits all three alike), else the size table
        sp = {N: med(interleaved[N]) if N in interleaved else
              med(sel(what="size", N=N, threads=1)) / med(sel(what="size", N=N, threads=2)) for N in big}
        ok = all(s >= 1.8 for s in sp.values())
        verdicts.append("two threads >= 1.8x at N >= 4000: " + ("met" if ok else "not met") + " (" +
                        ", ".join(f"N = {N}: {s:.2f}x" + (f" against the machine's ceiling {med(ceiling[N]):.2f}x" if N in ceiling else "")
                                  for N, s in sp.items()) + ")")
    for N in sorted({r["N"] for r in rows if r["what"] == "loaded"}):
        lo1, lo2 = sel(what="loaded", N=N, threads=1), sel(what="loaded", N=N, threads=2)
        if lo1 and lo2:
            ratio = med(lo2) / med(lo1)
            idle = sel(what="size", N=N, threads=1), sel(what="size", N=N, threads=2)
            p("")
            p(f"**Under load** (one other CPU-bound process, N = {N}): 1 thread {med(lo1):.1f} [{rng(lo1)}], 2 threads "
              f"{med(lo2):.1f} [{rng(lo2)}] ns per particle-step (idle: {med(idle[0]):.1f} and {med(idle[1]):.1f}).")
            verdicts.append(f"N = {N}, 2 threads under load at most 1.2x the 1-thread time: "
                            f"{'met' if ratio <= 1.2 else 'not met'} ({ratio:.2f}x)")
    p("")
    p("Verdicts (issue 13's targets" + (f", on {group}" if len(groups) > 1 else "") + "): " + "; ".join(verdicts) + ".")
    p("")


for group in groups:
    summarize(group)
del out[-1]
def read_variants(path):
    """{section: {variant: [ns, ...]}} of a file of "variant ns_per_particle_step ..." lines, in sections
    headed "## name" ("" before the first); '#' lines are comments. A line of another shape is an error."""
    sets, name = {}, ""
    for line in open(path):
        if line.startswith("## "):
            name = line[3:].strip()
        elif line.strip() and not line.startswith("#"):
            k, x = line.split()[:2]
            sets.setdefault(name, {}).setdefault(k, []).append(float(x))
    return sets


# timing probes: the pair loop's square roots and division removed one by one (docs/data/granular_probe_sqrt_*.txt)
for path in sorted(glob.glob(os.path.join(here, "docs", "data", "granular_probe_sqrt_*.txt"))):
    sets = read_variants(path)
    parts = []
    for name, v in sets.items():
        if "A" in v and "D" in v:
            m = {k: med(x) for k, x in v.items()}
            parts.append(f"{name}: " + ", ".join(f"{k} {m[k]:.1f}" for k in sorted(m)) +
                         f" ns ({len(v['A'])} rounds; all removed: {100 * (m['A'] - m['D']) / m['A']:.0f} % of the step)")
    if parts:
        p("")
        p(f"**Timing probe: square roots and division removed from the pair loop** (`{os.path.relpath(path, here)}`; "
          "A the kernel, B without the dashpot's square root, C also without the division, D also without sqrt(h); medians): "
          + "; ".join(parts) + ".")
# the simd-rsqrt loop against simd and LAMMPS, interleaved rounds: docs/data/granular_rsqrt*.txt (scripts/bench_rsqrt.sh)
for path in sorted(glob.glob(os.path.join(here, "docs", "data", "granular_rsqrt*.txt"))):
    head = [line[2:].strip() for line in open(path) if line.startswith("# ")]
    v = read_variants(path).get("", {})
    if {"simd", "rsqrt", "lammps"} <= set(v) and len(v["simd"]) == len(v["rsqrt"]) == len(v["lammps"]):
        n = len(v["lammps"])
        ratio = {k: [l / x for l, x in zip(v["lammps"], v[k])] for k in ("simd", "rsqrt")}
        gain = [100 * (a - b) / a for a, b in zip(v["simd"], v["rsqrt"])]
        p("")
        p(f"**The simd-rsqrt loop** (`{os.path.relpath(path, here)}`, `scripts/bench_rsqrt.sh`; {head[0]}; medians of {n} "
          f"interleaved rounds, [range]): simd {med(v['simd']):.1f} [{rng(v['simd'])}], simd-rsqrt {med(v['rsqrt']):.1f} "
          f"[{rng(v['rsqrt'])}], LAMMPS {med(v['lammps']):.1f} [{rng(v['lammps'])}] ns per particle-step; simd-rsqrt saves "
          f"{med(gain):.0f} % of the step (median of the rounds' gains, [{min(gain):.0f}, {max(gain):.0f}] %); LAMMPS / ours per round: "
          f"simd {med(ratio['simd']):.2f}x ({sum(r >= 5 for r in ratio['simd'])} of {n} rounds at 5x or more), "
          f"simd-rsqrt {med(ratio['rsqrt']):.2f}x ({sum(r >= 5 for r in ratio['rsqrt'])} of {n}).")
# the schedule's first hold (team_schedule.hpp), before and after, under load: docs/data/granular_underload_*.txt
for path in sorted(glob.glob(os.path.join(here, "docs", "data", "granular_underload_*.txt"))):
    head = [line[2:].strip() for line in open(path) if line.startswith("# ")]
    v = read_variants(path).get("", {})
    if {"one", "old", "new"} <= set(v):
        p("")
        p(f"**The schedule's first hold under load** (`{os.path.relpath(path, here)}`; {head[0]}): one thread {med(v['one']):.1f} "
          f"[{rng(v['one'])}], two threads with a first hold of 40 probes {med(v['old']):.1f} [{rng(v['old'])}] "
          f"({med(v['old']) / med(v['one']):.2f}x), of 4 probes {med(v['new']):.1f} [{rng(v['new'])}] ({med(v['new']) / med(v['one']):.2f}x), "
          f"medians of {len(v['one'])} rounds.")
for cost in (c for c in costs if os.path.exists(c)):
    p("")
    first = open(cost).readline()
    where = f" on {first.split('cores:', 1)[1].split(',')[0].strip()}" if first.startswith("#") and "cores:" in first else ""
    p(f"**Cost table** (`{os.path.relpath(cost, here)}`, `scripts/cost_table.sh`, measured{where}): wall time per unit strain, hours, "
      "at each material's default dt (kappa1 = 3.9e4, kappa2 = 8.4e3):")
    p("")
    data = [r for r in csv.DictReader(line for line in open(cost) if not line.startswith("#"))]
    Is = sorted({float(r["I"]) for r in data})
    p("| N | kappa | threads | " + " | ".join(f"I = {I:g}" for I in Is) + " |")
    p("|---|---|---|" + "---|" * len(Is))
    keys = sorted({(int(r["N"]), float(r["kappa"]), int(r["threads"])) for r in data}, key=lambda k: (k[0], -k[1], k[2]))
    for N, kappa, t in keys:
        cells = []
        for I in Is:
            m = [r for r in data if int(r["N"]) == N and float(r["kappa"]) == kappa and int(r["threads"]) == t and float(r["I"]) == I]
            cells.append(f"{float(m[0]['wall_h_per_unit_strain']):.3g}" if m else "-")
        p(f"| {N} | {kappa:g} | {t} | " + " | ".join(cells) + " |")
dts = os.path.join(here, "docs", "data", "granular_dt_study.txt")
if os.path.exists(dts):
    p("")
    p("**Work against precision** (`docs/data/granular_dt_study.txt`, `scripts/bench_dt.sh`; strain 0.6 at I = 0.03, "
      "N = 4000; figure `docs/granular_work_precision.png`):")
    p("")
    p("| kernel | dt | mu (blocking error) | Phi | wall [s] |")
    p("|---|---|---|---|---|")
    for line in open(dts):
        if line.startswith("#") or not line.strip():
            continue
        k, dt, steps, mu, mue, phi, phie, w = line.split()
        p(f"| {k} | {float(dt):g} | {float(mu):.4f} +- {float(mue):.4f} | {float(phi):.5f} +- {float(phie):.5f} | {float(w):.1f} |")
text = "\n".join(out)
publish("bench_summary.py", text + "\n", sys.argv, "docs/data/granular_bench.txt and cost_table*.csv",
        "scripts/bench_summary.py", doc="docs/performance.md")
