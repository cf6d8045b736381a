#pragma once
// The granular program is a registry of subcommands (registry.cpp); each lives in its own file:
// it adds its options to a CLI11 sub-app and returns the action to run once they are parsed.
// The science is in the granular library; a subcommand only reads options, calls it and reports.
#include <CLI/CLI.hpp>
#include <functional>
#include <initializer_list>
#include <string>
#include <vector>

#include "granular/engine/backend.hpp"
#include "granular/io/configuration.hpp"

namespace fl::granular::cli {

using Action = std::function<int()>;
struct Subcommand {
  std::string name, help;
  std::function<Action(CLI::App&)> setup;
};
const std::vector<Subcommand>& registry();

Subcommand prepare_command();
Subcommand run_command();
Subcommand collide_command();
Subcommand analyze_command();
Subcommand bench_command();
Subcommand shear_command();
Subcommand sweep_command();
Subcommand static_command();
Subcommand campaign_command();
Subcommand export_lammps_command();
Subcommand nve_command();
Subcommand fit_command();

// The program's edge: the FRICTIONLESS_* environment (docs/granular.md), read once by main into the
// engine's backend (granular/engine/backend.hpp), which every subcommand hands to its engines.
Backend backend_from_environment();  // throws std::invalid_argument naming the variable
const Backend& engine_backend();
void set_engine_backend(const Backend& b);

// The material of a LAMMPS data file (ours carry theirs): --kappa, --zeta, --damping-convention.
struct MaterialFlags {
  double kappa = 8.4e3, zeta = 0.98;
  std::string convention = "secant";
  const CLI::App* app = nullptr;  // where they were added (set by add_material_flags)
  HertzContact contact() const;
  // Our files carry their material: --kappa, --zeta, --damping-convention (and the subcommand's
  // other LAMMPS-only options, e.g. --gdot) given for one are an error, not silently ignored.
  void refuse_for(const Configuration& c, const std::string& path, std::initializer_list<std::string> lammps_only = {}) const;
  // their names, as add_material_flags adds them (a campaign refuses them on its own packs)
  static const std::vector<std::string>& names();
};
void add_material_flags(CLI::App& app, MaterialFlags& m, const std::string& default_convention = "secant");
// --threads: a thread team per run, with what a second thread measured (one text for every subcommand);
// `more` is appended (e.g. how to run several runs at once).
CLI::Option* add_threads_option(CLI::App& app, long& threads, const std::string& more = "");

// Checks that need only the parsed options, not the files (an option the run would not use: a
// cell-law option outside its law), run as the command line is parsed: by main, and by a campaign
// for every run of its plan before anything runs. A std::invalid_argument from `check` becomes a
// CLI::ValidationError (a parse error: its message, a non-zero exit).
void check_when_parsed(CLI::App& app, std::function<void()> check);

// Progress lines on stderr, one at a time when runs go in parallel, each with a tag.
std::function<void(const std::string&)> progress_printer(const std::string& tag = "");

}  // namespace fl::granular::cli
