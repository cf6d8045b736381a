#include "procedure_s.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "analysis.hpp"
#include "common/step_driver.hpp"

namespace fl::granular {

namespace {

TauRecord record(const Engine& e, const std::vector<Engine::ContactRecord>& cs, double tau, double gamma0,
                 double gamma_at_tau, long steps, double max_strain, bool equilibrium) {
  const PackingStats ps = analyze(e, cs);
  const Fabric fb = fabric(cs);
  const Mat3& st = e.stress();
  return {tau, ps.phi, e.cell().gamma() - gamma0, ps.z, ps.z_backbone, ps.rattler_fraction, fb.F(0, 1),
          st(0, 0), st(1, 1), st(2, 2), st(0, 1), steps, e.time(), e.cell().gamma() - gamma_at_tau,
          max_strain, equilibrium};
}

}  // namespace

void check_static_options(const StaticOptions& o) {
  auto pos = [](double v, const char* name) {
    if (!(v > 0) || !std::isfinite(v)) throw std::invalid_argument(std::string(name) + " must be > 0");
  };
  pos(o.tau_step, "--tau-step");
  if (o.tau_step > 0.5) throw std::invalid_argument("--tau-step must be <= 0.5 (in units of P)");
  pos(o.tau_limit, "--tau-limit");
  pos(o.relax_time, "--relax-time");
  pos(o.max_rate, "--max-rate");
  pos(o.fail_strain, "--fail-strain");
  pos(o.creep_rate, "--creep-rate");
  pos(o.creep_stress, "--creep-stress");
  pos(o.cell_mass, "--cell-mass");
  if (!(o.cell_damping >= 0) || !std::isfinite(o.cell_damping)) throw std::invalid_argument("--cell-damping must be >= 0");
  pos(o.tol.force, "--force-tol");
  pos(o.tol.stress, "--stress-tol");
  pos(o.tol.kinetic, "--kinetic-tol");
  if (o.check_interval < 1) throw std::invalid_argument("--check-interval must be >= 1");
  if (o.step_budget < o.check_interval) throw std::invalid_argument("--budget must be >= --check-interval");
  if (o.force_bins < 0) throw std::invalid_argument("--force-distribution must be >= 0");
}


StaticResult procedure_s(Engine& e, const StaticOptions& o, unsigned long long seed,
                         const std::function<void(const StaticProgress&)>& progress) {
  check_static_options(o);
  const auto t0 = std::chrono::steady_clock::now();
  CellControl c = e.control();
  for (int a = 0; a < 3; ++a) { c.stress_axis[a] = true; c.target_axis[a] = 1.0; c.rate_axis[a] = 0; }
  c.stress_shear = true;  // the shear law drives sigma_12 -> -tau
  c.shear_law = o.shear_law;
  c.creep_rate = o.creep_rate;
  c.creep_stress = o.creep_stress;
  c.tau = 0;
  c.relax_time = o.relax_time;
  c.max_rate = o.max_rate;
  c.law = o.cell_law;
  c.mass = o.cell_mass;
  c.damping = o.cell_damping;
  e.set_control(c);
  const long step0 = e.steps();
  const double gamma0 = e.cell().gamma();
  const double phi_iso = e.solid_fraction();

  StaticResult res;
  res.N = e.size();
  res.contact = e.contact();
  res.seed = seed;
  res.options = o;
  res.phi_iso = phi_iso;
  if (o.bond_order) { res.has_bond_order = true; res.bond_tau0 = bond_order(e); }
  EquilibriumState last_eq{};
  // tau_k = k delta tau, k = 0, 1, ...: k = 0 relaxes the residual sigma_12 of the isotropic state
  for (long k = 0;; ++k) {
    const double tau = k * o.tau_step;
    if (tau > o.tau_limit * (1 + 1e-12)) break;
    c.tau = tau;
    e.set_control(c);
    const long s0 = e.steps();
    const double g0 = e.cell().gamma();
    double max_strain = 0;
    bool flowed = false;  // the fail strain was exceeded
    StepRules rules;
    rules.origin = s0;
    rules.max_steps = o.step_budget;
    rules.until_every = o.check_interval;
    rules.until = [&] {
      max_strain = std::max(max_strain, std::abs(e.cell().gamma() - g0));
      if (max_strain > o.fail_strain) return flowed = true;
      last_eq = equilibrium(e, o.tol);
      return last_eq.reached;
    };
    auto report = [&](bool equilibrated, long at_tau, double z) {
      const Mat3& st = e.stress();
      progress({e.size(), seed, tau, equilibrated, at_tau, o.step_budget, e.cell().gamma() - gamma0, e.shear_rate(),
                e.solid_fraction(), z, {st(0, 0) - 1, st(1, 1) - 1, st(2, 2) - 1}, st(0, 1), last_eq.max_force,
                last_eq.kinetic_per_grain});
    };
    if (progress) rules.progress = [&] { report(false, e.steps() - s0, NAN); };
    const DriveResult dr = drive(e, rules);
    if (dr.reason == StopReason::Failure)
      throw std::runtime_error("procedure S: " + dr.message + " at tau/P = " + std::to_string(tau));
    const bool reached = dr.reason == StopReason::Predicate && !flowed;
    const auto cs = e.contacts();
    if (!reached) {
      res.failed = true;
      res.failed_tau = tau;
      res.strain_in_failed_tau = e.cell().gamma() - g0;
      res.failure = flowed ? "strain" : "budget";
      res.failed_record = record(e, cs, tau, gamma0, g0, e.steps() - s0, max_strain, false);
      break;
    }
    res.records.push_back(record(e, cs, tau, gamma0, g0, e.steps() - s0, max_strain, true));
    res.at_max = snapshot(e, seed);
    if (o.force_bins > 0) res.pf_at_tau_max = force_distribution(cs, o.force_bins);
    if (o.bond_order) res.bond_tau_max = bond_order(e);
    if (progress) report(true, res.records.back().steps, res.records.back().z);
  }
  if (res.records.empty())
    throw std::runtime_error(res.failure == "strain"
                                 ? "the configuration flowed at tau = 0 (shear strain above --fail-strain " +
                                       std::to_string(o.fail_strain) + "; is it a procedure-O state?)"
                                 : "the configuration did not reach equilibrium at tau = 0 within the step budget "
                                   "(is it a procedure-O state? raise --budget)");
  res.mu_stat = res.records.back().tau;
  res.dt = e.options().dt;
  res.steps = e.steps() - step0;
  res.threads = e.options().threads;
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

double mu_stat_at_fail_strain(const StaticResult& r, double fail_strain) {
  if (!(fail_strain > 0) || fail_strain > r.options.fail_strain) return NAN;
  for (std::size_t k = 0; k < r.records.size(); ++k)
    if (r.records[k].max_strain > fail_strain) return k == 0 ? NAN : r.records[k - 1].tau;
  return r.failed ? r.mu_stat : NAN;
}

std::vector<Column> static_table_columns() {
  return {{"sample", "seed"}, {"N", "1"}, {"tau", "P"}, {"equilibrium", "1"}, {"phi", "1"}, {"gamma", "1"},
          {"strain_at_tau", "1"}, {"max_strain_at_tau", "1"}, {"z", "1"}, {"z_backbone", "1"},
          {"rattler_fraction", "1"}, {"F12", "1"}, {"sigma11", "P"}, {"sigma22", "P"}, {"sigma33", "P"},
          {"sigma12", "P"}, {"steps", "1"}, {"t", "sqrt(m/(aP))"}};
}

std::vector<double> static_table_row(unsigned long long seed, std::size_t N, const TauRecord& r) {
  return {double(seed), double(N), r.tau, r.equilibrium ? 1.0 : 0.0, r.phi, r.gamma, r.strain, r.max_strain, r.z,
          r.z_backbone, r.rattlers, r.F12, r.sigma11, r.sigma22, r.sigma33, r.sigma12, double(r.steps), r.t};
}

}  // namespace fl::granular
