// granular: the 3D frictionless bead-pack engine (Peyneau & Roux 2008, Sec. II).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <atomic>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "analysis.hpp"
#include "common/io.hpp"
#include "common/statistics.hpp"
#include "configuration.hpp"
#include "procedure_d.hpp"
#include "procedure_o.hpp"
#include "procedure_s.hpp"
#include "scene.hpp"

using namespace fl;
using namespace fl::granular;

namespace {

json mat_json(const Mat3& m) {
  json a = json::array();
  for (int i = 0; i < 3; ++i) a.push_back({m(i, 0), m(i, 1), m(i, 2)});
  return a;
}

HertzContact material_from(const Scene& s) {
  HertzContact c;
  c.kappa = s.kappa;
  c.convention = parse_convention(s.damping_convention);
  c.clamp = s.clamp;
  c.zeta = s.restitution > 0 ? zeta_for_restitution(s.restitution, c.convention, s.kappa) : s.zeta;
  return c;
}

void add_scene_flags(CLI::App* app, Scene& s) {
  static std::vector<SceneKey> keys;  // pointers into s stay valid for the program's life
  keys = scene_keys(s);
  for (auto& k : keys) {
    if (k.name == "procedure") continue;
    std::string flag = "--" + k.name;
    for (auto& ch : flag) if (ch == '_') ch = '-';
    std::visit([&](auto* p) {
      using T = std::remove_pointer_t<decltype(p)>;
      if constexpr (std::is_same_v<T, bool>) app->add_flag(flag, *p, "[" + k.section + "] " + k.help);
      else app->add_option(flag, *p, "[" + k.section + "] " + k.help)->capture_default_str();
    }, k.ptr);
  }
}

int do_prepare(Scene& s, bool json_out) {
  validate_scene(s);
  PrepareOptions o;
  o.N = static_cast<std::size_t>(s.N);
  o.seed = static_cast<unsigned long long>(s.seed);
  o.phi0 = s.phi0;
  o.contact = material_from(s);
  o.dt = s.dt;
  o.skin = s.skin;
  o.threads = static_cast<int>(s.threads);
  o.relax_time = s.relax_time;
  o.max_rate = s.max_rate;
  o.tol = {s.force_tol, s.stress_tol, s.kinetic_tol};
  o.max_steps = s.max_steps;
  o.check_interval = static_cast<int>(s.check_interval);
  std::unique_ptr<CsvWriter> series;
  if (!s.series.empty()) {
    std::vector<Column> cols{{"step", "1"}, {"t", "sqrt(m/(aP))"}, {"phi", "1"}, {"sigma11", "P"}, {"sigma22", "P"},
                             {"sigma33", "P"}, {"kinetic_per_grain", "P a^3"}, {"max_force", "P a^2"}};
    if (s.series_contacts) { cols.push_back({"z", "1"}); cols.push_back({"rattler_fraction", "1"}); }
    series = std::make_unique<CsvWriter>(s.series, cols);
  }
  auto progress = [&](const Engine& e, const EquilibriumState& eq) {
    std::fprintf(stderr, "[prepare] step %ld  t = %.1f  phi = %.4f  max|F| = %.2e  max|sigma_aa/P - 1| = %.2e  KE/N = %.2e\n",
                 e.steps(), e.time(), e.solid_fraction(), eq.max_force, eq.max_stress_error, eq.kinetic_per_grain);
  };
  auto sample = [&](const Engine& e) {
    const Mat3& st = e.stress();
    std::vector<double> row{double(e.steps()), e.time(), e.solid_fraction(), st(0, 0), st(1, 1), st(2, 2),
                            e.kinetic_energy() / e.size(), e.max_force_residual()};
    if (s.series_contacts) { PackingStats ps = analyze(e); row.push_back(ps.z); row.push_back(ps.rattler_fraction); }
    series->row(row);
  };
  PrepareResult r = series ? procedure_o(o, progress, sample, s.series_interval) : procedure_o(o, progress);
  if (series) series->close();
  Engine& e = *r.engine;
  PackingStats st = analyze(e);
  json j;
  j["N"] = s.N;
  j["kappa"] = o.contact.kappa;
  j["zeta"] = o.contact.zeta;
  j["damping_convention"] = to_string(o.contact.convention);
  j["seed"] = s.seed;
  if (s.young > 0) {
    j["young_Pa"] = s.young; j["poisson"] = s.poisson; j["pressure_Pa"] = s.pressure;
  }
  if (s.pressure > 0 && s.diameter > 0 && s.density > 0) {
    const double m = s.density * M_PI * std::pow(s.diameter, 3) / 6.0;
    j["time_unit_s"] = std::sqrt(m / (s.diameter * s.pressure));  // sqrt(m/(aP))
  }
  j["equilibrium"] = r.eq.reached;
  j["phi"] = st.phi;
  j["z"] = st.z;
  j["z_backbone"] = st.z_backbone;
  j["rattler_fraction"] = st.rattler_fraction;
  j["sigma"] = mat_json(st.sigma);
  j["max_stress_error"] = r.eq.max_stress_error;
  j["max_force_residual"] = st.max_force_residual;
  j["kinetic_energy_per_grain"] = st.kinetic_energy_per_grain;
  j["mean_contact_force"] = st.mean_force;
  j["L"] = {e.cell().L1, e.cell().L2, e.cell().L3};
  j["dt"] = e.options().dt;
  j["steps"] = e.steps();
  j["neighbor_builds"] = e.neighbor_builds();
  j["threads"] = s.threads;
  j["wall_s"] = r.wall_s;
  Configuration cfg = snapshot(e, static_cast<unsigned long long>(s.seed));
  if (!s.out.empty()) write_configuration(s.out, cfg);
  if (!s.lammps.empty()) write_lammps_data(s.lammps, cfg);
  if (!s.xyz.empty()) append_xyz_frame(s.xyz, e, true);
  if (!s.summary.empty()) write_file_atomic(s.summary, json_text(j));
  if (json_out) std::cout << json_text(j);
  else {
    std::printf("procedure O: N = %ld, kappa = %g, zeta = %g (%s), seed = %ld\n", s.N, o.contact.kappa, o.contact.zeta,
                to_string(o.contact.convention), s.seed);
    std::printf("  %s after %ld steps (dt = %.3g), %.1f s\n", r.eq.reached ? "equilibrium reached" : "NOT in equilibrium",
                e.steps(), e.options().dt, r.wall_s);
    std::printf("  phi = %.5f, z = %.4f, z_backbone = %.4f (isostatic: 6), rattlers = %.2f %%\n", st.phi, st.z,
                st.z_backbone, 100 * st.rattler_fraction);
    std::printf("  sigma_aa = %.6f %.6f %.6f, max|F| = %.2e P a^2, KE/N = %.2e P a^3\n", st.sigma(0, 0), st.sigma(1, 1),
                st.sigma(2, 2), st.max_force_residual, st.kinetic_energy_per_grain);
    if (!s.out.empty()) std::printf("  wrote %s\n", s.out.c_str());
  }
  if (!r.eq.reached) {
    std::fprintf(stderr, "granular: error: equilibrium not reached within %ld steps (max|F| = %.2e, stress error %.2e, KE/N = %.2e)\n",
                 s.max_steps, r.eq.max_force, r.eq.max_stress_error, r.eq.kinetic_per_grain);
    return 2;
  }
  return 0;
}

// Engine from a configuration file (ours or LAMMPS) with material from the file or the flags.
std::unique_ptr<Engine> engine_from(const std::string& path, const HertzContact* material, const CellControl& ctl,
                                    const EngineOptions& eo, bool* from_lammps, int replicate = 1) {
  Configuration c = read_any(path);
  if (from_lammps) *from_lammps = !c.has_material;
  const HertzContact m = c.has_material ? c.contact : (material ? *material : HertzContact{});
  if (!c.has_material) {
    // LAMMPS velocities are lab velocities: peculiar = v - G x with G from the control (shear rate)
    for (std::size_t i = 0; i < c.s.size(); ++i) {
      const Vec3 r = c.cell.to_real(c.s[i]);
      c.u[i].x -= ctl.shear_rate * r.y;
    }
  }
  if (replicate > 1) {
    std::vector<Vec3> s2, u2;
    const int R = replicate;
    for (int a = 0; a < R; ++a) for (int b = 0; b < R; ++b) for (int d = 0; d < R; ++d)
      for (std::size_t i = 0; i < c.s.size(); ++i) {
        s2.push_back({(c.s[i].x + a) / R, (c.s[i].y + b) / R, (c.s[i].z + d) / R});
        u2.push_back(c.u[i]);
      }
    c.s = s2; c.u = u2;
    c.cell.L1 *= R; c.cell.L2 *= R; c.cell.L3 *= R; c.cell.tilt *= R;
  }
  auto e = std::make_unique<Engine>(m, c.cell, c.s, c.u, ctl, eo);
  if (c.has_dynamics && replicate == 1) e->restore(c.time, c.steps, c.erate, c.gdot, c.stress, &c.f, &c.a);
  return e;
}

// "a,b,c" -> {a, b, c} (std::stod's errors for items that are not numbers).
std::vector<double> comma_list(const std::string& text) {
  std::vector<double> v;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) v.push_back(std::stod(item));
  return v;
}

