#pragma once
// Correctly rounded square root and reciprocal of eight doubles from the AVX-512 estimates
// (vrsqrt14pd, vrcp14pd) and fused multiply-adds: the bits of vsqrtpd and vdivpd (IEEE 754 rounds
// both to nearest), on any CPU - the estimates' specified 2^-14 is all they assume.
//
// Why: on Intel cores the 512-bit divide/square-root unit takes ~16 cycles per instruction, and the
// contact force needs three square roots and a division (pair_forces.cpp): that unit, not the FMA
// ports, bounds the force stage there (docs/performance.md). Computing some of them on the FMA
// ports lets the two work side by side, with the same bits.
//
// sqrt: r ~ 1/sqrt(x) from the estimate and one Newton step (|rel. error| <= 1.5 (2^-14)^2 = 2^-27.4),
// y = x r and one Heron step y += r (x - y^2) / 2 (error < 0.75 ulp), then the rounding decision:
// with y = k u (u = ulp y), x - y^2 is a multiple of u^2, so
//   sqrt(x) > y + u/2  <=>  x - y^2 > y (succ y - y),     sqrt(x) < y - u'/2  <=>  x - y^2 <= -y (y - pred y)
// (u' = y - pred y: u/2 when y is a power of two), compared on the FMA's rounded residual (rounding
// is monotone and the thresholds are representable, so the comparisons are exact); a square root is
// never exactly a midpoint.
// 1/d: q from the estimate and two Newton steps q += q (1 - q d) (2^-14 -> 2^-28 -> error < 0.6 ulp;
// the decision below holds up to ~2^-26.7 after the first step), then the decision on e = 1 - q d:
//   1/d > q + w/2  <=>  e > d (succ q - q)/2,     1/d < q - w'/2  <=>  e < -d (q - pred q)/2.
// tests/test_exact_roots.cpp checks both against the hardware on inputs built to lie next to the
// rounding midpoints, with the estimates perturbed anywhere within their specified error.
// Inputs: finite, x >= 0 and d > 0 normal (sqrt(0) = 0 is kept; subnormals are not handled).
#include "granular/simd/lanes.hpp"

#if defined(FL_MULTI_TARGET)
namespace fl::granular::exact {

using lanes::F64x8;
#define FL_ROOT FL_TARGET_AVX512 inline

// y within one ulp of sqrt(x) -> the correctly rounded sqrt(x)
FL_ROOT F64x8 round_sqrt(F64x8 x, F64x8 y) {
  const F64x8 res = lanes::neg_mul_add(y, y, x);  // x - y^2, one rounding
  const F64x8 up = lanes::next_up(y), dn = lanes::next_down(y);
  const F64x8 r = lanes::select(res > y * (up - y), up, y);
  return lanes::select(res <= y * (dn - y), dn, r);
}

// sqrt(x) within one ulp (< 0.75), from r0 ~ 1/sqrt(x) with |rel. error| <= 2^-14
FL_ROOT F64x8 faithful_sqrt(F64x8 x, F64x8 r0) {
  const F64x8 half = 0.5;
  const F64x8 r = r0 * lanes::neg_mul_add(half * x, r0 * r0, 1.5);
  const F64x8 y = x * r;
  return lanes::mul_add(lanes::neg_mul_add(y, y, x), half * r, y);
}
// sqrt(x) rounded to nearest, as vsqrtpd
FL_ROOT F64x8 sqrt(F64x8 x, F64x8 r0) {
  return lanes::zero_unless(x != 0.0, round_sqrt(x, faithful_sqrt(x, r0)));  // sqrt(0): the estimate is inf
}
FL_ROOT F64x8 sqrt(F64x8 x) { return sqrt(x, lanes::rsqrt_estimate(x)); }

// 1/d within one ulp (< 0.6), from q0 ~ 1/d with |rel. error| <= 2^-14: two Newton steps
FL_ROOT F64x8 faithful_reciprocal(F64x8 d, F64x8 q0) {
  const F64x8 q = lanes::mul_add(q0, lanes::neg_mul_add(q0, d, 1.0), q0);
  return lanes::mul_add(q, lanes::neg_mul_add(q, d, 1.0), q);
}
// 1/d rounded to nearest, as vdivpd
FL_ROOT F64x8 reciprocal(F64x8 d, F64x8 q0) {
  const F64x8 q = faithful_reciprocal(d, q0);
  const F64x8 e = lanes::neg_mul_add(q, d, 1.0);  // 1 - q d
  const F64x8 hd = F64x8(0.5) * d, up = lanes::next_up(q), dn = lanes::next_down(q);
  const F64x8 r = lanes::select(e > hd * (up - q), up, q);
  return lanes::select(e < hd * (dn - q), dn, r);
}
FL_ROOT F64x8 reciprocal(F64x8 d) { return reciprocal(d, lanes::reciprocal_estimate(d)); }

#undef FL_ROOT
}  // namespace fl::granular::exact
#endif
