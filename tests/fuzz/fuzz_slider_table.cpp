// Fuzz harness: the slider's table profile (`--profile table --table FILE`: CSV of x,h over one
// period, a periodic cubic spline). Properties of an accepted table: h, h', h'' finite over the
// period and beyond it, h periodic (h(x + lambda) = h(x)), the maximum slope finite and >= 0.
#include <cmath>

#include "fuzz_input.hpp"
#include "slider/profile.hpp"

using namespace fl::slider;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ProfileSpec spec;
  spec.kind = "table";
  spec.table_file = fl::fuzz::input_file(data, size, "table.csv");
  std::unique_ptr<Profile> p;
  try {
    p = make_profile(spec);
  } catch (const std::exception&) {
    return 0;
  }
  const double L = p->lambda();
  FUZZ_REQUIRE(L > 0 && std::isfinite(L));
  double scale = 0;
  for (int i = 0; i <= 64; ++i) scale = std::max(scale, std::abs(p->h(L * i / 64.0)));
  for (int i = -8; i <= 72; ++i) {
    const double x = L * i / 64.0;
    const long k = p->facet_of(x);
    FUZZ_REQUIRE(std::isfinite(p->h(k, x)) && std::isfinite(p->dh(k, x)) && std::isfinite(p->d2h(k, x)));
  }
  for (int i = 0; i < 8; ++i) {
    const double x = L * i / 8.0;
    FUZZ_REQUIRE(std::abs(p->h(x + L) - p->h(x)) <= 1e-6 * (1 + scale));
  }
  const double mu_s = p->max_slope();
  FUZZ_REQUIRE(std::isfinite(mu_s) && mu_s >= 0);
  return 0;
}
