#include "report.hpp"

#include <cstdio>

namespace fl::granular::cli {

json mat_json(const Mat3& m) {
  json a = json::array();
  for (int i = 0; i < 3; ++i) a.push_back({m(i, 0), m(i, 1), m(i, 2)});
  return a;
}

json to_json(const SizeRow& r) {
  return {{"N", r.N}, {"samples", r.samples}, {"mu_stat_mean", r.mean}, {"mu_stat_std", number_or_null(r.std)},
          {"mu_stat_sem", number_or_null(r.sem)}, {"phi_at_tau_max_mean", r.phi_mean}};
}

json to_json(const Eq13Fit& f) {
  if (!f.ok) return {{"note", "the fit of Eq. 13 needs at least 2 sizes with at least 2 samples each"}};
  return {{"mu_inf", f.mu_inf}, {"mu_inf_err", f.mu_inf_err}, {"d", f.d}, {"d_err", f.d_err},
          {"chi2", f.chi2},     {"dof", f.dof},               {"sizes", f.sizes}};
}

json to_json(const SweepFits& f) {
  if (!f.ok) {
    char b[120];
    std::snprintf(b, sizeof b, "fits need at least 4 values of I <= %g (got %zu)", f.I_max, f.points);
    return {{"note", b}};
  }
  return {{"mu0", f.mu0},   {"mu0_err", f.mu0_err}, {"c", f.c},       {"c_err", f.c_err},
          {"alpha", f.alpha}, {"alpha_err", f.alpha_err}, {"phi0", f.phi0}, {"phi0_err", f.phi0_err},
          {"e", f.e},       {"nu", f.nu},           {"nu_err", f.nu_err}};
}

}  // namespace fl::granular::cli
