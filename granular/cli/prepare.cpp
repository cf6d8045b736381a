// granular prepare | run: procedure O from flags or a scene file (TOML).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "common/option_scope.hpp"
#include "granular/observe/analysis.hpp"
#include "granular/protocols/procedure_o.hpp"
#include "granular/io/scene.hpp"
#include "report.hpp"
#include "subcommand.hpp"

namespace fl::granular::cli {

namespace {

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

// The resolved scene as JSON, section by section (the keys of --print-scene); output paths left out.
json scene_json(Scene& s) {
  json j = json::object();
  for (const auto& k : scene_keys(s)) {
    if (k.section == "output") continue;
    json& sec = j[k.section.empty() ? "scene" : k.section];
    std::visit([&](auto* p) { sec[k.name] = *p; }, k.ptr);
  }
  return j;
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
  o.cell_law = parse_cell_law(s.cell_law);
  o.cell_mass = s.cell_mass;
  o.cell_damping = s.cell_damping;
  o.tol = {s.force_tol, s.stress_tol, s.kinetic_tol};
  o.max_steps = s.max_steps;
  o.check_interval = static_cast<int>(s.check_interval);
  o.backend = engine_backend();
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
  put_material(j, o.contact);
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
  j["scene"] = scene_json(s);  // every parameter of the run, the cell law's included (as --print-scene)
  Configuration cfg = snapshot(e, static_cast<unsigned long long>(s.seed));
  OutputWrites writes;  // each output where it can be, the JSON below in any case, then the failures
  if (!s.out.empty()) writes.attempt([&] { write_configuration(s.out, cfg); });
  if (!s.lammps.empty()) writes.attempt([&] { write_lammps_data(s.lammps, cfg); });
  if (!s.xyz.empty()) writes.attempt([&] { append_xyz_frame(s.xyz, e, true); });
  if (!s.summary.empty()) writes.attempt([&] { write_file_atomic(s.summary, json_text(j)); });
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
  writes.raise();  // an output that failed: named, exit non-zero (the summary is on stdout)
  if (!r.eq.reached) {
    std::fprintf(stderr, "granular: error: equilibrium not reached within %ld steps (max|F| = %.2e, stress error %.2e, KE/N = %.2e)\n",
                 s.max_steps, r.eq.max_force, r.eq.max_stress_error, r.eq.kinetic_per_grain);
    return 2;
  }
  return 0;
}

struct PrepareArgs {
  Scene scene;
  std::string scene_file;
  bool json_out = false, print_scene = false;
};

// Flags the scene would not use are errors (a TOML scene lists every key, as --print-scene writes it).
void refuse_unused_flags(const CLI::App& app, const Scene& s) {
  const std::string law = "(the law is '" + s.cell_law + "')";
  refuse_unused_options(app, {
      {{"--relax-time"}, s.cell_law == "first-order", "--cell-law first-order " + law},
      {{"--cell-mass", "--cell-damping"}, s.cell_law == "inertial", "--cell-law inertial " + law},
      {{"--kappa"}, !(s.young > 0), "a material without --young (E, nu and P set kappa)"},
      {{"--zeta"}, s.restitution == -1, "a material without --restitution (e_N sets zeta)"},
      {{"--poisson"}, s.young > 0, "--young"},
      {{"--diameter", "--density"}, s.pressure > 0, "--pressure (they give the time unit sqrt(m/(aP)))"},
      {{"--pressure"}, s.young > 0 || (s.diameter > 0 && s.density > 0), "--young, or --diameter with --density"},
      {{"--series-interval", "--series-contacts"}, !s.series.empty(), "--series"},
  });
}

int run_prepare(PrepareArgs& a) {
  if (!a.scene_file.empty()) load_scene(a.scene_file, a.scene);
  validate_scene(a.scene);
  // every output is checked before the work: none is written if another would fail, and no two are one file
  const std::vector<std::pair<std::string, std::string>> outputs{{a.scene.out, "--out"}, {a.scene.lammps, "--lammps"},
                                                                 {a.scene.xyz, "--xyz"}, {a.scene.summary, "--summary"},
                                                                 {a.scene.series, "--series"}};
  for (const auto& [path, flag] : outputs)
    if (!path.empty()) check_writable(path, flag);
  check_distinct_files(outputs, {{a.scene_file, "the scene file"}});
  if (a.print_scene) { std::cout << scene_toml(a.scene); return 0; }
  return do_prepare(a.scene, a.json_out);
}

}  // namespace

Subcommand prepare_command() {
  return {"prepare", "procedure O: random gas -> isotropic compression at P -> equilibrium", [](CLI::App& app) -> Action {
            auto a = std::make_shared<PrepareArgs>();
            add_scene_flags(&app, a->scene);
            app.add_flag("--json", a->json_out, "print the JSON summary on stdout");
            app.add_flag("--print-scene", a->print_scene, "print the full resolved scene (TOML) and exit");
            check_when_parsed(app, [a, &app] {
              validate_scene(a->scene);  // values out of range first: they are the first thing to fix
              refuse_unused_flags(app, a->scene);
            });
            return [a] { return run_prepare(*a); };
          }};
}

Subcommand run_command() {
  return {"run", "run a scene file (TOML)", [](CLI::App& app) -> Action {
            auto a = std::make_shared<PrepareArgs>();
            app.add_option("scene", a->scene_file, "scene file")->required();
            app.add_flag("--json", a->json_out, "print the JSON summary on stdout");
            app.add_flag("--print-scene", a->print_scene, "print the full resolved scene (TOML) and exit");
            return [a] { return run_prepare(*a); };
          }};
}

}  // namespace fl::granular::cli
