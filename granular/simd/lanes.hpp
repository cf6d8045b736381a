#pragma once
// The lane vocabulary: what the contact law (contact_law.hpp) and the loops around it do to their
// numbers, on one double (the scalar loops and the auto-vectorised `omp simd` loop) or on eight
// (F64x8, AVX-512 registers), as Box2D's b2FloatW. The raw intrinsics of the engine live here only;
// code written over a lane type W reads the same for both.
//
// Rules for F64x8 code (GCC's per-function targets, simd_target.hpp):
//   - the functions below carry the AVX-512 target and are not forced inline, so a generic template
//     (the law) may call them;
//   - a loop that runs F64x8 code is an FL_LANES_AVX512 function (target and `flatten`): everything
//     it calls, the generic templates included, is inlined into it, in its target.
// Arithmetic is not contracted (ISO C++ mode: -ffp-contract=off) except where mul_add says so: one
// rounding on F64x8 (an FMA), two on double. So a law written with mul_add has, per lane type, its
// own deterministic bits.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "granular/simd/simd_target.hpp"

#if defined(FL_MULTI_TARGET)
// GCC 12's AVX-512 intrinsics start from _mm512_undefined_pd(): a known false -Wmaybe-uninitialized
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
#define FL_LANES_AVX512 __attribute__((target("arch=x86-64-v4"), flatten))
#endif

// The vector types pass by value between inlined functions only: their ABI never matters.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace fl::granular::lanes {

// ---------------------------------------------------------------- one double
inline double select(bool m, double a, double b) { return m ? a : b; }
inline double sub_where(bool m, double a, double b) { return m ? a - b : a; }  // a - b where m, else a
inline double add_where(bool m, double a, double b) { return m ? a + b : a; }
inline double mul_add(double a, double b, double c) { return a * b + c; }      // two roundings
inline double neg_mul_add(double a, double b, double c) { return c - a * b; }
inline double sqrt(double x) { return std::sqrt(x); }
inline double positive_part(double x) { return x > 0 ? x : 0.0; }  // a NaN or -0 gives +0

// ---------------------------------------------------------------- packed doubles (GCC vectors)
// Four doubles in one 256-bit value: the packed grain rows {s, 0} / {u, 0} of the gathers. Generic
// vectors (not intrinsics): they compile on every target, to that target's instructions.
typedef double v4d __attribute__((vector_size(32)));
[[gnu::always_inline]] inline v4d load4(const double* p) { v4d v; __builtin_memcpy(&v, p, sizeof v); return v; }
[[gnu::always_inline]] inline void store4(double* p, v4d v) { __builtin_memcpy(p, &v, sizeof v); }
// rows a[0..3] = (x, y, z, -): x, y, z of the four into X, Y, Z
[[gnu::always_inline]] inline void transpose3(const v4d* a, double* X, double* Y, double* Z) {
  const v4d t0 = __builtin_shufflevector(a[0], a[1], 0, 4, 2, 6), t1 = __builtin_shufflevector(a[0], a[1], 1, 5, 3, 7);
  const v4d t2 = __builtin_shufflevector(a[2], a[3], 0, 4, 2, 6), t3 = __builtin_shufflevector(a[2], a[3], 1, 5, 3, 7);
  store4(X, __builtin_shufflevector(t0, t2, 0, 1, 4, 5));
  store4(Y, __builtin_shufflevector(t1, t3, 0, 1, 4, 5));
  store4(Z, __builtin_shufflevector(t0, t2, 2, 3, 6, 7));
}

#if defined(FL_MULTI_TARGET)
// Branch-free in SSE2 registers (the baseline): a where a row mask is all zeros, +0 where all ones.
// (A branch on a grain row's start mispredicts; a select through the integer registers puts two
// transfers on the sums' dependency chains.) Load a mask once, then apply it to every sum.
using RowMask = __m128d;
[[gnu::always_inline]] inline RowMask row_mask(const std::uint64_t* p) {
  return _mm_castsi128_pd(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)));
}
[[gnu::always_inline]] inline double keep_unless(RowMask m, double a) { return _mm_cvtsd_f64(_mm_andnot_pd(m, _mm_set_sd(a))); }

