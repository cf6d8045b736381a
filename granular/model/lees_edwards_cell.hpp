#pragma once
// Periodic cuboid L1 x L2 x L3 with Lees-Edwards simple shear (paper Sec. II.B): the image of
// the cell in the x2 direction is offset along x1 by gamma * L2. Geometrically the cell is the
// triclinic box with lattice vectors a1 = (L1,0,0), a2 = (tilt, L2, 0), a3 = (0,0,L3); the tilt is
// kept in [-L1/2, L1/2] by "flips" (a2 -> a2 -/+ a1, the same lattice), so the minimum image
// below stays correct for any accumulated strain. Positions are stored in scaled coordinates
// s in [0,1)^3, x = h s with h = [[L1, tilt, 0], [0, L2, 0], [0, 0, L3]].
#include <cmath>

#include "granular/model/contact_law.hpp"
#include "granular/model/vec3.hpp"

namespace fl::granular {

struct LeesEdwardsCell {
  double L1 = 1, L2 = 1, L3 = 1;
  double tilt = 0;   // current xy tilt (offset of the x2-image along x1), |tilt| <= L1/2
  long flips = 0;    // number of a1 shifts applied to a2 (+1 each time the tilt passed +L1/2)
  double gamma() const { return (tilt + flips * L1) / L2; }  // total shear strain
  double volume() const { return L1 * L2 * L3; }

  Vec3 to_real(const Vec3& s) const { return {L1 * s.x + tilt * s.y, L2 * s.y, L3 * s.z}; }
  Vec3 to_scaled(const Vec3& r) const {
    const double sy = r.y / L2;
    return {(r.x - tilt * sy) / L1, sy, r.z / L3};
  }
  // Minimum-image separation (real units) of any scaled difference ds: the force loop's pair geometry
  // (contact_law.hpp) after the whole cells are taken off (exact: |ds - trunc(ds)| < 1)
  Vec3 min_image(Vec3 ds) const {
    const Separation<double> r = separation(ds.x - std::trunc(ds.x), ds.y - std::trunc(ds.y), ds.z - std::trunc(ds.z), *this);
    return {r.rx, r.ry, r.rz};
  }
  // Shortest distance between opposite faces (for cutoff checks).
  double min_width() const {
    const double w1 = L1 * L2 / std::sqrt(L2 * L2 + tilt * tilt);
    return std::fmin(w1, std::fmin(L2, L3));
  }
};

// Wrap a scaled coordinate into [0, 1).
inline double wrap01(double s) {
  s -= std::floor(s);
  return s >= 1.0 ? 0.0 : s;
}

}  // namespace fl::granular
