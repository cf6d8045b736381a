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
#include "simd_target.hpp"

#if defined(FL_MULTI_TARGET)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop

namespace fl::granular::exact {

FL_TARGET_AVX512 [[gnu::always_inline]] inline __m512d next_up(__m512d y) {  // y > 0: the next double
  return _mm512_castsi512_pd(_mm512_add_epi64(_mm512_castpd_si512(y), _mm512_set1_epi64(1)));
}
FL_TARGET_AVX512 [[gnu::always_inline]] inline __m512d next_down(__m512d y) {  // y > 0: the previous double
  return _mm512_castsi512_pd(_mm512_sub_epi64(_mm512_castpd_si512(y), _mm512_set1_epi64(1)));
}

// y within one ulp of sqrt(x) -> the correctly rounded sqrt(x)
FL_TARGET_AVX512 [[gnu::always_inline]] inline __m512d round_sqrt(__m512d x, __m512d y) {
  const __m512d res = _mm512_fnmadd_pd(y, y, x);  // x - y^2
  const __m512d up = next_up(y), dn = next_down(y);
  const __mmask8 go_up = _mm512_cmp_pd_mask(res, _mm512_mul_pd(y, _mm512_sub_pd(up, y)), _CMP_GT_OQ);
  const __mmask8 go_dn = _mm512_cmp_pd_mask(res, _mm512_mul_pd(y, _mm512_sub_pd(dn, y)), _CMP_LE_OQ);
  return _mm512_mask_blend_pd(go_dn, _mm512_mask_blend_pd(go_up, y, up), dn);
}

// sqrt(x) within one ulp (< 0.75), from r0 ~ 1/sqrt(x) with |rel. error| <= 2^-14
FL_TARGET_AVX512 [[gnu::always_inline]] inline __m512d faithful_sqrt(__m512d x, __m512d r0) {
  const __m512d half = _mm512_set1_pd(0.5);
  const __m512d r = _mm512_mul_pd(r0, _mm512_fnmadd_pd(_mm512_mul_pd(half, x), _mm512_mul_pd(r0, r0), _mm512_set1_pd(1.5)));
  const __m512d y = _mm512_mul_pd(x, r);
  return _mm512_fmadd_pd(_mm512_fnmadd_pd(y, y, x), _mm512_mul_pd(half, r), y);
}
// sqrt(x) rounded to nearest, as vsqrtpd
FL_TARGET_AVX512 [[gnu::always_inline]] inline __m512d sqrt(__m512d x, __m512d r0) {
  const __m512d y = round_sqrt(x, faithful_sqrt(x, r0));
  return _mm512_maskz_mov_pd(_mm512_cmp_pd_mask(x, _mm512_setzero_pd(), _CMP_NEQ_UQ), y);  // sqrt(0): the estimate is inf
}
FL_TARGET_AVX512 [[gnu::always_inline]] inline __m512d sqrt(__m512d x) { return sqrt(x, _mm512_rsqrt14_pd(x)); }

// 1/d within one ulp (< 0.6), from q0 ~ 1/d with |rel. error| <= 2^-14: two Newton steps
FL_TARGET_AVX512 [[gnu::always_inline]] inline __m512d faithful_reciprocal(__m512d d, __m512d q0) {
  const __m512d one = _mm512_set1_pd(1.0);
  const __m512d q = _mm512_fmadd_pd(q0, _mm512_fnmadd_pd(q0, d, one), q0);
  return _mm512_fmadd_pd(q, _mm512_fnmadd_pd(q, d, one), q);
}
// 1/d rounded to nearest, as vdivpd
FL_TARGET_AVX512 [[gnu::always_inline]] inline __m512d reciprocal(__m512d d, __m512d q0) {
  const __m512d q = faithful_reciprocal(d, q0);
  const __m512d e = _mm512_fnmadd_pd(q, d, _mm512_set1_pd(1.0));  // 1 - q d
  const __m512d hd = _mm512_mul_pd(_mm512_set1_pd(0.5), d), up = next_up(q), dn = next_down(q);
  const __mmask8 go_up = _mm512_cmp_pd_mask(e, _mm512_mul_pd(hd, _mm512_sub_pd(up, q)), _CMP_GT_OQ);
  const __mmask8 go_dn = _mm512_cmp_pd_mask(e, _mm512_mul_pd(hd, _mm512_sub_pd(dn, q)), _CMP_LT_OQ);
  return _mm512_mask_blend_pd(go_dn, _mm512_mask_blend_pd(go_up, q, up), dn);
}
FL_TARGET_AVX512 [[gnu::always_inline]] inline __m512d reciprocal(__m512d d) { return reciprocal(d, _mm512_rcp14_pd(d)); }

}  // namespace fl::granular::exact
#endif
