#pragma once
// The slider's command line: every option with its default (--help lists them), and the
// resolution of the flags into a RunConfig (errors name the flag).
#include <CLI/CLI.hpp>
#include <string>

#include "slider_run.hpp"

namespace fl::slider {

struct SliderArgs {
  RunConfig c;
  std::string drive = "piston", integrator = "auto", harmonics, sweep, sweep_out;
  bool json_out = false;
  int threads = 0;
  CLI::Option *table_opt = nullptr, *V_opt = nullptr, *dt_opt = nullptr;
};

void add_options(CLI::App& app, SliderArgs& a);
// After parsing: drive, integrator, profile extras into a.c (throws std::invalid_argument). An
// option given that the chosen profile, drive, method or integrator does not use is an error
// naming what it applies to: `slider --F 0.1` with the default piston drive would otherwise
// report a piston run as if the force had been applied.
void resolve(const CLI::App& app, SliderArgs& a);  // app: the parsed command line

}  // namespace fl::slider
