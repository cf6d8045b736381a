#include "granular/protocols/procedure_s.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "granular/observe/analysis.hpp"
#include "common/io.hpp"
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

// The options a resumed staircase must share with the run that wrote the checkpoint, as text.
std::vector<std::pair<std::string, std::string>> fingerprint(const StaticOptions& o, double dt) {
  return {{"--method", to_string(o.method)},          {"--tau-step", hex_float(o.tau_step)},
          {"--budget", std::to_string(o.step_budget)},
          {"--fail-strain", hex_float(o.fail_strain)},     {"--force-tol", hex_float(o.tol.force)},
          {"--stress-tol", hex_float(o.tol.stress)},       {"--kinetic-tol", hex_float(o.tol.kinetic)},
          {"--relax-time", hex_float(o.relax_time)},       {"--max-rate", hex_float(o.max_rate)},
          {"--cell-law", to_string(o.cell_law)},      {"--cell-mass", hex_float(o.cell_mass)},
          {"--cell-damping", hex_float(o.cell_damping)},   {"--shear-law", to_string(o.shear_law)},
          {"--creep-rate", hex_float(o.creep_rate)},       {"--creep-stress", hex_float(o.creep_stress)},
          {"--check-interval", std::to_string(o.check_interval)}, {"--bond-order", o.bond_order ? "1" : "0"},
          {"--dt", hex_float(dt)}};
}

// Format v1 of the .static file had no fields line: its record lines held the numbers in this order.
constexpr double TauRecord::*kRecordFieldsV1[] = {
    &TauRecord::tau,     &TauRecord::phi,     &TauRecord::gamma,   &TauRecord::z,       &TauRecord::z_backbone,
    &TauRecord::rattlers, &TauRecord::F12,    &TauRecord::sigma11, &TauRecord::sigma22, &TauRecord::sigma33,
    &TauRecord::sigma12, &TauRecord::t,       &TauRecord::strain,  &TauRecord::max_strain};
constexpr int kStaticVersion = 2;
std::string tau_field_names() {
  std::string n;
  for (const auto& f : kTauFields) {
    if (!n.empty()) n += ' ';
    n += f.name;
  }
  return n;
}

void write_static_checkpoint(const std::string& path, const Engine& e, unsigned long long seed, const StaticOptions& o,
                             const StaticCheckpoint& ck) {
  write_configuration(path, snapshot(e, seed));
  std::ostringstream t;
  t << "# frictionless static checkpoint v" << kStaticVersion << "\nconfig_steps " << e.steps() << "\n";
  t << "fields steps " << tau_field_names() << "\n";  // the record lines' order (kTauFields)
  for (const auto& [k, v] : fingerprint(o, e.options().dt)) t << "option " << k << " " << v << "\n";
  t << "next_k " << ck.next_k << "\nstep0 " << ck.step0 << "\ngamma0 " << hex_float(ck.gamma0) << "\nphi_iso "
    << hex_float(ck.phi_iso) << "\nwall_s " << hex_float(ck.wall_s) << "\n";
  if (ck.in_tau)
    t << "in_tau " << ck.tau_start_step << " " << hex_float(ck.tau_start_gamma) << " " << hex_float(ck.tau_max_strain)
      << "\nat_max_steps " << ck.at_max_steps << "\n";
  if (ck.has_bond_order)
    t << "bond_tau0 " << hex_float(ck.bond_tau0.mean_Q4) << " " << hex_float(ck.bond_tau0.mean_Q6) << " "
      << hex_float(ck.bond_tau0.fcc_fraction) << " " << hex_float(ck.bond_tau0.hcp_fraction) << "\n";
  for (const auto& r : ck.records) {
    t << "record " << r.steps;
    for (const auto& f : kTauFields) t << " " << hex_float(r.*f.member);
    t << "\n";
  }
  t << "end\n";
  write_file_atomic(path + ".static", t.str());
}

}  // namespace

