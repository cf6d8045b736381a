// granular: the 3D frictionless bead-pack engine (Peyneau & Roux 2008, Sec. II). A registry of
// subcommands (cli/registry.cpp), one file each under cli/; the science is in the library.
#include "common/interrupt.hpp"
#include "common/option_scope.hpp"
#include "common/provenance.hpp"
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>
#include <utility>
#include <vector>

#include "subcommand.hpp"
#include "granular/engine/backend.hpp"

int main(int argc, char** argv) {
  fl::set_command_line(argc, argv);
  CLI::App app{"granular: frictionless bead packs (Peyneau & Roux 2008). Reduced units a = m = P = 1.\n"
               "Docs: docs/granular.md"};
  app.require_subcommand(1);
  // the hot loops' instruction set is chosen at run time; a bad FRICTIONLESS_SIMD is reported by the run itself
  app.set_version_flag("--version", [] {
    std::string isa;
    try {
      isa = fl::granular::to_string(fl::granular::cli::backend_from_environment().simd);
    } catch (const std::exception& e) {
      isa = std::string("not chosen: ") + e.what();
    }
    return fl::version_text("granular", isa);
  });
  std::vector<std::pair<CLI::App*, fl::granular::cli::Action>> actions;
  for (const auto& sc : fl::granular::cli::registry()) {
    CLI::App* sub = app.add_subcommand(sc.name, sc.help);
    actions.emplace_back(sub, sc.setup(*sub));
  }
  if (argc > 1 && argv[1][0] != '-') {  // CLI11 would only say "A subcommand is required"
    bool known = false;
    std::string names;
    for (const auto& sc : fl::granular::cli::registry()) {
      known = known || sc.name == argv[1];
      names += (names.empty() ? "" : ", ") + sc.name;
    }
    if (!known) {
      std::fprintf(stderr, "granular: error: unknown subcommand '%s' (choose one of: %s; granular --help)\n", argv[1], names.c_str());
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ValidationError& e) {  // a value or a check of the parsed options (check_when_parsed)
    std::fprintf(stderr, "granular: error: %s\n", e.what());
    return 1;
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  fl::install_interrupt_handlers();  // SIGINT / SIGTERM: save the checkpoint, then exit 128 + signal
  try {
    fl::refuse_non_finite(app);
    // the environment, read once here (the library reads none): a bad FRICTIONLESS_* fails before any
    // work; the force loop and instruction set go into the provenance (a trajectory's bits depend on them)
    const fl::granular::Backend backend = fl::granular::cli::backend_from_environment();
    fl::granular::cli::set_engine_backend(backend);
    fl::set_provenance_field("engine", {{"kernel", fl::granular::to_string(backend.kernel)},
                                        {"simd_target", fl::granular::to_string(backend.simd)}});
    for (auto& [sub, action] : actions)
      if (*sub) return action();
  } catch (const fl::Interrupted& e) {
    std::fprintf(stderr, "granular: interrupted by %s: %s\n", fl::signal_name(e.signal).c_str(), e.what());
    return e.exit_status();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granular: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
