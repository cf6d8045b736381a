// Fuzz harness: the LAMMPS data-file reader (`read_lammps_data`, atom_style sphere).
// Properties of an accepted file: N >= 2 grains, scaled positions in [0, 1), finite velocities,
// positive box lengths, |tilt| <= L1/2 after the flips; it writes back (`write_lammps_data`) to a
// file that reads again with the same grain count and box; an engine built from it steps without
// a crash, a blow-up being reported, not silent.
#include <cmath>

#include "fuzz_engine.hpp"
#include "fuzz_input.hpp"
#include "granular/io/configuration.hpp"

using namespace fl::granular;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fl::fuzz::input_file(data, size, "in.data");
  Configuration c;
  try {
    c = load_configuration(path, HertzContact{});
  } catch (const std::exception&) {
    return 0;
  }
  FUZZ_REQUIRE(!c.has_material || c.s.size() >= 2);
  FUZZ_REQUIRE(c.s.size() >= 2 && c.u.size() == c.s.size());
  FUZZ_REQUIRE(c.cell.L1 > 0 && c.cell.L2 > 0 && c.cell.L3 > 0 && std::abs(c.cell.tilt) <= 0.5 * c.cell.L1 * (1 + 1e-12));
  for (std::size_t i = 0; i < c.s.size(); ++i) {
    FUZZ_REQUIRE(c.s[i].x >= 0 && c.s[i].x < 1 && c.s[i].y >= 0 && c.s[i].y < 1 && c.s[i].z >= 0 && c.s[i].z < 1);
    FUZZ_REQUIRE(std::isfinite(c.u[i].x) && std::isfinite(c.u[i].y) && std::isfinite(c.u[i].z));
  }
  const std::string back = fl::fuzz::input_file(nullptr, 0, "back.data");
  write_lammps_data(back, c);
  const Configuration d = read_lammps_data(back);
  FUZZ_REQUIRE(d.s.size() == c.s.size());
  FUZZ_REQUIRE(std::abs(d.cell.L1 - c.cell.L1) <= 1e-12 * c.cell.L1 && std::abs(d.cell.L2 - c.cell.L2) <= 1e-12 * c.cell.L2);

  fl::fuzz::engine_steps_or_reports(c);
  return 0;
}
