#pragma once
// Options that apply only to some runs (a profile, a drive, a file format, a cell law): one given
// where the run would not use it is an error naming what it applies to, never silently dropped
// (`slider --F 0.1` with the piston drive, `granular shear --kappa 100` on a file that carries its
// own material). Shared by the slider and granular command lines (both parse with CLI11).
#include <CLI/CLI.hpp>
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

}  // namespace fl