// ---------------------------------------------------------------- eight doubles (AVX-512)
#define FL_LANE FL_TARGET_AVX512 inline
struct M8 {  // a lane mask
  __mmask8 m;
};
struct F64x8 {
  __m512d v;
  F64x8() = default;
  FL_TARGET_AVX512 F64x8(__m512d x) : v(x) {}
  FL_TARGET_AVX512 F64x8(double x) : v(_mm512_set1_pd(x)) {}  // broadcast: constants of the law
};
FL_LANE F64x8 operator+(F64x8 a, F64x8 b) { return _mm512_add_pd(a.v, b.v); }
FL_LANE F64x8 operator-(F64x8 a, F64x8 b) { return _mm512_sub_pd(a.v, b.v); }
FL_LANE F64x8 operator*(F64x8 a, F64x8 b) { return _mm512_mul_pd(a.v, b.v); }
FL_LANE F64x8 operator/(F64x8 a, F64x8 b) { return _mm512_div_pd(a.v, b.v); }
FL_LANE M8 operator<(F64x8 a, F64x8 b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_LT_OQ)}; }
FL_LANE M8 operator>(F64x8 a, F64x8 b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_GT_OQ)}; }
FL_LANE M8 operator<=(F64x8 a, F64x8 b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_LE_OQ)}; }
FL_LANE M8 operator!=(F64x8 a, F64x8 b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_NEQ_UQ)}; }
FL_LANE M8 operator&(M8 a, M8 b) { return {static_cast<__mmask8>(a.m & b.m)}; }
FL_LANE F64x8 select(M8 m, F64x8 a, F64x8 b) { return _mm512_mask_blend_pd(m.m, b.v, a.v); }
FL_LANE F64x8 sub_where(M8 m, F64x8 a, F64x8 b) { return _mm512_mask_sub_pd(a.v, m.m, a.v, b.v); }
FL_LANE F64x8 add_where(M8 m, F64x8 a, F64x8 b) { return _mm512_mask_add_pd(a.v, m.m, a.v, b.v); }
FL_LANE F64x8 mul_add(F64x8 a, F64x8 b, F64x8 c) { return _mm512_fmadd_pd(a.v, b.v, c.v); }       // one rounding
FL_LANE F64x8 neg_mul_add(F64x8 a, F64x8 b, F64x8 c) { return _mm512_fnmadd_pd(a.v, b.v, c.v); }  // c - a b
FL_LANE F64x8 sqrt(F64x8 x) { return _mm512_sqrt_pd(x.v); }
FL_LANE F64x8 max(F64x8 a, F64x8 b) { return _mm512_max_pd(a.v, b.v); }
FL_LANE F64x8 positive_part(F64x8 x) { return _mm512_maskz_mov_pd((x > F64x8(0.0)).m, x.v); }  // NaN, -0 -> +0
FL_LANE F64x8 zero_unless(M8 m, F64x8 x) { return _mm512_maskz_mov_pd(m.m, x.v); }
FL_LANE F64x8 rsqrt_estimate(F64x8 x) { return _mm512_rsqrt14_pd(x.v); }  // 1/sqrt(x) to 2^-14
FL_LANE F64x8 reciprocal_estimate(F64x8 x) { return _mm512_rcp14_pd(x.v); }  // 1/x to 2^-14
// x > 0: the next double up / down (the bits as a 64-bit integer, plus or minus one)
FL_LANE F64x8 next_up(F64x8 y) { return _mm512_castsi512_pd(_mm512_add_epi64(_mm512_castpd_si512(y.v), _mm512_set1_epi64(1))); }
FL_LANE F64x8 next_down(F64x8 y) { return _mm512_castsi512_pd(_mm512_sub_epi64(_mm512_castpd_si512(y.v), _mm512_set1_epi64(1))); }
FL_LANE double reduce_add(F64x8 x) { return _mm512_reduce_add_pd(x.v); }
FL_LANE int count(M8 m) { return __builtin_popcount(m.m); }
FL_LANE M8 first(int n) { return {n >= 8 ? __mmask8(0xFF) : __mmask8((1u << n) - 1)}; }  // lanes 0 .. n-1