StaticCheckpoint read_static_checkpoint(const std::string& path, const StaticOptions& o, long config_steps, double dt) {
  const std::string file = path + ".static";
  std::ifstream f(file);
  if (!f) throw std::runtime_error("cannot read '" + file + "' (the static checkpoint's records)");
  auto bad = [&](const std::string& what) { return std::runtime_error(file + ": " + what); };
  auto num = [&](const std::string& tok) {
    char* end = nullptr;
    const double v = std::strtod(tok.c_str(), &end);
    if (tok.empty() || *end != '\0' || !std::isfinite(v)) throw bad("not a finite number: '" + tok + "'");
    return v;
  };
  auto whole = [&](const std::string& tok) {
    std::size_t n = 0;
    long v = 0;
    try { v = std::stol(tok, &n); } catch (const std::exception&) { n = 0; }
    if (n == 0 || n != tok.size() || v < 0) throw bad("not a whole number >= 0: '" + tok + "'");
    return v;
  };
  std::string line;
  std::getline(f, line);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const std::string tag = "# frictionless static checkpoint v";
  if (line.rfind(tag, 0) != 0) throw bad("bad header (not a static checkpoint)");
  const int version = std::atoi(line.c_str() + tag.size());
  if (version < 1 || version > kStaticVersion)
    throw bad("static checkpoint format v" + std::to_string(version) + "; this build reads v1 to v" +
              std::to_string(kStaticVersion));
  StaticCheckpoint ck;
  const auto want = fingerprint(o, dt);
  std::size_t options_seen = 0;
  bool ended = false, have_next = false, have_steps = false;
  long at_max_steps = -1;
  while (std::getline(f, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream is(line);
    std::vector<std::string> t;
    for (std::string w; is >> w;) t.push_back(w);
    if (t.empty()) continue;
    const std::string& k = t[0];
    auto need = [&](std::size_t n) { if (t.size() != n + 1) throw bad("'" + k + "' needs " + std::to_string(n) + " value(s)"); };
    if (k == "end") { ended = true; break; }
    if (k == "config_steps") {
      need(1);
      if (whole(t[1]) != config_steps)
        throw bad("written for a configuration at step " + t[1] + ", but '" + path + "' is at step " +
                  std::to_string(config_steps) + " (an interrupted write? restart from the pack)");
      have_steps = true;
    } else if (k == "option") {
      need(2);
      bool known = false;
      for (const auto& [name, v] : want)
        if (name == t[1]) {
          known = true;
          if (v != t[2]) {
            auto shown = [](const std::string& x) {  // hex floats as decimals
              char* end = nullptr;
              const double d = std::strtod(x.c_str(), &end);
              if (x.rfind("0x", 0) != 0 && x.rfind("-0x", 0) != 0) return x;
              char b[40];
              std::snprintf(b, sizeof b, "%.17g", d);
              return std::string(b);
            };
            throw std::invalid_argument(name + " differs from the checkpoint's (" + shown(t[2]) + " there, " + shown(v) +
                                        " here)");
          }
        }
      if (!known) throw bad("unknown option '" + t[1] + "'");
      ++options_seen;
    } else if (k == "next_k") { need(1); ck.next_k = whole(t[1]); have_next = true; }
    else if (k == "step0") { need(1); ck.step0 = whole(t[1]); }
    else if (k == "in_tau") {
      need(3);
      ck.in_tau = true;
      ck.tau_start_step = whole(t[1]);
      ck.tau_start_gamma = num(t[2]);
      ck.tau_max_strain = num(t[3]);
    } else if (k == "at_max_steps") { need(1); at_max_steps = whole(t[1]); }
    else if (k == "gamma0") { need(1); ck.gamma0 = num(t[1]); }
    else if (k == "phi_iso") { need(1); ck.phi_iso = num(t[1]); }
    else if (k == "wall_s") { need(1); ck.wall_s = num(t[1]); }
    else if (k == "bond_tau0") {
      need(4);
      ck.has_bond_order = true;
      ck.bond_tau0.mean_Q4 = num(t[1]); ck.bond_tau0.mean_Q6 = num(t[2]);
      ck.bond_tau0.fcc_fraction = num(t[3]); ck.bond_tau0.hcp_fraction = num(t[4]);
    } else if (k == "fields") {
      if (line.substr(line.find("fields") + 7) != "steps " + tau_field_names())
        throw bad("its fields '" + line.substr(line.find("fields") + 7) + "' are not format v" + std::to_string(version) +
                  "'s 'steps " + tau_field_names() + "'");
    } else if (k == "record") {
      need(1 + std::size(kTauFields));
      TauRecord r{};
      r.steps = whole(t[1]);
      for (std::size_t i = 0; i < std::size(kTauFields); ++i)
        r.*(version == 1 ? kRecordFieldsV1[i] : kTauFields[i].member) = num(t[2 + i]);
      r.equilibrium = true;
      ck.records.push_back(r);
    } else throw bad("unknown key '" + k + "'");
  }
  if (!ended) throw bad("truncated (no 'end' line)");
  if (!have_steps || !have_next) throw bad("missing config_steps or next_k");
  if (options_seen != want.size()) throw bad("missing options (" + std::to_string(options_seen) + " of " + std::to_string(want.size()) + ")");
  if (ck.records.empty() || ck.next_k != static_cast<long>(ck.records.size()))
    throw bad("next_k does not follow the records");
  if (ck.step0 > config_steps) throw bad("step0 lies after the configuration's step count");
  if (ck.in_tau) {
    if (ck.tau_start_step < ck.step0 || ck.tau_start_step > config_steps) throw bad("in_tau: its start lies outside the run");
    if (at_max_steps < 0) throw bad("in_tau without at_max_steps");
    ck.at_max_steps = at_max_steps;
    ck.at_max = read_configuration(path + ".at_max");
    if (ck.at_max.steps != at_max_steps)
      throw bad("'" + path + ".at_max' is at step " + std::to_string(ck.at_max.steps) + ", the checkpoint names step " +
                std::to_string(at_max_steps) + " (an interrupted write? restart from the pack)");
  }
  return ck;
}

StaticMethod parse_static_method(const std::string& s) {
  if (s == "dynamics") return StaticMethod::Dynamics;
  if (s == "fire") return StaticMethod::Fire;
  throw std::invalid_argument("--method must be 'dynamics' or 'fire', got '" + s + "'");
}
const char* to_string(StaticMethod m) { return m == StaticMethod::Fire ? "fire" : "dynamics"; }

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
  if (o.checkpoint_steps < 0 || o.checkpoint_steps % o.check_interval != 0)
    throw std::invalid_argument("--checkpoint-steps must be >= 0 and a multiple of --check-interval (" +
                                std::to_string(o.check_interval) + ")");
  if (o.step_budget < o.check_interval) throw std::invalid_argument("--budget must be >= --check-interval");
  if (o.force_bins < 0) throw std::invalid_argument("--force-distribution must be >= 0");
}


