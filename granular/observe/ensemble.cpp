#include "granular/observe/ensemble.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

#include "common/statistics.hpp"

namespace fl::granular {

std::vector<SizeRow> static_by_size(std::span<const StaticSample> runs, bool skip_ordered) {
  std::map<long, RunningStats> mu, phi;
  std::map<long, double> res;
  for (const auto& r : runs) {
    if (skip_ordered && r.ordered) continue;
    mu[r.N].add(r.mu_stat);
    phi[r.N].add(r.phi_at_tau_max);
    res[r.N] = std::max(res[r.N], r.resolution);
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
    row.resolution = res[n];
    out.push_back(row);
  }
  return out;
}

Eq14Fit fit_eq14(std::span<const SizeRow> rows) {
  Eq14Fit f;
  std::vector<double> Ns, ys, es;
  for (const auto& r : rows) {
    // a mean is known no better than the staircase resolves it: each sample is rounded to a step
    // delta (uniform error, sd delta / sqrt 12), so the error of n samples' mean is at least
    // delta / sqrt(12 n), even when they all fell on the same step (sem = 0)
    const double floor = r.resolution / std::sqrt(12.0 * double(std::max<long>(r.samples, 1)));
    const double e = std::max(r.sem, floor);
    if (!(r.samples > 1 && e > 0)) continue;  // a size without a measured spread or resolution: left out
    Ns.push_back(double(r.N));
    ys.push_back(r.mean);
    es.push_back(e);
  }
  f.sizes = Ns.size();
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
  const CurveFit fm = fit_eq6(points, I_max), fp = fit_eq11(points, I_max);
  f.points = fm.points;
  if (!fm.ok || !fp.ok) return f;
  f.ok = true;
  f.mu0 = fm.params[0]; f.mu0_err = fm.errors[0];
  f.c = fm.params[1]; f.c_err = fm.errors[1];
  f.alpha = fm.params[2]; f.alpha_err = fm.errors[2];
  f.phi0 = fp.params[0]; f.phi0_err = fp.errors[0];
  f.e = fp.params[1];
  f.nu = fp.params[2]; f.nu_err = fp.errors[2];
  return f;
}

double ScatterRatio::add(std::span<const double> values, std::span<const double> blocking_errors) {
  if (values.size() != blocking_errors.size()) throw std::invalid_argument("ScatterRatio: one blocking error per value");
  if (values.size() < 2) return 0.0;  // one pack: no scatter to compare
  double sw = 0, swx = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!(blocking_errors[i] > 0) || !std::isfinite(values[i]))
      throw std::invalid_argument("ScatterRatio: a pack without a positive blocking error or a finite value");
    const double w = 1.0 / (blocking_errors[i] * blocking_errors[i]);
    sw += w;
    swx += w * values[i];
  }
  const double m = swx / sw;
  double here = 0;
  for (std::size_t i = 0; i < values.size(); ++i) here += (values[i] - m) * (values[i] - m) / (blocking_errors[i] * blocking_errors[i]);
  chi2 += here;
  dof += static_cast<int>(values.size()) - 1;
  return here;
}

PackMean pack_mean(std::span<const double> values, std::span<const double> blocking_errors, double scatter_factor) {
  if (values.empty() || values.size() != blocking_errors.size())
    throw std::invalid_argument("pack_mean: one blocking error per value, at least one value");
  if (!(scatter_factor >= 1.0)) throw std::invalid_argument("pack_mean: the scatter factor must be >= 1");
  PackMean m;
  RunningStats s;
  double e2 = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    s.add(values[i]);
    e2 += blocking_errors[i] * blocking_errors[i];
  }
  m.packs = static_cast<int>(values.size());
  m.mean = s.mean();
  m.err_blocking = std::sqrt(e2) / double(values.size());
  if (m.packs > 1) m.err_between = s.stddev() / std::sqrt(double(m.packs));
  const double scaled = scatter_factor * m.err_blocking;
  m.err = m.packs > 1 ? std::max(scaled, m.err_between) : scaled;
  return m;
}