FL_LANE F64x8 load(const double* p) { return _mm512_loadu_pd(p); }
FL_LANE F64x8 load(M8 m, const double* p) { return _mm512_maskz_loadu_pd(m.m, p); }  // 0 outside m
FL_LANE void store(double* p, F64x8 x) { _mm512_storeu_pd(p, x.v); }
FL_LANE void store(M8 m, double* p, F64x8 x) { _mm512_mask_storeu_pd(p, m.m, x.v); }
// the lanes of m, in order, to to[0 ..] (eight slots written: the lanes past count(m) are junk).
// Compressed in a register, then stored (the compress-to-memory form is microcoded on some AMD cores).
FL_LANE void compress_store(M8 m, F64x8 x, double* to) { _mm512_storeu_pd(to, _mm512_maskz_compress_pd(m.m, x.v)); }
FL_LANE void compress_store(M8 m, const int* from8, int* to) {
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(to),
                      _mm256_maskz_compress_epi32(m.m, _mm256_maskz_loadu_epi32(m.m, from8)));  // only m's lanes read
}
// eight ints from p (0 outside m); the lanes where they exceed k
FL_LANE M8 greater_than(M8 m, const int* p, int k) {
  return {_mm256_mask_cmpgt_epi32_mask(m.m, _mm256_maskz_loadu_epi32(m.m, p), _mm256_set1_epi32(k))};
}

// Eight entries' row differences rows[J] - rows[I] (offset 0: the positions, 4: the velocities, of
// the packed rows {s, 0, u, 0}) as x, y, z vectors in registers: two entries per 512-bit register,
// then an 8 x 4 transpose (four unpacks, three two-source permutes).
struct Rows8 {
  F64x8 x, y, z;
};
FL_LANE __m512d two_rows(const double* rows, int a, int b, int off) {  // (row a | row b)
  return _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_load_pd(rows + 8 * std::size_t(a) + off)),
                            _mm256_load_pd(rows + 8 * std::size_t(b) + off), 1);
}
FL_LANE Rows8 row_differences(const double* rows, const int* I, const int* J, int off) {
  const __m512d t0 = _mm512_sub_pd(two_rows(rows, J[0], J[4], off), two_rows(rows, I[0], I[4], off));  // (e0 | e4)
  const __m512d t1 = _mm512_sub_pd(two_rows(rows, J[1], J[5], off), two_rows(rows, I[1], I[5], off));
  const __m512d t2 = _mm512_sub_pd(two_rows(rows, J[2], J[6], off), two_rows(rows, I[2], I[6], off));
  const __m512d t3 = _mm512_sub_pd(two_rows(rows, J[3], J[7], off), two_rows(rows, I[3], I[7], off));
  const __m512d u0 = _mm512_unpacklo_pd(t0, t1), u1 = _mm512_unpackhi_pd(t0, t1);  // x z pairs, y w pairs
  const __m512d u2 = _mm512_unpacklo_pd(t2, t3), u3 = _mm512_unpackhi_pd(t2, t3);
  const __m512i lo = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13), hi = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  return {_mm512_permutex2var_pd(u0, lo, u2), _mm512_permutex2var_pd(u1, lo, u3), _mm512_permutex2var_pd(u0, hi, u2)};
}

// The row masks of entries 0 .. n of a list sorted by owner (is[n] a sentinel, readable to n + 16):
// all ones where an owner's row starts (fresh) and where it goes on past the entry (cont), 16
// entries per vector compare.
FL_LANE void row_masks(const int* is, int n, std::uint64_t* fresh, std::uint64_t* cont) {
  __m512i before = _mm512_set1_epi32(-1);  // no owner: entry 0 starts a row
  for (int e = 0; e < n; e += 16) {
    const __m512i cur = _mm512_loadu_si512(is + e), next = _mm512_loadu_si512(is + e + 1);
    const __mmask16 f = _mm512_cmpneq_epi32_mask(cur, _mm512_alignr_epi32(cur, before, 15));
    const __mmask16 c = _mm512_cmpeq_epi32_mask(cur, next);
    _mm512_storeu_si512(fresh + e, _mm512_movm_epi64(static_cast<__mmask8>(f)));
    _mm512_storeu_si512(fresh + e + 8, _mm512_movm_epi64(static_cast<__mmask8>(f >> 8)));
    _mm512_storeu_si512(cont + e, _mm512_movm_epi64(static_cast<__mmask8>(c)));
    _mm512_storeu_si512(cont + e + 8, _mm512_movm_epi64(static_cast<__mmask8>(c >> 8)));
    before = cur;
  }
}
#undef FL_LANE
#endif

}  // namespace fl::granular::lanes

#pragma GCC diagnostic pop
