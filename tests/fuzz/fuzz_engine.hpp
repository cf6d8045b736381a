#pragma once
// Shared by the harnesses of the configuration readers (ours, LAMMPS): an accepted file that
// `continue_engine` accepts as a pack steps without a crash, and a state that turns non-finite is
// reported by `blowup()`, never silent. Large packs add time, not coverage: skipped.
#include <memory>

#include "fuzz_input.hpp"
#include "granular/io/configuration.hpp"

namespace fl::fuzz {

inline void engine_steps_or_reports(const fl::granular::Configuration& c) {
  if (c.s.size() > 300) return;
  std::unique_ptr<fl::granular::Engine> e;
  try {
    e = fl::granular::continue_engine(c);
  } catch (const std::exception&) {
    return;  // not a pack (solid fraction, overlaps, material): refused with a reason
  }
  for (int k = 0; k < 20 && e->finite(); ++k) e->step();
  FUZZ_REQUIRE(e->finite() || !e->blowup().empty());
}

}  // namespace fl::fuzz
