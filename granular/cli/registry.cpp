#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <vector>

#include "subcommand.hpp"

#include "common/option_scope.hpp"

namespace fl::granular::cli {

const std::vector<Subcommand>& registry() {
  static const std::vector<Subcommand> r{prepare_command(), run_command(),   collide_command(), analyze_command(),
                                         bench_command(),   shear_command(), sweep_command(),   static_command(),
                                         campaign_command(), export_lammps_command(), nve_command(), fit_command()};
  return r;
}

HertzContact MaterialFlags::contact() const {
  HertzContact c;
  c.kappa = kappa;
  c.zeta = zeta;
  c.convention = parse_convention(convention);
  return c;
}

const std::vector<std::string>& MaterialFlags::names() {
  static const std::vector<std::string> n{"--kappa", "--zeta", "--damping-convention"};
  return n;
}

void MaterialFlags::refuse_for(const Configuration& c, const std::string& path,
                               std::initializer_list<std::string> lammps_only) const {
  if (!app) return;
  std::vector<std::string> opts = names();
  opts.insert(opts.end(), lammps_only);
  char own[160];
  std::snprintf(own, sizeof own, "kappa = %g, zeta = %g, %s damping", c.contact.kappa, c.contact.zeta,
                to_string(c.contact.convention));
  refuse_unused_options(*app, {{opts, !c.has_material,
                                "LAMMPS data files ('" + path + "' carries its own material: " + own +
                                    "; shear --set-zeta changes its damping)"}});
}

CLI::Option* add_threads_option(CLI::App& app, long& threads, const std::string& more) {
  return app.add_option("--threads", threads,
                        "threads (a team per run; what a second thread gains depends on N and the machine: 1.1-1.6x at "
                        "N = 4000, 1.7-2.2x at N >= 32000 on two cores, docs/performance.md" + more + ")")
      ->capture_default_str();
}

void add_material_flags(CLI::App& app, MaterialFlags& m, const std::string& default_convention) {
  m.app = &app;
  m.convention = default_convention;
  const auto& n = MaterialFlags::names();
  app.add_option(n[0], m.kappa, "stiffness number (LAMMPS files; ours carry their material)")->capture_default_str();
  app.add_option(n[1], m.zeta, "damping (LAMMPS files)")->capture_default_str();
  app.add_option(n[2], m.convention, "tangent | secant (LAMMPS files)")->capture_default_str();
}

void check_when_parsed(CLI::App& app, std::function<void()> check) {
  app.final_callback([check = std::move(check)] {
    try {
      check();
    } catch (const std::invalid_argument& e) {
      throw CLI::ValidationError(e.what());
    }
  });
}

std::function<void(const std::string&)> progress_printer(const std::string& tag) {
  static std::mutex mtx;
  return [tag](const std::string& m) {
    std::lock_guard<std::mutex> lk(mtx);
    std::fprintf(stderr, "%s%s\n", tag.c_str(), m.c_str());
  };
}

}  // namespace fl::granular::cli

namespace fl::granular::cli {

namespace {
Backend& program_backend() {
  static Backend b;  // the program's own choice, set once by main (the library holds none)
  return b;
}
}  // namespace

Backend backend_from_environment() {
  try {
    return resolve_backend(backend_settings([](const char* k) { return std::getenv(k); }));
  } catch (const ParameterError& e) {
    for (const auto& v : kBackendVariables)
      if (e.parameter == v.parameter) throw std::invalid_argument(std::string(v.variable) + ": " + e.what());
    throw;
  }
}

const Backend& engine_backend() { return program_backend(); }
void set_engine_backend(const Backend& b) { program_backend() = b; }

}  // namespace fl::granular::cli
