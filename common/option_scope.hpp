#pragma once
// Options that apply only to some runs (a profile, a drive, a file format, a cell law): one given
// where the run would not use it is an error naming what it applies to, never silently dropped
// (`slider --F 0.1` with the piston drive, `granular shear --kappa 100` on a file that carries its
// own material). Shared by the slider and granular command lines (both parse with CLI11).
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdlib>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

namespace fl {

struct OptionScope {
  std::vector<std::string> options;  // as spelled on the command line ("--F")
  bool applies;                      // does this run use them?
  std::string where;                 // what they apply to, said to the user
};

// Throws std::invalid_argument for the first option given (on the parsed `app`) whose scope does not apply.
inline void refuse_unused_options(const CLI::App& app, std::initializer_list<OptionScope> scopes) {
  for (const OptionScope& s : scopes)
    for (const std::string& o : s.options)
      if (!s.applies && app.get_option(o)->count())
        throw std::invalid_argument(o + " applies only to " + s.where + "; this run would not use it");
}

// Throws std::invalid_argument for the first number option (CLI11 type FLOAT) given as nan or
// inf, on app and its parsed subcommands: no run has a use for a non-finite number, and one
// passed on would come out as NaN in a result (`analyze --gdot nan`). Named by its flag.
inline void refuse_non_finite(const CLI::App& app) {
  for (const CLI::Option* o : app.get_options()) {
    if (o->get_type_name() != "FLOAT") continue;
    for (const std::string& r : o->results()) {
      char* end = nullptr;
      const double v = std::strtod(r.c_str(), &end);
      if (end != r.c_str() && *end == 0 && !std::isfinite(v))
        throw std::invalid_argument(o->get_name() + ": '" + r + "' is not a finite number");
    }
  }
  for (const CLI::App* sub : app.get_subcommands()) refuse_non_finite(*sub);
}

}  // namespace fl
