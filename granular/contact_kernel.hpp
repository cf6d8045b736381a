#pragma once
// The one contact kernel of the engine: geometry of a pair in the sheared cell, and the normal
// force of the model material (paper Eqs. 1-2, hertz_contact.hpp)
//   F = F_e + F_v = ke h^{3/2} + cv h^{1/4} hdot,   h = a - |r_ij|,   hdot = -(w_ij . n),
// with w_ij = u_j - u_i + G r_ij the relative velocity (peculiar + affine), n = r_ij / |r_ij|.
// The force loop (engine.cpp), the contact list of the analysis (Engine::contacts) and the
// two-grain collision (hertz_contact.cpp) all evaluate the force here.
#include <cmath>

#include "vec3.hpp"

namespace fl::granular {

// F = ke h^{3/2} + cv h^{1/4} hdot, clamped at >= 0 when Clamp; without Damping the dashpot is skipped.
struct ContactCoeffs {
  double ke = 0, cv = 0;
  template <bool Damping, bool Clamp>
  double force(double h, double sh, double hdot) const {  // sh = sqrt(h), which the caller has at hand
    double F = ke * h * sh;
    if constexpr (Damping) F += cv * std::sqrt(sh) * hdot;
    if constexpr (Clamp) F = F > 0 ? F : 0;
    return F;
  }
  double force(double h, double hdot, bool clamp) const {
    const double F = force<true, false>(h, std::sqrt(h), hdot);
    return clamp && F < 0 ? 0.0 : F;
  }
};

// The cell geometry and velocity gradient G = diag(e1, e2, e3) + gd e1 e2 seen by the force loop.
struct CellFrame {
  double L1, L2, L3, tilt, e1, e2, e3, gd;
};

struct PairContact {
  double rx, ry, rz;  // separation r_ij (real units, minimum image)
  double d;           // |r_ij|
  double nx, ny, nz;  // r_ij / d
  double h;           // overlap a - d (> 0)
  double F;           // normal force (repulsive positive)
};

// Evaluates the pair (i, j) from scaled positions (wrapped, so |ds| < 1.5) and peculiar velocities;
// false when the grains do not overlap. Inlined into the force loop: keep it branch-light.
template <bool Damping, bool Clamp>
inline bool pair_contact(const Vec3& si, const Vec3& sj, const Vec3& ui, const Vec3& uj, const CellFrame& P,
                         const ContactCoeffs& K, PairContact& c) {
  double dx = sj.x - si.x, dy = sj.y - si.y, dz = sj.z - si.z;
  // minimum image without a rounding call: |ds| < 1.5 since positions are wrapped every 500 steps
  dx -= double(dx > 0.5) - double(dx < -0.5);
  dy -= double(dy > 0.5) - double(dy < -0.5);
  dz -= double(dz > 0.5) - double(dz < -0.5);
  const double rx = P.L1 * dx + P.tilt * dy, ry = P.L2 * dy, rz = P.L3 * dz;
  const double d2 = rx * rx + ry * ry + rz * rz;
  if (d2 >= 1.0) return false;
  const double d = std::sqrt(d2), inv = 1.0 / d;
  const double h = 1.0 - d, sh = std::sqrt(h);
  const double nx = rx * inv, ny = ry * inv, nz = rz * inv;
  double hdot = 0;
  if constexpr (Damping) {
    const double wx = uj.x - ui.x + P.e1 * rx + P.gd * ry;
    const double wy = uj.y - ui.y + P.e2 * ry;
    const double wz = uj.z - ui.z + P.e3 * rz;
    hdot = -(wx * nx + wy * ny + wz * nz);
  }
  c = {rx, ry, rz, d, nx, ny, nz, h, K.force<Damping, Clamp>(h, sh, hdot)};
  return true;
}

}  // namespace fl::granular