// Runs job(i) for i in [0, n) on `jobs` threads (0: all cores); the first exception is rethrown
// with the job's label.
void parallel_jobs(std::size_t n, long jobs, const std::function<void(std::size_t)>& job,
                   const std::function<std::string(std::size_t)>& label) {
  const unsigned nt = jobs > 0 ? unsigned(jobs) : std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::string> errs(n);
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> pool;
  for (unsigned w = 0; w < std::min<std::size_t>(nt, n); ++w)
    pool.emplace_back([&] {
      for (std::size_t i; (i = next++) < n;) {
        try { job(i); } catch (const std::exception& ex) { errs[i] = ex.what(); }
      }
    });
  for (auto& th : pool) th.join();
  for (std::size_t i = 0; i < n; ++i)
    if (!errs[i].empty()) throw std::runtime_error(label(i) + ": " + errs[i]);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"granular: frictionless bead packs (Peyneau & Roux 2008). Reduced units a = m = P = 1.\n"
               "Docs: docs/granular.md"};
  app.require_subcommand(1);
  bool json_out = false, print_scene = false;
  Scene scene;

  auto* prep = app.add_subcommand("prepare", "procedure O: random gas -> isotropic compression at P -> equilibrium");
  add_scene_flags(prep, scene);
  prep->add_flag("--json", json_out, "print the JSON summary on stdout");
  prep->add_flag("--print-scene", print_scene, "print the full resolved scene (TOML) and exit");

  auto* runc = app.add_subcommand("run", "run a scene file (TOML)");
  std::string scene_file;
  runc->add_option("scene", scene_file, "scene file")->required();
  runc->add_flag("--json", json_out, "print the JSON summary on stdout");
  runc->add_flag("--print-scene", print_scene, "print the full resolved scene (TOML) and exit");

  auto* col = app.add_subcommand("collide", "two-grain head-on collision: restitution coefficient e_N and contact duration");
  double c_zeta = 0.98, c_kappa = 8.4e3, c_v0 = 1.0;
  std::string c_conv = "secant";
  col->add_option("--zeta", c_zeta, "damping coefficient")->capture_default_str();
  col->add_option("--kappa", c_kappa, "stiffness number")->capture_default_str();
  col->add_option("--damping-convention", c_conv, "tangent | secant")->capture_default_str();
  col->add_option("--v0", c_v0, "impact velocity [sqrt(aP/m)]")->capture_default_str();
  col->add_flag("--json", json_out, "print JSON");

  auto* an = app.add_subcommand("analyze", "contacts, z, rattlers, phi and stress of a configuration (ours or LAMMPS)");
  std::string a_file, a_conv = "secant";
  double a_kappa = 8.4e3, a_zeta = 0.98, a_gdot = 0;
  an->add_option("file", a_file, "configuration (.cfg) or LAMMPS data file")->required();
  an->add_option("--kappa", a_kappa, "stiffness number (LAMMPS files)")->capture_default_str();
  an->add_option("--zeta", a_zeta, "damping (LAMMPS files)")->capture_default_str();
  an->add_option("--damping-convention", a_conv, "tangent | secant (LAMMPS files)")->capture_default_str();
  an->add_option("--gdot", a_gdot, "LAMMPS files: shear rate of the streaming velocity to subtract")->capture_default_str();
  an->add_flag("--json", json_out, "print JSON");
  std::string a_contacts, a_grains;
  bool a_bond = false;
  an->add_flag("--bond-order", a_bond, "local Q4, Q6 and fcc/hcp-like fractions (Appendix); 'ordered' if they exceed 30 %");
  an->add_option("--contacts", a_contacts, "write the contact list (CSV: i, j, positions, force) to this file");
  an->add_option("--grains", a_grains, "write the grains (CSV: x1, x2, x3, contacts, rattler; Q4, Q6 with --bond-order) to this file");

  auto* be = app.add_subcommand("bench", "particle-steps per second of the shear step on a dense packing");
  std::string b_file;
  double b_I = 0.03, b_dt = 1e-3, b_kappa = 8.4e3, b_zeta = 0.98, b_skin = 0.2;
  long b_steps = 5000, b_threads = 1, b_rep = 1;
  bool b_fixed_volume = false;
  std::string b_conv = "tangent";
  be->add_option("--from", b_file, "configuration (ours or LAMMPS data)")->required();
  be->add_option("--I", b_I, "inertial number = shear rate")->capture_default_str();
  be->add_option("--dt", b_dt, "time step")->capture_default_str();
  be->add_option("--steps", b_steps, "steps to time")->capture_default_str();
  be->add_option("--threads", b_threads, "OpenMP threads")->capture_default_str();
  be->add_option("--skin", b_skin, "Verlet skin")->capture_default_str();
  be->add_option("--replicate", b_rep, "replicate the configuration R x R x R times")->capture_default_str();
  be->add_option("--kappa", b_kappa, "stiffness number (LAMMPS files)")->capture_default_str();
  be->add_option("--zeta", b_zeta, "damping (LAMMPS files)")->capture_default_str();
  be->add_option("--damping-convention", b_conv, "LAMMPS files (the peer deck's default variant A is tangent)")->capture_default_str();
  be->add_flag("--fixed-volume", b_fixed_volume, "hold L2 fixed (default: sigma_22 = P controlled, as the peer deck)");
  be->add_flag("--json", json_out, "print JSON");
  bool b_series = false;
  be->add_flag("--averages", b_series, "also time-average mu and phi every 10 steps (blocking errors); for the dt study");

  auto* sh = app.add_subcommand("shear", "procedure D: steady simple shear at constant inertial number I");
  std::string sh_from, sh_resume, sh_out;
  ShearOptions so;
  long sh_threads = 1;
  double sh_dt = 0;
  sh->add_option("--from", sh_from, "procedure-O configuration (our format)");
  sh->add_option("--resume", sh_resume, "continue from this checkpoint (its options are used)");
  sh->add_option("--I", so.I, "inertial number I = gdot sqrt(m/(aP))")->capture_default_str();
  sh->add_option("--strain", so.strain, "total shear strain")->capture_default_str();
  sh->add_flag("--fixed-volume", so.fixed_volume, "hold L2 fixed (default: sigma_22 = P)");
  sh->add_option("--sample-strain", so.sample_strain, "strain between samples (0: 1e-3, at least every 10 steps)")->capture_default_str();
  sh->add_option("--dt", sh_dt, "time step (0: default of the material)")->capture_default_str();
  sh->add_option("--threads", sh_threads, "OpenMP threads")->capture_default_str();
  sh->add_option("--relax-time", so.relax_time, "cell control relaxation time tau_c")->capture_default_str();
  sh->add_option("--max-rate", so.max_rate, "largest cell strain rate")->capture_default_str();
  sh->add_option("--profiles", so.profile_slices, "velocity profile v1(x2) with this many slices (0: none)")->capture_default_str();
  sh->add_option("--profile-series", so.profile_series, "with --profiles: write every sample's profile (CSV)");
  sh->add_option("--force-distribution", so.force_bins, "p(f) histogram with this many bins on [0, 6] (0: none)")->capture_default_str();
  sh->add_option("--series", so.series, "write the time series (CSV)");
  sh->add_flag("--bond-order", so.bond_order, "Q4, Q6 and fcc/hcp-like fractions of the final state (flags 'ordered')");
  sh->add_option("--checkpoint", so.checkpoint, "checkpoint file (configuration + samples)");
  sh->add_option("--checkpoint-every", so.checkpoint_strain, "strain between checkpoints")->capture_default_str();
  sh->add_option("--out", sh_out, "write the final configuration");
  sh->add_flag("--json", json_out, "print the JSON summary on stdout");

  auto* sw = app.add_subcommand("sweep", "procedure D over a list of I (parallel runs) with the fits of Eqs. 8 and 11");
  std::string sw_from, sw_list, sw_out, sw_strain = "5", sw_series;
  long sw_jobs = 0;
  bool sw_fixed = false;
  ShearOptions swo;
  sw->add_option("--from", sw_from, "procedure-O configuration")->required();
  sw->add_option("--I", sw_list, "comma-separated inertial numbers")->required();
  sw->add_option("--strain", sw_strain, "total strain of each run: one value, or one per I (comma-separated)")
      ->capture_default_str();
  sw->add_option("--profiles", swo.profile_slices, "velocity profiles with this many slices (0: none)")->capture_default_str();
  sw->add_option("--force-distribution", swo.force_bins, "p(f) histogram with this many bins (0: none)")->capture_default_str();
  sw->add_flag("--bond-order", swo.bond_order, "Q4, Q6, fcc/hcp-like fractions of each final state");
  sw->add_option("--series-dir", sw_series, "write each run's time series to DIR/D_I<I>.csv");
  sw->add_option("--jobs", sw_jobs, "parallel runs (0: all cores)")->capture_default_str();
  sw->add_flag("--fixed-volume", sw_fixed, "hold L2 fixed");
  sw->add_option("--out", sw_out, "write the table (CSV)");
  sw->add_flag("--json", json_out, "print JSON");

  auto* st = app.add_subcommand("static", "procedure S: stepwise shear stress tau at sigma_aa = P, mu_stat = tau_max / P");
  std::vector<std::string> st_from;
  std::string st_table, st_out;
  StaticOptions sto;
  long st_threads = 1, st_jobs = 0;
  double st_dt = 0;
  st->add_option("--from", st_from, "procedure-O configuration(s) (our format); several: run in parallel, fit Eq. 13")
      ->required();
  st->add_option("--tau-step", sto.tau_step, "shear stress increment delta tau [P]")->capture_default_str();
  st->add_option("--tau-limit", sto.tau_limit, "stop once this tau [P] is in equilibrium (mu_stat is then a lower bound)")
      ->capture_default_str();
  double st_budget = double(sto.step_budget);  // a double so that 5e7 is accepted
  st->add_option("--budget", st_budget, "steps allowed at each tau before it counts as failed (paper: 5e7)")
      ->capture_default_str();
  st->add_option("--check-interval", sto.check_interval, "steps between equilibrium tests")->capture_default_str();
  st->add_option("--force-tol", sto.tol.force, "equilibrium: max net force on a grain [P a^2]")->capture_default_str();
  st->add_option("--stress-tol", sto.tol.stress, "equilibrium: stress error (relative on sigma_aa, |sigma12 + tau|/P)")
      ->capture_default_str();
  st->add_option("--kinetic-tol", sto.tol.kinetic, "equilibrium: kinetic energy per grain [P a^3]")->capture_default_str();
  st->add_option("--relax-time", sto.relax_time, "cell control relaxation time tau_c [sqrt(m/(aP))]")->capture_default_str();
  st->add_option("--max-rate", sto.max_rate, "largest cell strain rate [sqrt(aP/m)]")->capture_default_str();
  st->add_option("--dt", st_dt, "time step (0: default of the material)")->capture_default_str();
  st->add_option("--threads", st_threads, "OpenMP threads per run")->capture_default_str();
  st->add_option("--jobs", st_jobs, "runs in parallel (0: all cores)")->capture_default_str();
  st->add_option("--table", st_table, "write the per-tau table of every run (CSV, column 'sample' = seed)");
  st->add_option("--force-distribution", sto.force_bins, "p(f) at tau_max with this many bins on [0, 6) (0: none)")
      ->capture_default_str();
  st->add_flag("--bond-order", sto.bond_order, "Q4, Q6, fcc/hcp-like fractions at tau = 0 and tau_max ('ordered' flag)");
  std::string st_out_dir;
  st->add_option("--out", st_out, "write the equilibrium state at tau_max (one --from only)");
  st->add_option("--out-dir", st_out_dir, "write each run's state at tau_max to DIR/<name of --from>.tau_max.cfg");
  st->add_flag("--json", json_out, "print the JSON summary on stdout");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (*prep || *runc) {
      if (*runc) load_scene(scene_file, scene);
      validate_scene(scene);
      if (print_scene) { std::cout << scene_toml(scene); return 0; }
      return do_prepare(scene, json_out);
    }
    if (*sh) {
      if (sh_from.empty() == sh_resume.empty()) throw std::invalid_argument("give exactly one of --from or --resume");
      const std::string path = sh_resume.empty() ? sh_from : sh_resume;
      Configuration c = read_configuration(path);
      auto e = continue_engine(c, sh_dt, static_cast<int>(sh_threads));
      std::vector<Sample> prev;
      long start_step = -1;
      if (!sh_resume.empty()) {
        prev = read_samples(sh_resume, start_step);
        if (so.checkpoint.empty()) so.checkpoint = sh_resume;
      }
      auto prog = [](const std::string& m) { std::fprintf(stderr, "%s\n", m.c_str()); };
      ShearSummary r = procedure_d(*e, so, c.seed, prev, start_step, prog);
      if (!sh_out.empty()) write_configuration(sh_out, snapshot(*e, c.seed));
      if (json_out) std::cout << json_text(r.j);
      else {
        const json& j = r.j;
        std::printf("procedure D: N = %zu, I = %g, strain %.3g (transient until %.3g)\n", e->size(), so.I,
                    j["strain_total"].get<double>(), j["strain_transient"].get<double>());
        auto num = [&](const char* k) { return j[k].is_number() ? j[k].get<double>() : NAN; };
        std::printf("  mu* = %.4f +- %.4f (rel. fluct. %.3f, top 1%% %.4f)\n", num("mu"), num("mu_err"), num("mu_rel_fluct"), num("mu_top1"));
        std::printf("  Phi = %.5f +- %.5f, z = %.3f, delta_e/(m a^2 gdot^2) = %.4g\n", num("phi"), num("phi_err"), num("z"), num("delta_e_norm"));
        std::printf("  %.1f s\n", num("wall_s"));
      }
      return 0;
    }
    if (*st) {
      if (!st_out.empty() && st_from.size() != 1) throw std::invalid_argument("--out needs exactly one --from");
      if (!(st_budget >= 1 && st_budget <= 1e15) || st_budget != std::floor(st_budget))
        throw std::invalid_argument("--budget must be a whole number of steps >= 1");
      sto.step_budget = static_cast<long>(st_budget);
      check_static_options(sto);
      std::vector<Configuration> cfgs;
      for (const auto& f : st_from) cfgs.push_back(read_configuration(f));
      std::vector<StaticResult> res(cfgs.size());
      std::mutex mtx;
      auto prog = [&](const std::string& m) {
        std::lock_guard<std::mutex> lk(mtx);
        std::fprintf(stderr, "%s\n", m.c_str());
      };
      parallel_jobs(
          cfgs.size(), st_jobs,
          [&](std::size_t i) {
            auto e = continue_engine(cfgs[i], st_dt, static_cast<int>(st_threads));
            res[i] = procedure_s(*e, sto, cfgs[i].seed, prog);
          },
          [&](std::size_t i) { return st_from[i]; });
      if (!st_table.empty()) {
        CsvWriter w(st_table, static_table_columns());
        for (std::size_t i = 0; i < res.size(); ++i)
          for (const auto& r : res[i].records) w.row(static_table_row(cfgs[i].seed, cfgs[i].s.size(), r));
      }
      if (!st_out.empty()) write_configuration(st_out, res[0].at_max);
      if (!st_out_dir.empty())
        for (std::size_t i = 0; i < res.size(); ++i) {
          std::string name = st_from[i].substr(st_from[i].find_last_of('/') + 1);
          if (name.size() > 4 && name.substr(name.size() - 4) == ".cfg") name.resize(name.size() - 4);
          write_configuration(st_out_dir + "/" + name + ".tau_max.cfg", res[i].at_max);
        }
      json out;
      if (res.size() == 1) out = res[0].j;
      else {
        out["runs"] = json::array();
        for (auto& r : res) out["runs"].push_back(r.j);
        // per size: mean, standard deviation (Table IV's Delta mu_stat) and standard error; with
        // --bond-order, shear-ordered samples (Appendix: a crystal, another material state) are
        // left out of by_N and of the fit, and listed in by_N_all with them
        auto table = [&](bool skip_ordered, json& fit) {
          std::map<long, fl::RunningStats> byN, phiN;
          for (auto& r : res) {
            if (skip_ordered && r.j.value("ordered", false)) continue;
            byN[r.j["N"].get<long>()].add(r.j["mu_stat"].get<double>());
            phiN[r.j["N"].get<long>()].add(r.j["phi_at_tau_max"].get<double>());
          }
          std::vector<double> Ns, ys, es;
          bool all_replicated = true;
          json t = json::array();
          for (auto& [n, rs] : byN) {
            const double sd = rs.count() > 1 ? rs.stddev() : NAN;
            t.push_back({{"N", n}, {"samples", rs.count()}, {"mu_stat_mean", rs.mean()},
                         {"mu_stat_std", number_or_null(sd)},
                         {"mu_stat_sem", number_or_null(sd / std::sqrt(double(rs.count())))},
                         {"phi_at_tau_max_mean", phiN[n].mean()}});
            Ns.push_back(double(n));
            ys.push_back(rs.mean());
            es.push_back(sd / std::sqrt(double(rs.count())));
            all_replicated = all_replicated && rs.count() > 1 && sd > 0;
          }
          if (Ns.size() >= 2 && all_replicated) {
            // paper Eq. 13: mu_stat = mu_inf + d N^{-1/2}, weighted by the standard errors of the means
            const fl::FitResult f = fl::fit_inverse_sqrt(Ns, ys, es);
            fit = {{"mu_inf", f.params[0]}, {"mu_inf_err", f.errors[0]}, {"d", f.params[1]},
                   {"d_err", f.errors[1]}, {"chi2", f.chi2}, {"dof", f.dof}, {"sizes", Ns.size()}};
          } else {
            fit = {{"note", "the fit of Eq. 13 needs at least 2 sizes with at least 2 samples each"}};
          }
          return t;
        };
        json fit;
        out["by_N"] = table(sto.bond_order, fit);
        out["fit"] = fit;
        if (sto.bond_order) {
          json fit_all;
          out["by_N_all"] = table(false, fit_all);
          out["fit_all"] = fit_all;
          long n_ordered = 0;
          for (auto& r : res) n_ordered += r.j.value("ordered", false) ? 1 : 0;
          out["ordered_samples_left_out"] = n_ordered;
        }
      }
      if (json_out) std::cout << json_text(out);
      else {
        std::printf("procedure S: %zu run(s), delta tau = %g P, budget %ld steps per tau\n", res.size(), sto.tau_step,
                    sto.step_budget);
        std::printf("%6s %8s %8s %9s %9s %9s %7s %8s %8s\n", "N", "seed", "mu_stat", "phi_iso", "phi_max", "gamma_max",
                    "z_max", "steps", "wall_s");
        for (auto& r : res) {
          const json& j = r.j;
          std::printf("%6ld %8llu %8.4f %9.5f %9.5f %9.5f %7.3f %8ld %8.1f%s\n", j["N"].get<long>(),
                      j["seed"].get<unsigned long long>(), j["mu_stat"].get<double>(), j["phi_iso"].get<double>(),
                      j["phi_at_tau_max"].get<double>(), j["gamma_at_tau_max"].get<double>(),
                      j["z_at_tau_max"].get<double>(), j["steps"].get<long>(), j["wall_s"].get<double>(),
                      j["failed"].get<bool>() ? "" : "  (tau limit reached: lower bound)");
        }
        if (out.contains("by_N")) std::cout << "by N: " << out["by_N"].dump() << "\nfit (Eq. 13): " << out["fit"].dump() << "\n";
      }
      return 0;
    }
    if (*sw) {
      const std::vector<double> Is = comma_list(sw_list);
      for (double v : Is)
        if (!(v > 0)) throw std::invalid_argument("--I: values must be > 0");
      std::vector<double> strains = comma_list(sw_strain);
      if (strains.size() == 1) strains.assign(Is.size(), strains[0]);
      if (strains.size() != Is.size()) throw std::invalid_argument("--strain: give one value or one per --I value");
      Configuration c = read_configuration(sw_from);
      std::vector<json> res(Is.size());
      std::mutex mtx;
      parallel_jobs(
          Is.size(), sw_jobs,
          [&](std::size_t i) {
            auto e = continue_engine(c, 0, 1);
            ShearOptions o = swo;
            o.I = Is[i];
            o.strain = strains[i];
            o.fixed_volume = sw_fixed;
            if (!sw_series.empty()) {
              std::ostringstream name;
              name << sw_series << "/D_I" << Is[i] << ".csv";
              o.series = name.str();
              if (o.profile_slices > 0) {
                std::ostringstream pn;
                pn << sw_series << "/profiles_I" << Is[i] << ".csv";
                o.profile_series = pn.str();
              }
            }
            char tag[48];
            std::snprintf(tag, sizeof tag, "[sweep I = %g] ", Is[i]);
            auto prog = [&, tag = std::string(tag)](const std::string& m) {
              std::lock_guard<std::mutex> lk(mtx);
              std::fprintf(stderr, "%s%s\n", tag.c_str(), m.c_str());
            };
            res[i] = procedure_d(*e, o, c.seed, {}, -1, prog).j;
            std::lock_guard<std::mutex> lk(mtx);
            std::fprintf(stderr, "[sweep] I = %g done\n", Is[i]);
          },
          [&](std::size_t i) { return "I = " + std::to_string(Is[i]); });
      // fits on I <= 0.01 (paper Eqs. 8 and 11)
      std::vector<double> x, ym, em, yp, ep;
      for (std::size_t i = 0; i < Is.size(); ++i) {
        if (Is[i] > 0.01 || !res[i]["mu"].is_number()) continue;
        x.push_back(Is[i]);
        ym.push_back(res[i]["mu"].get<double>());
        em.push_back(std::max(res[i]["mu_err"].get<double>(), 1e-6));
        const double ph = res[i]["phi"].get<double>();
        yp.push_back(1.0 / ph);
        ep.push_back(std::max(res[i]["phi_err"].get<double>(), 1e-7) / (ph * ph));
      }
      json fits;
      if (x.size() >= 4) {
        fl::FitResult fm = fl::fit_power_law(x, ym, em), fp = fl::fit_power_law(x, yp, ep);
        fits["mu0"] = fm.params[0]; fits["mu0_err"] = fm.errors[0];
        fits["c"] = fm.params[1]; fits["c_err"] = fm.errors[1];
        fits["alpha"] = fm.params[2]; fits["alpha_err"] = fm.errors[2];
        fits["phi0"] = 1.0 / fp.params[0]; fits["phi0_err"] = fp.errors[0] / (fp.params[0] * fp.params[0]);
        fits["e"] = fp.params[1]; fits["nu"] = fp.params[2]; fits["nu_err"] = fp.errors[2];
      } else {
        fits["note"] = "fits need at least 4 values of I <= 0.01";
      }
      if (!sw_out.empty()) {
        const std::vector<std::string> keys{"N", "kappa", "zeta", "mu", "mu_err", "mu_rel_fluct", "mu_top1", "phi",
                                            "phi_err", "phi_rel_fluct", "phi_top1", "z", "z_err", "delta_e_norm",
                                            "delta_e_norm_err", "F12", "F11_F22", "F33", "rattler_fraction",
                                            "strain_transient", "strain_total", "steps", "wall_s"};
        std::vector<Column> cols{{"I", "1"}};
        for (const auto& k : keys) cols.push_back({k, k == "wall_s" ? "s" : "1"});
        CsvWriter w(sw_out, cols);
        for (std::size_t i = 0; i < Is.size(); ++i) {
          std::vector<double> row{Is[i]};
          for (const auto& k : keys) row.push_back(res[i][k].is_number() ? res[i][k].get<double>() : NAN);
          w.row(row);
        }
      }
      json out{{"runs", res}, {"fits", fits}};
      if (json_out) std::cout << json_text(out);
      else {
        std::printf("%10s %10s %10s %10s %10s %8s\n", "I", "mu*", "err", "Phi", "err", "z");
        for (std::size_t i = 0; i < Is.size(); ++i) {
          auto n = [&](const char* k) { return res[i][k].is_number() ? res[i][k].get<double>() : NAN; };
          std::printf("%10.3g %10.4f %10.4f %10.5f %10.5f %8.3f\n", Is[i], n("mu"), n("mu_err"), n("phi"), n("phi_err"), n("z"));
        }
        std::cout << "fits (I <= 0.01): " << fits.dump() << "\n";
      }
      return 0;
    }
    if (*col) {
      HertzContact c;
      c.kappa = c_kappa; c.zeta = c_zeta; c.convention = parse_convention(c_conv);
      CollisionResult r = collide(c, c_v0);
      json j{{"zeta", c.zeta}, {"kappa", c.kappa}, {"damping_convention", c_conv}, {"v0", c_v0}, {"e_N", r.e_N},
             {"sticks", r.sticks}, {"duration", r.duration}, {"duration_linear_periods", r.duration_linear},
             {"peak_overlap", r.peak_overlap}, {"peak_force", r.peak_force}};
      if (json_out) std::cout << json_text(j);
      else {
        std::printf("collision: zeta = %g (%s), kappa = %g, v0 = %g\n", c.zeta, c_conv.c_str(), c.kappa, c_v0);
        std::printf("  e_N = %.6g%s\n", r.e_N, r.sticks ? "  (the pair sticks: the overlap decays to zero without separating)" : "");
        std::printf("  duration = %.5g sqrt(m/(aP)) = %.4g linearised periods, peak overlap = %.4g a\n", r.duration,
                    r.duration_linear, r.peak_overlap);
      }
      return 0;
    }
    if (*an) {
      HertzContact m;
      m.kappa = a_kappa; m.zeta = a_zeta; m.convention = parse_convention(a_conv);
      CellControl ctl;
      ctl.shear_rate = a_gdot;
      EngineOptions eo;
      bool lmp = false;
      auto e = engine_from(a_file, &m, ctl, eo, &lmp);
      const auto cs = e->contacts();
      PackingStats st = analyze(*e, cs);
      const BondOrder bo = a_bond ? bond_order(*e) : BondOrder{};
      if (!a_contacts.empty()) {
        CsvWriter w(a_contacts, {{"i", "1"}, {"j", "1"}, {"x1_i", "a"}, {"x2_i", "a"}, {"x3_i", "a"}, {"x1_j", "a"},
                                 {"x2_j", "a"}, {"x3_j", "a"}, {"force", "P a^2"}, {"overlap", "a"}});
        for (const auto& c : cs) {
          const Vec3 ri = e->cell().to_real({wrap01(e->scaled()[c.i].x), wrap01(e->scaled()[c.i].y), wrap01(e->scaled()[c.i].z)});
          // the partner as seen from i (minimum image), so that the segment has the contact's length
          const Vec3 rj{ri.x + c.n.x * (1 - c.overlap), ri.y + c.n.y * (1 - c.overlap), ri.z + c.n.z * (1 - c.overlap)};
          w.row({double(c.i), double(c.j), ri.x, ri.y, ri.z, rj.x, rj.y, rj.z, c.force, c.overlap});
        }
      }
      if (!a_grains.empty()) {
        std::vector<int> deg(e->size(), 0);
        for (const auto& c : cs) if (c.force > 0) { ++deg[c.i]; ++deg[c.j]; }
        std::vector<Column> cols{{"x1", "a"}, {"x2", "a"}, {"x3", "a"}, {"contacts", "1"}, {"rattler", "0/1"}};
        if (a_bond) {
          cols.push_back({"Q4", "1"});
          cols.push_back({"Q6", "1"});
        }
        CsvWriter w(a_grains, cols);
        for (std::size_t i = 0; i < e->size(); ++i) {
          const Vec3 r = e->cell().to_real({wrap01(e->scaled()[i].x), wrap01(e->scaled()[i].y), wrap01(e->scaled()[i].z)});
          std::vector<double> row{r.x, r.y, r.z, double(deg[i]), double(st.is_rattler[i])};
          if (a_bond) { row.push_back(bo.Q4[i]); row.push_back(bo.Q6[i]); }
          w.row(row);
        }
      }
      json j{{"file", a_file}, {"format", lmp ? "lammps" : "frictionless"}, {"N", st.N}, {"kappa", e->contact().kappa},
             {"zeta", e->contact().zeta}, {"phi", st.phi}, {"contacts", st.contacts}, {"z", st.z},
             {"z_backbone", st.z_backbone}, {"rattler_fraction", st.rattler_fraction}, {"sigma", mat_json(st.sigma)},
             {"sigma_contact", mat_json(st.sigma_contact)}, {"pressure", st.pressure},
             {"mu", std::abs(st.sigma(0, 1)) / st.sigma(1, 1)}, {"max_force_residual", st.max_force_residual},
             {"kinetic_energy_per_grain", st.kinetic_energy_per_grain}, {"gamma", e->cell().gamma()}};
      if (a_bond) j.update(bond_order_summary(bo));
      if (json_out) std::cout << json_text(j);
      else std::cout << j.dump(2) << "\n";
      return 0;
    }
    if (*be) {
      HertzContact m;
      m.kappa = b_kappa; m.zeta = b_zeta; m.convention = parse_convention(b_conv);
      CellControl ctl;
      ctl.shear_rate = b_I;
      ctl.stress_axis[1] = !b_fixed_volume;
      EngineOptions eo;
      eo.dt = b_dt; eo.threads = static_cast<int>(b_threads); eo.skin = b_skin;
      auto e = engine_from(b_file, &m, ctl, eo, nullptr, static_cast<int>(b_rep));
      e->control().shear_rate = b_I;
      e->run(std::min<long>(200, b_steps));  // warm-up
      const long b0 = e->neighbor_builds();
      std::vector<double> mus, phis;
      auto t0 = std::chrono::steady_clock::now();
      if (b_series) {
        mus.reserve(b_steps / 10 + 1);
        for (long k = 0; k < b_steps; k += 10) {
          e->run(10);
          mus.push_back(std::abs(e->stress()(0, 1)) / e->stress()(1, 1));
          phis.push_back(e->solid_fraction());
        }
      } else {
        e->run(b_steps);
      }
      const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double pps = double(e->size()) * b_steps / w;
      json j{{"N", e->size()}, {"steps", b_steps}, {"threads", b_threads}, {"dt", b_dt}, {"I", b_I},
             {"sigma22_control", !b_fixed_volume}, {"wall_s", w}, {"particle_steps_per_s", pps},
             {"ns_per_particle_step", 1e9 / pps}, {"neighbor_builds", e->neighbor_builds() - b0},
             {"pairs_in_list", e->neighbor_pairs()}, {"mu", std::abs(e->stress()(0, 1)) / e->stress()(1, 1)},
             {"phi", e->solid_fraction()}};
      if (b_series && mus.size() >= 2) {
        auto bm = fl::blocking_error(mus), bp = fl::blocking_error(phis);
        j["mu_mean"] = bm.mean; j["mu_err"] = bm.error; j["phi_mean"] = bp.mean; j["phi_err"] = bp.error;
        j["strain"] = b_I * b_dt * b_steps;
      }
      if (json_out) std::cout << json_text(j);
      else std::printf("N = %zu, %ld steps, %ld thread(s): %.3g particle-steps/s (%.1f ns per particle-step), %ld list builds\n",
                       e->size(), b_steps, b_threads, pps, 1e9 / pps, long(e->neighbor_builds() - b0));
      return 0;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granular: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
