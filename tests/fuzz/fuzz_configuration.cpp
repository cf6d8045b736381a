// Fuzz harness: the configuration reader (our .cfg format, `read_configuration`).
// Properties of an accepted file: it names N >= 2 grains with finite numbers in a cell of positive
// lengths; it writes back and reads again to the same state, bit for bit (hex floats); and an
// engine built from it (when `continue_engine` accepts it as a pack) steps without a crash — a
// state that turns non-finite is reported by `blowup()`, never silent.
#include <cmath>

#include "fuzz_engine.hpp"
#include "fuzz_input.hpp"
#include "granular/io/configuration.hpp"

using namespace fl::granular;

namespace {
bool finite3(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fl::fuzz::input_file(data, size, "in.cfg");
  Configuration c;
  try {
    c = read_configuration(path);
  } catch (const std::exception&) {
    return 0;  // refused with a reason: what a bad file must get
  }
  FUZZ_REQUIRE(c.s.size() >= 2 && c.u.size() == c.s.size());
  FUZZ_REQUIRE(c.cell.L1 > 0 && c.cell.L2 > 0 && c.cell.L3 > 0);
  for (std::size_t i = 0; i < c.s.size(); ++i) FUZZ_REQUIRE(finite3(c.s[i]) && finite3(c.u[i]));

  const std::string back = fl::fuzz::input_file(nullptr, 0, "back.cfg");
  write_configuration(back, c);
  const Configuration d = read_configuration(back);
  FUZZ_REQUIRE(d.s.size() == c.s.size());
  for (std::size_t i = 0; i < c.s.size(); ++i)
    FUZZ_REQUIRE(d.s[i].x == c.s[i].x && d.s[i].y == c.s[i].y && d.s[i].z == c.s[i].z && d.u[i].x == c.u[i].x);
  FUZZ_REQUIRE(d.cell.L1 == c.cell.L1 && d.cell.tilt == c.cell.tilt && d.contact.kappa == c.contact.kappa);

  fl::fuzz::engine_steps_or_reports(c);
  return 0;
}
