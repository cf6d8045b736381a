#pragma once
// The contact law and the pair geometry, written once over a lane type W (lanes.hpp: one double, or
// eight in an AVX-512 register) and instantiated by every loop: the scalar reference and the
// auto-vectorised loop (W = double), the AVX-512 loops (W = F64x8), Engine::contacts() (analysis,
// stress, fabric, p(f)) and the two-grain collision (hertz_contact.cpp). A change to the law made
// here is a change to every kernel.
//
// Geometry (paper Sec. II.B; lees_edwards_cell.hpp): scaled separation ds = s_j - s_i of wrapped
// positions (|ds| < 1.5 per axis), its nearest image ds - round(ds), r_ij = h ds with the cell
// matrix h = [[L1, tilt, 0], [0, L2, 0], [0, 0, L3]]; a pair overlaps when |r_ij|^2 < a^2 = 1.
// The same arithmetic (no fused operation) in the list build and the force loops, so both select
// the same pairs on every instruction set.
//
// Law (paper Eqs. 1-2, hertz_contact.hpp): with d = |r_ij|, n = r_ij / d, h = a - d,
//   F = F_e + F_v = ke h^{3/2} + cv h^{1/4} hdot,   hdot = -(w_ij . n),
// w_ij = u_j - u_i + G r_ij the relative velocity (peculiar + affine), G = diag(e1, e2, e3) + gd e1 e2.
// F is repulsive positive, clamped at >= 0 with Clamp; without Damping the dashpot is skipped.
#include <limits>

#include "granular/simd/lanes.hpp"
#include "granular/model/vec3.hpp"

