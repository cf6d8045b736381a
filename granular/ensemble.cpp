#include "ensemble.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "common/statistics.hpp"

namespace fl::granular {

std::vector<SizeRow> static_by_size(std::span<const StaticSample> runs, bool skip_ordered) {
  std::map<long, RunningStats> mu, phi;
  for (const auto& r : runs) {
    if (skip_ordered && r.ordered) continue;
    mu[r.N].add(r.mu_stat);
    phi[r.N].add(r.phi_at_tau_max);
  }
  std::vector<SizeRow> out;
  for (auto& [n, rs] : mu) {
    SizeRow row;
    row.N = n;
    row.samples = static_cast<long>(rs.count());
    row.mean = rs.mean();
    row.std = rs.count() > 1 ? rs.stddev() : NAN;
    row.sem = row.std / std::sqrt(double(rs.count()));
    row.phi_mean = phi[n].mean();
    out.push_back(row);
  }
  return out;
}

Eq13Fit fit_eq13(std::span<const SizeRow> rows) {
  Eq13Fit f;
  f.sizes = rows.size();
  std::vector<double> Ns, ys, es;
  for (const auto& r : rows) {
    if (!(r.samples > 1 && r.sem > 0)) return f;  // every size needs a measured spread
    Ns.push_back(double(r.N));
    ys.push_back(r.mean);
    es.push_back(r.sem);
  }
  if (Ns.size() < 2) return f;
  const FitResult fr = fit_inverse_sqrt(Ns, ys, es);
  f.ok = true;
  f.mu_inf = fr.params[0];
  f.mu_inf_err = fr.errors[0];
  f.d = fr.params[1];
  f.d_err = fr.errors[1];
  f.chi2 = fr.chi2;
  f.dof = fr.dof;
  return f;
}

SweepFits fit_sweep(std::span<const ShearPoint> points, double I_max) {
  SweepFits f;
  f.I_max = I_max;
  std::vector<double> x, ym, em, yp, ep;
  for (const auto& p : points) {
    if (p.I > I_max || !std::isfinite(p.mu) || !std::isfinite(p.phi)) continue;
    x.push_back(p.I);
    ym.push_back(p.mu);
    em.push_back(std::max(p.mu_err, 1e-6));
    yp.push_back(1.0 / p.phi);
    ep.push_back(std::max(p.phi_err, 1e-7) / (p.phi * p.phi));
  }
  f.points = x.size();
  if (x.size() < 4) return f;
  const FitResult fm = fit_power_law(x, ym, em), fp = fit_power_law(x, yp, ep);
  f.ok = true;
  f.mu0 = fm.params[0]; f.mu0_err = fm.errors[0];
  f.c = fm.params[1]; f.c_err = fm.errors[1];
  f.alpha = fm.params[2]; f.alpha_err = fm.errors[2];
  f.phi0 = 1.0 / fp.params[0]; f.phi0_err = fp.errors[0] / (fp.params[0] * fp.params[0]);
  f.e = fp.params[1];
  f.nu = fp.params[2]; f.nu_err = fp.errors[2];
  return f;
}

}  // namespace fl::granular
