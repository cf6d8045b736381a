#include "report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace fl::granular::cli {

json mat_json(const Mat3& m) {
  json a = json::array();
  for (int i = 0; i < 3; ++i) a.push_back({m(i, 0), m(i, 1), m(i, 2)});
  return a;
}

json to_json(const SizeRow& r) {
  return {{"N", r.N}, {"samples", r.samples}, {"mu_stat_mean", r.mean}, {"mu_stat_std", number_or_null(r.std)},
          {"mu_stat_sem", number_or_null(r.sem)}, {"mu_stat_resolution", r.resolution}, {"phi_at_tau_max_mean", r.phi_mean}};
}

json to_json(const Eq14Fit& f) {
  if (!f.ok) return {{"note", "the fit of Eq. 14 needs at least 2 sizes with at least 2 samples each"}};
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

namespace {
// key, key_err, key_rel_fluct, key_rel_fluct_err (and key_top1, key_top1_err): a series' steady-state statistics (Table III's columns)
void put_stats(json& j, const std::string& key, const SeriesStats& st, bool top1) {
  j[key] = number_or_null(st.mean);
  j[key + "_err"] = number_or_null(st.err);
  j[key + "_rel_fluct"] = number_or_null(st.rel_fluct);
  j[key + "_rel_fluct_err"] = number_or_null(st.rel_fluct_err);
  if (top1) {
    j[key + "_top1"] = number_or_null(st.top1);
    j[key + "_top1_err"] = number_or_null(st.top1_err);
    j[key + "_top1_excursions"] = number_or_null(st.top1_excursions);
  }
}
}  // namespace

void put_material(json& j, const HertzContact& c) {
  j["kappa"] = c.kappa;
  j["zeta"] = c.zeta;
  j["damping_convention"] = to_string(c.convention);
}

void put_cell_law(json& j, CellLaw law, double mass, double damping, double relax_time, double max_rate) {
  j["cell_law"] = to_string(law);
  if (law == CellLaw::Inertial) { j["cell_mass"] = mass; j["cell_damping"] = damping; }
  else j["relax_time"] = relax_time;
  j["max_rate"] = max_rate;
}

json to_json(const ShearResult& r) {
  const ShearOptions& o = r.options;
  json j;
  j["N"] = r.N;
  j["I"] = r.I;
  put_material(j, r.contact);
  j["seed"] = r.seed;
  j["fixed_volume"] = o.fixed_volume;
  j["strain_total"] = r.strain_total;
  j["strain_transient"] = r.strain_transient;
  j["samples_steady"] = r.samples_steady;
  put_stats(j, "mu", r.mu, true);
  put_stats(j, "phi", r.phi, true);
  j["z"] = number_or_null(r.z.mean);
  j["z_err"] = number_or_null(r.z.err);
  j["blocking_plateau"] = r.blocking_plateau;
  j["delta_e_norm"] = number_or_null(r.delta_e_norm.mean);
  j["delta_e_norm_err"] = number_or_null(r.delta_e_norm.err);
  j["sigma22"] = number_or_null(r.sigma22.mean);
  put_cell_law(j, o.cell_law, o.cell_mass, o.cell_damping, o.relax_time, o.max_rate);
  j["sigma22_mean"] = number_or_null(r.sigma22.mean);
  j["sigma22_mean_err"] = number_or_null(r.sigma22.err);  // (the historical key names: not put_stats')
  j["sigma22_rel_fluct"] = number_or_null(r.sigma22.rel_fluct);
  j["sigma22_rel_fluct_err"] = number_or_null(r.sigma22.rel_fluct_err);
  j["sigma12_abs_mean"] = number_or_null(r.sigma12_abs.mean);
  j["sigma12_abs_rel_fluct"] = number_or_null(r.sigma12_abs.rel_fluct);
  j["sigma12_abs_rel_fluct_err"] = number_or_null(r.sigma12_abs.rel_fluct_err);
  j["control_tol"] = o.control_tol;
  j["control_ok"] = r.control_ok;
  j["sigma11_rel"] = r.sigma11_rel;
  j["sigma33_rel"] = r.sigma33_rel;
  j["F12"] = r.F12;
  j["F11_F22"] = r.F11_F22;
  j["F33"] = r.F33;
  j["F13"] = r.F13;
  j["F23"] = r.F23;
  j["rattler_fraction"] = r.rattler_fraction;
  j["rattler_fraction_recursive"] = r.rattler_fraction_recursive;
  if (!r.velocity_profile.empty()) j["velocity_profile_v1"] = r.velocity_profile;
  if (!r.pf.empty()) {
    j["pf_bin_width"] = 6.0 / o.force_bins;
    j["pf"] = r.pf;
  }
  if (r.has_bond_order) j.update(bond_order_summary(r.bond));
  j["dt"] = r.dt;
  j["skin"] = r.skin;
  j["steps_per_sample"] = r.steps_per_sample;
  j["sample_strain"] = double(r.steps_per_sample) * r.dt * r.I;  // as applied
  j["steps"] = r.steps;
  j["threads"] = r.threads;
  j["wall_s"] = r.wall_s;
  j["wall_s_whole_run"] = r.wall_s_whole_run;
  return j;
}

void write_shear_series(const std::string& path, const ShearResult& r) {
  std::vector<Column> cols;
  for (const auto& f : kSampleFields) cols.push_back({f.name, f.unit});
  cols.push_back({"mu", "1"});  // |sigma12| / sigma22, the one derived column
  CsvWriter w(path, cols);
  for (const auto& q : r.samples) {
    std::vector<double> row;
    for (const auto& f : kSampleFields) row.push_back(q.*f.member);
    row.push_back(std::abs(q.s12) / q.s22);
    w.row(row);
  }
  w.close();
}

void write_profile_series(const std::string& path, const ShearResult& r) {
  // instantaneous profiles (Figs. 3-4): slice k spans x2 in [k, k+1) L2 / K
  std::vector<Column> cols{{"strain", "1"}, {"L2", "a"}};
  for (int k = 0; k < r.options.profile_slices; ++k) cols.push_back({"v1_" + std::to_string(k), "sqrt(aP/m)"});
  CsvWriter w(path, cols);
  for (const auto& p : r.profiles) {
    std::vector<double> row{p.strain, p.L2};
    row.insert(row.end(), p.v1.begin(), p.v1.end());
    w.row(row);
  }
  w.close();
}

std::string progress_line(const ShearProgress& p) {
  char b[200];
  std::snprintf(b, sizeof b, "[shear] strain %.4g / %.4g  mu = %.4f  phi = %.5f  z = %.3f  ETA %.0f s", p.strain,
                p.strain_total, p.mu, p.phi, p.z, p.eta_s);
  return b;
}

json to_json(const StaticResult& r) {
  const StaticOptions& o = r.options;
  const TauRecord& m = r.records.back();
  json j;
  j["N"] = r.N;
  put_material(j, r.contact);
  j["seed"] = r.seed;
  j["mu_stat"] = r.mu_stat;
  j["tau_step"] = o.tau_step;
  j["tau_steps"] = r.tau_steps();
  j["failed"] = r.failed;
  j["failed_tau"] = number_or_null(r.failed_tau);
  j["strain_in_failed_tau"] = number_or_null(r.strain_in_failed_tau);
  if (r.failed) {
    j["failure"] = r.failure;
    j["steps_in_failed_tau"] = r.failed_record.steps;
  }
  j["fail_strain"] = o.fail_strain;
  // what smaller fail strains would have given (the same run: exact)
  json cal = json::array();
  for (double f : {0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0})
    if (f < o.fail_strain) cal.push_back({{"fail_strain", f}, {"mu_stat", number_or_null(mu_stat_at_fail_strain(r, f))}});
  cal.push_back({{"fail_strain", o.fail_strain}, {"mu_stat", number_or_null(mu_stat_at_fail_strain(r, o.fail_strain))}});
  j["mu_stat_by_fail_strain"] = cal;
  double max_strain_eq = 0;
  for (const auto& q : r.records) max_strain_eq = std::max(max_strain_eq, q.max_strain);
  j["largest_strain_at_an_equilibrated_tau"] = max_strain_eq;
  j["phi_iso"] = r.phi_iso;
  j["phi_at_tau0"] = r.records.front().phi;
  j["phi_at_tau_max"] = m.phi;
  j["gamma_at_tau_max"] = m.gamma;
  j["z_at_tau_max"] = m.z;
  j["z_backbone_at_tau_max"] = m.z_backbone;
  j["rattler_fraction_at_tau_max"] = m.rattlers;
  j["F12_at_tau_max"] = m.F12;
  j["sigma_at_tau_max"] = {m.sigma11, m.sigma22, m.sigma33, m.sigma12};
  if (!r.pf_at_tau_max.empty()) {
    j["pf_bin_width"] = 6.0 / o.force_bins;
    j["pf_at_tau_max"] = r.pf_at_tau_max;
  }
  if (r.has_bond_order) {
    j["bond_order_tau0"] = bond_order_summary(r.bond_tau0);
    j["bond_order_tau_max"] = bond_order_summary(r.bond_tau_max);
    j["ordered"] = r.ordered();
  }
  j["method"] = to_string(o.method);
  if (o.method == StaticMethod::Fire) {
    put_cell_law(j, CellLaw::Inertial, o.cell_mass, 0.0, o.relax_time, o.max_rate);
    j["shear_law"] = to_string(ShearLaw::Cell);
  } else {
    put_cell_law(j, o.cell_law, o.cell_mass, o.cell_damping, o.relax_time, o.max_rate);
    j["shear_law"] = to_string(o.shear_law);
    if (o.shear_law == ShearLaw::Creep) { j["creep_rate"] = o.creep_rate; j["creep_stress"] = o.creep_stress; }
  }
  j["dt"] = r.dt;
  j["step_budget"] = o.step_budget;
  j["steps"] = r.steps;
  j["threads"] = r.threads;
  j["wall_s"] = r.wall_s;
  return j;
}

std::string progress_line(const StaticProgress& p) {
  char b[360];
  if (p.equilibrated)
    std::snprintf(b, sizeof b,
                  "[static N = %zu, seed %llu] tau/P = %.4f in equilibrium after %ld steps: gamma = %.4f  phi = %.5f  z = %.3f",
                  p.N, p.seed, p.tau, p.steps_at_tau, p.gamma, p.phi, p.z);
  else
    std::snprintf(b, sizeof b,
                  "[static N = %zu, seed %llu] tau/P = %.4f  step %ld / %ld  gamma = %.5f  gdot = %.1e  phi = %.5f  "
                  "sigma_aa - P = %+.1e %+.1e %+.1e  sigma12 = %+.4f  max|F| = %.1e  KE/N = %.1e",
                  p.N, p.seed, p.tau, p.steps_at_tau, p.budget, p.gamma, p.gdot, p.phi, p.sigma_err[0], p.sigma_err[1],
                  p.sigma_err[2], p.sigma12, p.max_force, p.kinetic_per_grain);
  return b;
}

}  // namespace fl::granular::cli