namespace {
// The points of a fit: (I, y, sigma) with I <= I_max and finite values; the error floors keep a
// point with a vanishing error (a one-sample series) from taking all the weight.
struct FitData {
  std::vector<double> x, y, e;
};
FitData fit_data(std::span<const ShearPoint> points, double I_max, bool phi) {
  FitData d;
  for (const auto& p : points) {
    const double v = phi ? p.phi : p.mu, err = phi ? p.phi_err : p.mu_err;
    if (!(p.I > 0) || p.I > I_max || !std::isfinite(v) || !(v > 0)) continue;
    d.x.push_back(p.I);
    if (phi) {  // 1/Phi is the linear variable of Eq. 11
      d.y.push_back(1.0 / v);
      d.e.push_back(std::max(std::isfinite(err) ? err : 0.0, 1e-7) / (v * v));
    } else {
      d.y.push_back(v);
      d.e.push_back(std::max(std::isfinite(err) ? err : 0.0, 1e-6));
    }
  }
  return d;
}

CurveFit power_law_fit(std::span<const ShearPoint> points, double I_max, double exponent, bool phi) {
  CurveFit f;
  f.I_max = I_max;
  f.exponent_fixed = std::isfinite(exponent);
  const FitData d = fit_data(points, I_max, phi);
  f.points = d.x.size();
  const std::size_t need = f.exponent_fixed ? 3 : 4;
  if (f.points < need) {
    f.why = "needs at least " + std::to_string(need) + " points with I <= " + std::to_string(I_max) + " (got " +
            std::to_string(f.points) + ")";
    return f;
  }
  FitResult r;
  if (f.exponent_fixed) {
    std::vector<double> u(d.x.size());
    for (std::size_t i = 0; i < u.size(); ++i) u[i] = std::pow(d.x[i], exponent);
    r = linear_fit(u, d.y, d.e);
    r.params.push_back(exponent);
    r.errors.push_back(0);
    for (auto& row : r.covariance) row.push_back(0);
    r.covariance.push_back({0, 0, 0});
  } else {
    r = fit_power_law(d.x, d.y, d.e, 0.4);
  }
  // Eq. 11 is fitted in 1/Phi: Phi_0 = 1/p0, d Phi_0 = -d p0 / p0^2 (one sign flip in the correlations)
  std::array<double, 3> scale{1, 1, 1};
  if (phi) scale[0] = -1.0 / (r.params[0] * r.params[0]);
  for (int i = 0; i < 3; ++i) {
    f.params[i] = (phi && i == 0) ? 1.0 / r.params[0] : r.params[i];
    f.errors[i] = std::abs(scale[i]) * r.errors[i];
    for (int j = 0; j < 3; ++j) {
      const double den = std::sqrt(r.covariance[i][i] * r.covariance[j][j]);
      f.correlation[i][j] = i == j ? 1.0 : den > 0 ? std::copysign(1.0, scale[i] * scale[j]) * r.covariance[i][j] / den : 0.0;
    }
  }
  f.chi2 = r.chi2;
  f.dof = r.dof;
  f.ok = std::isfinite(f.chi2) && std::isfinite(f.params[0]);
  if (!f.ok) f.why = "the fit did not converge to finite parameters";
  return f;
}

CurveChi2 curve_chi2(std::span<const ShearPoint> points, double I_max, bool phi, double y0, double c, double a) {
  CurveChi2 r;
  const FitData d = fit_data(points, I_max, phi);
  r.points = d.x.size();
  for (std::size_t i = 0; i < d.x.size(); ++i) {
    const double model = (phi ? 1.0 / y0 : y0) + c * std::pow(d.x[i], a);
    const double z = (d.y[i] - model) / d.e[i];
    r.chi2 += z * z;
    if (std::abs(z) > r.max_abs_z) { r.max_abs_z = std::abs(z); r.I_worst = d.x[i]; }
  }
  return r;
}
}  // namespace

CurveFit fit_eq6(std::span<const ShearPoint> points, double I_max, double alpha_fixed) {
  return power_law_fit(points, I_max, alpha_fixed, false);
}
CurveFit fit_eq11(std::span<const ShearPoint> points, double I_max, double nu_fixed) {
  return power_law_fit(points, I_max, nu_fixed, true);
}
CurveChi2 chi2_eq6(std::span<const ShearPoint> points, double I_max, double mu0, double c, double alpha) {
  return curve_chi2(points, I_max, false, mu0, c, alpha);
}
CurveChi2 chi2_eq11(std::span<const ShearPoint> points, double I_max, double phi0, double e, double nu) {
  return curve_chi2(points, I_max, true, phi0, e, nu);
}

}  // namespace fl::granular