StaticResult procedure_s(Engine& e, const StaticOptions& o, unsigned long long seed,
                         const std::function<void(const StaticProgress&)>& progress, const StaticCheckpoint* resume) {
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
  const bool fire = o.method == StaticMethod::Fire;
  if (fire) {  // the enthalpy's own gradient on every cell dof: inertial, undamped (FIRE dissipates)
    c.law = CellLaw::Inertial;
    c.damping = 0;
    c.shear_law = ShearLaw::Cell;
  }
  if (resume) c.tau = resume->in_tau ? resume->next_k * o.tau_step : resume->records.back().tau;  // the checkpoint state's control
  e.set_control(c);
  const long step0 = resume ? resume->step0 : e.steps();
  const double gamma0 = resume ? resume->gamma0 : e.cell().gamma();
  const double phi_iso = resume ? resume->phi_iso : e.solid_fraction();

  StaticResult res;
  res.N = e.size();
  res.contact = e.contact();
  res.seed = seed;
  res.options = o;
  res.phi_iso = phi_iso;
  if (o.bond_order) {
    res.has_bond_order = true;
    res.bond_tau0 = resume ? resume->bond_tau0 : bond_order(e);
  }
  if (resume) {
    res.records = resume->records;
    res.at_max = resume->in_tau ? resume->at_max : snapshot(e, seed);
  }
  StaticCheckpoint ck;
  if (!o.checkpoint.empty()) {
    ck.step0 = step0; ck.gamma0 = gamma0; ck.phi_iso = phi_iso;
    ck.has_bond_order = o.bond_order; ck.bond_tau0 = res.bond_tau0;
  }
  const double wall_before = resume ? resume->wall_s : 0.0;
  EquilibriumState last_eq{};
  // tau_k = k delta tau, k = 0, 1, ...: k = 0 relaxes the residual sigma_12 of the isotropic state
  for (long k = resume ? resume->next_k : 0;; ++k) {
    const double tau = k * o.tau_step;
    if (tau > o.tau_limit * (1 + 1e-12)) break;
    // a tau resumed from a checkpoint inside it continues from where it was, with its own origin
    const bool inside = resume && resume->in_tau && k == resume->next_k;
    c.tau = tau;
    if (!inside) e.set_control(c);  // (a resumed state already has it, with its cell rates)
    const long s0 = inside ? resume->tau_start_step : e.steps();
    const double g0 = inside ? resume->tau_start_gamma : e.cell().gamma();
    double max_strain = inside ? resume->tau_max_strain : 0;
    bool flowed = false;  // the fail strain was exceeded
    bool at_max_saved = false;  // path.at_max holds the last equilibrium (written once per tau)
    auto checkpoint_inside = [&] {
      if (!at_max_saved) { write_configuration(o.checkpoint + ".at_max", res.at_max); at_max_saved = true; }
      ck.next_k = k;
      ck.records = res.records;
      ck.in_tau = true;
      ck.tau_start_step = s0;
      ck.tau_start_gamma = g0;
      ck.tau_max_strain = max_strain;
      ck.at_max_steps = res.at_max.steps;
      ck.wall_s = wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      write_static_checkpoint(o.checkpoint, e, seed, o, ck);
      ck.in_tau = false;
    };
    const bool inside_checkpoints = !o.checkpoint.empty() && !fire && !res.records.empty();
    StepRules rules;
    rules.origin = s0;
    rules.max_steps = o.step_budget - (e.steps() - s0);  // the budget counts the tau's steps before a resume too
    rules.until_every = o.check_interval;
    rules.until = [&] {
      max_strain = std::max(max_strain, std::abs(e.cell().gamma() - g0));
      if (max_strain > o.fail_strain) return flowed = true;
      last_eq = equilibrium(e, o.tol);
      if (last_eq.reached) return true;
      // after the test, so that a resumed run finds max_strain as the uninterrupted one had it here
      if (inside_checkpoints && o.checkpoint_steps > 0 && (e.steps() - s0) % o.checkpoint_steps == 0) checkpoint_inside();
      return false;
    };
    auto report = [&](bool equilibrated, long at_tau, double z) {
      const Mat3& st = e.stress();
      progress({e.size(), seed, tau, equilibrated, at_tau, o.step_budget, e.cell().gamma() - gamma0, e.shear_rate(),
                e.solid_fraction(), z, {st(0, 0) - 1, st(1, 1) - 1, st(2, 2) - 1}, st(0, 1), last_eq.max_force,
                last_eq.kinetic_per_grain});
    };
    if (progress) rules.progress = [&] { report(false, e.steps() - s0, NAN); };
    Fire minimiser;
    StepObserver fire_step{1, false, [&](long) { minimiser(e); }};
    const DriveResult dr = fire ? drive(e, rules, std::span<StepObserver>(&fire_step, 1)) : drive(e, rules);
    if (dr.reason == StopReason::Failure)
      throw std::runtime_error("procedure S: " + dr.message + " at tau/P = " + std::to_string(tau));
    if (dr.reason == StopReason::Interrupted) {
      // dynamics: the state at this step is saved (the drive stops between steps, after any test);
      // FIRE: the last equilibrated tau is in the checkpoint (written after each) and this one restarts
      if (inside_checkpoints) checkpoint_inside();
      char b[160];
      std::snprintf(b, sizeof b, "procedure S stopped at tau/P = %.4g after %zu equilibrated tau step(s); ", tau, res.records.size());
      throw Interrupted(interrupt_signal(), b + (o.checkpoint.empty() || res.records.empty()
                                                     ? std::string("no checkpoint was written: start it again")
                                                     : std::string(inside_checkpoints ? "its state at this step is saved: " : "") +
                                                           "resume with --resume " + o.checkpoint + " and the same options, without --from"));
    }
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
    if (!o.checkpoint.empty()) {
      ck.next_k = k + 1;
      ck.records = res.records;
      ck.wall_s = wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      write_static_checkpoint(o.checkpoint, e, seed, o, ck);
    }
    if (progress) report(true, res.records.back().steps, res.records.back().z);
  }
  if (res.records.empty())
    throw std::runtime_error(res.failure == "strain"
                                 ? "the configuration flowed at tau = 0 (shear strain above --fail-strain " +
                                       std::to_string(o.fail_strain) + "; is it a procedure-O state?)"
                                 : "the configuration did not reach equilibrium at tau = 0 within the step budget "
                                   "(is it a procedure-O state? raise --budget)");
  res.mu_stat = res.records.back().tau;
  // what is asked of the state at tau_max, once (it is the saved state: a resumed run has it too)
  if (o.force_bins > 0 || o.bond_order) {
    auto m = continue_engine(res.at_max, e.options().dt, 1, e.options().backend);
    if (o.force_bins > 0) res.pf_at_tau_max = force_distribution(m->contacts(), o.force_bins);
    if (o.bond_order) res.bond_tau_max = bond_order(*m);
  }
  res.dt = e.options().dt;
  res.steps = e.steps() - step0;
  res.threads = e.options().threads;
  res.wall_s = wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

double mu_stat_at_fail_strain(const StaticResult& r, double fail_strain) {
  if (!(fail_strain > 0) || fail_strain > r.options.fail_strain) return NAN;
  for (std::size_t k = 0; k < r.records.size(); ++k)
    if (r.records[k].max_strain > fail_strain) return k == 0 ? NAN : r.records[k - 1].tau;
  return r.failed ? r.mu_stat : NAN;
}

std::vector<Column> static_table_columns() {
  std::vector<Column> c{{"sample", "seed"}, {"N", "1"}, {"equilibrium", "1"}, {"steps", "1"}};
  for (const auto& f : kTauFields) c.push_back({f.name, f.unit});
  return c;
}

std::vector<double> static_table_row(unsigned long long seed, std::size_t N, const TauRecord& r) {
  std::vector<double> v{double(seed), double(N), r.equilibrium ? 1.0 : 0.0, double(r.steps)};
  for (const auto& f : kTauFields) v.push_back(r.*f.member);
  return v;
}

}  // namespace fl::granular
