// Fuzz harness: the two checkpoint side files, "<ck>.samples" (procedure D, `read_samples`) and
// "<ck>.static" (procedure S, `read_static_checkpoint`). The first byte picks which one.
// Properties of an accepted file: D — start_step >= 0, every sample field finite, the inertial
// number positive or absent; S — the records finite with step counts >= 0, next_k following the
// records, the staircase starting before the configuration's step.
#include <cmath>
#include <string>

#include "fuzz_input.hpp"
#include "granular/model/hertz_contact.hpp"
#include "granular/protocols/procedure_d.hpp"
#include "granular/protocols/procedure_s.hpp"

using namespace fl::granular;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const bool is_static = data[0] & 1;
  const std::string base = fl::fuzz::input_file(nullptr, 0, "ck.cfg");
  fl::fuzz::input_file(data + 1, size - 1, std::string("ck.cfg") + (is_static ? ".static" : ".samples"));
  if (!is_static) {
    long start_step = -1;
    double I = 0, wall = -1;
    std::vector<Sample> samples;
    try {
      samples = read_samples(base, start_step, &I, &wall);
    } catch (const std::exception&) {
      return 0;
    }
    FUZZ_REQUIRE(start_step >= 0);
    FUZZ_REQUIRE(std::isnan(I) || (I > 0 && std::isfinite(I)));
    FUZZ_REQUIRE(std::isnan(wall) || (wall >= 0 && std::isfinite(wall)));
    for (const auto& s : samples) FUZZ_REQUIRE(std::isfinite(s.t) && std::isfinite(s.phi) && std::isfinite(s.s12));
    return 0;
  }
  // the step count the configuration would have: taken from the file itself, so that the rest of
  // the reader is reached (the comparison is a single equality)
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  long config_steps = 0;
  if (auto p = text.find("config_steps "); p != std::string::npos) config_steps = std::strtol(text.c_str() + p + 13, nullptr, 10);
  StaticCheckpoint ck;
  try {
    ck = read_static_checkpoint(base, StaticOptions{}, config_steps, default_dt(HertzContact{}));
  } catch (const std::exception&) {
    return 0;
  }
  FUZZ_REQUIRE(ck.next_k == static_cast<long>(ck.records.size()) && ck.step0 <= config_steps);
  for (const auto& r : ck.records) FUZZ_REQUIRE(r.steps >= 0 && std::isfinite(r.tau) && std::isfinite(r.sigma12));
  return 0;
}