namespace fl::granular {

// The material's two coefficients (HertzContact::coeffs()).
struct ContactCoeffs {
  double ke = 0, cv = 0;
};

// The cell geometry and velocity gradient seen by the force loop.
struct CellFrame {
  double L1, L2, L3, tilt, e1, e2, e3, gd;
};

// ---------------------------------------------------------------- geometry
// ds - round(ds) for |ds| < 1.5 (positions wrapped into the cell), without a rounding call
template <class W>
inline W nearest_image(W ds) {
  ds = lanes::sub_where(ds > W(0.5), ds, W(1.0));
  return lanes::add_where(ds < W(-0.5), ds, W(1.0));
}

template <class W>
inline W squared_length(W x, W y, W z) { return x * x + y * y + z * z; }

template <class W>
struct Separation {
  W rx, ry, rz;  // r_ij (real units, nearest image)
  W d2;          // |r_ij|^2
};

// r_ij of the scaled differences through any cell shape with L1, L2, L3 and tilt (CellFrame,
// LeesEdwardsCell)
template <class W, class Cell>
inline Separation<W> separation(W dx, W dy, W dz, const Cell& c) {
  dx = nearest_image(dx);
  dy = nearest_image(dy);
  dz = nearest_image(dz);
  const W rx = W(c.L1) * dx + W(c.tilt) * dy, ry = W(c.L2) * dy, rz = W(c.L3) * dz;
  return {rx, ry, rz, squared_length(rx, ry, rz)};
}

// ---------------------------------------------------------------- roots
// How the law takes its four roots: d = sqrt(d^2), 1/d, sqrt(h), h^{1/4} = sqrt(sqrt h). A speed
// choice (pair_forces.hpp: the kernel and the root placement).
template <class W>
struct Distance {
  W d, inv;
};
// Correctly rounded: std::sqrt and division, or vsqrtpd and vdivpd.
struct RoundedRoots {
  template <class W> static Distance<W> distance(W d2) {
    const W d = lanes::sqrt(d2);
    return {d, W(1.0) / d};
  }
  template <class W> static W overlap(W d) { return W(1.0) - d; }
  template <class W> static W sqrt_overlap(W h) { return lanes::sqrt(h); }
  template <class W> static W quarter_root(W sh) { return lanes::sqrt(sh); }
};
#if defined(FL_MULTI_TARGET)
// The same bits with 1/d and h^{1/4} on the FMA ports (exact_roots.hpp), so that the divide/square
// root unit and the FMA ports work side by side (F64x8 only).
struct MixedRoots : RoundedRoots {
  static Distance<lanes::F64x8> distance(lanes::F64x8 d2);
  static lanes::F64x8 quarter_root(lanes::F64x8 sh);
};
// From the 14-bit reciprocal square root estimate and Newton steps r <- r (3/2 - x r^2 / 2) (two:
// ~2^-56): 1/d = r(d^2), d = d^2 r with one residual correction d += r (d^2 - d d) / 2, sqrt(h) =
// h r(h), h^{1/4} = sqrt(h) r(sqrt h). Not correctly rounded: vrsqrt14pd is specified only to
// 2^-14, so the bits may differ between CPU makers (F64x8 only).
struct EstimatedRoots {
  static lanes::F64x8 rsqrt(lanes::F64x8 x);
  static Distance<lanes::F64x8> distance(lanes::F64x8 d2);
  static lanes::F64x8 overlap(lanes::F64x8 d);
  static lanes::F64x8 sqrt_overlap(lanes::F64x8 h);
  static lanes::F64x8 quarter_root(lanes::F64x8 sh);
};
#endif

// ---------------------------------------------------------------- the law
// F from the overlap h, sqrt(h) and wn = w . n = -hdot
template <bool Damping, bool Clamp, class Roots = RoundedRoots, class W>
inline W hertz_force(W h, W sh, W wn, const ContactCoeffs& K) {
  W F = W(K.ke) * h * sh;
  if constexpr (Damping) F = lanes::neg_mul_add(W(K.cv) * Roots::quarter_root(sh), wn, F);
  if constexpr (Clamp) F = lanes::positive_part(F);
  return F;
}

template <class W>
struct ContactForce {
  W F;           // normal force (repulsive positive)
  W nx, ny, nz;  // r_ij / d
  W d, h;        // distance, overlap a - d
};

// The force of pairs at separation r (r.d2 < 1 in every lane that counts; a lane that is no pair
// must hold a harmless d2 such as 0.25) with peculiar velocity difference w0 = u_j - u_i.
template <bool Damping, bool Clamp, class Roots = RoundedRoots, class W>
inline ContactForce<W> normal_force(const Separation<W>& r, W w0x, W w0y, W w0z, const CellFrame& P,
                                    const ContactCoeffs& K) {
  const Distance<W> dist = Roots::distance(r.d2);
  const W h = Roots::overlap(dist.d), sh = Roots::sqrt_overlap(h);
  const W nx = r.rx * dist.inv, ny = r.ry * dist.inv, nz = r.rz * dist.inv;
  W wn = W(0.0);
  if constexpr (Damping) {
    const W wx = lanes::mul_add(W(P.gd), r.ry, lanes::mul_add(W(P.e1), r.rx, w0x));
    const W wy = lanes::mul_add(W(P.e2), r.ry, w0y);
    const W wz = lanes::mul_add(W(P.e3), r.rz, w0z);
    wn = lanes::mul_add(wz, nz, lanes::mul_add(wy, ny, wx * nx));
  }
  return {hertz_force<Damping, Clamp, Roots>(h, sh, wn, K), nx, ny, nz, dist.d, h};
}

// ---------------------------------------------------------------- one pair (W = double)
struct PairContact {
  double rx, ry, rz;  // separation r_ij (real units, minimum image)
  double d;           // |r_ij|
  double nx, ny, nz;  // r_ij / d
  double h;           // overlap a - d (> 0)
  double F;           // normal force (repulsive positive)
};

// The pair (i, j) from scaled positions (wrapped, so |ds| < 1.5) and peculiar velocities; false when
// the grains do not overlap. Inlined into the scalar force loop: branch-light.
template <bool Damping, bool Clamp>
inline bool pair_contact(const Vec3& si, const Vec3& sj, const Vec3& ui, const Vec3& uj, const CellFrame& P,
                         const ContactCoeffs& K, PairContact& c) {
  const Separation<double> r = separation(sj.x - si.x, sj.y - si.y, sj.z - si.z, P);
  if (!(r.d2 < 1.0)) return false;
  const ContactForce<double> f = normal_force<Damping, Clamp>(r, uj.x - ui.x, uj.y - ui.y, uj.z - ui.z, P, K);
  c = {r.rx, r.ry, r.rz, f.d, f.nx, f.ny, f.nz, f.h, f.F};
  return true;
}

// The law for one overlap h >= 0 and its rate hdot (the two-grain collision, the tests).
inline double normal_force(const ContactCoeffs& K, double h, double hdot, bool clamp) {
  return clamp ? hertz_force<true, true>(h, lanes::sqrt(h), -hdot, K) : hertz_force<true, false>(h, lanes::sqrt(h), -hdot, K);
}

#if defined(FL_MULTI_TARGET)
// ---------------------------------------------------------------- the F64x8 root placements
}  // namespace fl::granular
#include "granular/simd/exact_roots.hpp"
namespace fl::granular {
FL_TARGET_AVX512 inline Distance<lanes::F64x8> MixedRoots::distance(lanes::F64x8 d2) {
  const lanes::F64x8 d = lanes::sqrt(d2);
  return {d, exact::reciprocal(d)};
}
FL_TARGET_AVX512 inline lanes::F64x8 MixedRoots::quarter_root(lanes::F64x8 sh) { return exact::sqrt(sh); }

FL_TARGET_AVX512 inline lanes::F64x8 EstimatedRoots::rsqrt(lanes::F64x8 x) {  // 1/sqrt(x), x > 0
  const lanes::F64x8 hx = lanes::F64x8(0.5) * x;
  lanes::F64x8 r = lanes::rsqrt_estimate(x);
  for (int it = 0; it < 2; ++it) r = r * lanes::neg_mul_add(hx, r * r, 1.5);
  return r;
}
FL_TARGET_AVX512 inline Distance<lanes::F64x8> EstimatedRoots::distance(lanes::F64x8 d2) {
  const lanes::F64x8 inv = rsqrt(d2), d = d2 * inv;
  return {lanes::mul_add(lanes::neg_mul_add(d, d, d2), lanes::F64x8(0.5) * inv, d), inv};  // d as accurate as a rounded sqrt
}
// d is an estimate: should it round to 1 or above where d^2 < 1, h is held at >= 0 and the estimates'
// arguments above 0 (rsqrt(0) = inf, and 0 * inf = NaN)
FL_TARGET_AVX512 inline lanes::F64x8 EstimatedRoots::overlap(lanes::F64x8 d) { return lanes::max(lanes::F64x8(1.0) - d, 0.0); }
FL_TARGET_AVX512 inline lanes::F64x8 EstimatedRoots::sqrt_overlap(lanes::F64x8 h) {
  return h * rsqrt(lanes::max(h, std::numeric_limits<double>::min()));
}
FL_TARGET_AVX512 inline lanes::F64x8 EstimatedRoots::quarter_root(lanes::F64x8 sh) {
  return sh * rsqrt(lanes::max(sh, std::numeric_limits<double>::min()));
}
#endif

}  // namespace fl::granular
