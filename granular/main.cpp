// granular: the 3D frictionless bead-pack engine (Peyneau & Roux 2008, Sec. II). A registry of
// subcommands (cli/registry.cpp), one file each under cli/; the science is in the library.
#include "common/provenance.hpp"
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <utility>
#include <vector>

#include "cli/subcommand.hpp"
#include "granular/pair_forces.hpp"

int main(int argc, char** argv) {
  fl::set_command_line(argc, argv);
  CLI::App app{"granular: frictionless bead packs (Peyneau & Roux 2008). Reduced units a = m = P = 1.\n"
               "Docs: docs/granular.md"};
  app.require_subcommand(1);
  std::vector<std::pair<CLI::App*, fl::granular::cli::Action>> actions;
  for (const auto& sc : fl::granular::cli::registry()) {
    CLI::App* sub = app.add_subcommand(sc.name, sc.help);
    actions.emplace_back(sub, sc.setup(*sub));
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    // the force loop and instruction set of this run: the bits of a trajectory depend on them
    fl::set_provenance_field("engine", {{"kernel", fl::granular::to_string(fl::granular::default_pair_kernel())},
                                        {"simd_target", fl::granular::to_string(fl::granular::simd_target())}});
    for (auto& [sub, action] : actions)
      if (*sub) return action();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granular: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
