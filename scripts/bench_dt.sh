#!/usr/bin/env bash
# Work against precision of the granular engine (not a test; an otherwise idle machine): the sheared
# N = 4000 peer state driven at I = 0.03 to the same strain 0.6 with dt = 2e-3 ... 2.5e-4, with the
# scalar reference and the vectorised force loop; mu and Phi time-averaged (blocking errors) against
# the wall time. Writes docs/data/granular_dt_study.txt and docs/granular_work_precision.png.
# About 2 minutes.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh" "$here/build" >/dev/null
g="$here/build/granular/granular"
py="$("$here/scripts/find_python.sh")"
out="$here/docs/data/granular_dt_study.txt"
sheared="$here/scripts/peer/sheared_N4000_I0.03.data"
{
  echo "# granular dt study, $(date -u +%F), $(git -C "$here" describe --always --dirty), $(nproc) cores: $(lscpu | grep 'Model name' | sed 's/.*: *//')"
  echo "# N = 4000 sheared peer state, I = 0.03, kappa2 tangent damping, strain 0.6; columns: kernel dt steps mu mu_err phi phi_err wall_s"
  for kernel in scalar simd; do
    for dt in 2e-3 1e-3 5e-4 2.5e-4; do
      steps=$("$py" -c "print(round(0.6 / (0.03 * $dt)))")
      "$g" bench --from "$sheared" --I 0.03 --dt "$dt" --steps "$steps" --kernel "$kernel" --averages --json |
        "$py" -c "import json,sys; d=json.load(sys.stdin); print(sys.argv[1], d['dt'], d['steps'], '%.4f %.4f %.5f %.5f %.2f' % (d['mu_mean'], d['mu_err'], d['phi_mean'], d['phi_err'], d['wall_s']))" "$kernel"
    done
  done
} | tee "$out"
"$py" - "$out" "$here/docs/granular_work_precision.png" <<'PY'
import sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
rows = [l.split() for l in open(sys.argv[1]) if l.strip() and not l.startswith("#")]
fig, ax = plt.subplots(1, 2, figsize=(9, 3.6))
for kernel, mk in (("scalar", "o"), ("simd", "s")):
    r = [x for x in rows if x[0] == kernel]
    w = [float(x[7]) for x in r]
    for a, (m, e) in zip(ax, ((3, 4), (5, 6))):
        a.errorbar(w, [float(x[m]) for x in r], yerr=[float(x[e]) for x in r], marker=mk, ls="-", capsize=3, label=kernel)
        for x, wi in zip(r, w):
            a.annotate("dt=%g" % float(x[1]), (wi, float(x[m])), textcoords="offset points", xytext=(4, 4), fontsize=7)
for a, lab in zip(ax, (r"$\mu$ (time average)", r"$\Phi$ (time average)")):
    a.set_xscale("log"); a.set_xlabel("wall time [s], strain 0.6, N = 4000, 1 thread"); a.set_ylabel(lab); a.legend()
fig.suptitle("granular work against precision (I = 0.03): dt = 2e-3 is too large; 1e-3 and below agree")
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=110)
PY
