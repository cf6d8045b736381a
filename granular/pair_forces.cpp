#include "pair_forces.hpp"

#include "simd_target.hpp"

#include <algorithm>

#include "avx512_image.hpp"
#include "exact_roots.hpp"
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace fl::granular {

PairKernel auto_pair_kernel(SimdTarget t) { return t == SimdTarget::Avx512 ? PairKernel::Simd : PairKernel::Scalar; }

PairKernel pair_kernel_named(const std::string& s, SimdTarget t) {
  if (s == "scalar") return PairKernel::Scalar;
  if (s == "simd") return PairKernel::Simd;
  if (s == "simd-rsqrt") {
    // its loop exists only where the AVX-512 loops were compiled and the run uses them
#if defined(FL_MULTI_TARGET)
    const bool available = t == SimdTarget::Avx512;
#else
    const bool available = false;
#endif
    if (!available)
      throw std::invalid_argument(std::string("the force loop simd-rsqrt needs the AVX-512 loops; this run's are ") +
                                  to_string(t) + " (the CPU, the build or the chosen instruction set)");
    return PairKernel::SimdRsqrt;
  }
  if (s == "auto") return auto_pair_kernel(t);
  throw std::invalid_argument("the force loop must be 'auto', 'scalar', 'simd' or 'simd-rsqrt', got '" + s + "'");
}

RootPlacement auto_root_placement() {
#if defined(FL_MULTI_TARGET)
  return __builtin_cpu_is("intel") ? RootPlacement::Mixed : RootPlacement::Divider;
#else
  return RootPlacement::Divider;
#endif
}

RootPlacement root_placement_named(const std::string& s) {
  if (s == "divider") return RootPlacement::Divider;
  if (s == "mixed") return RootPlacement::Mixed;
  if (s != "auto") throw std::invalid_argument("the root placement must be 'auto', 'divider' or 'mixed', got '" + s + "'");
  return auto_root_placement();
}
const char* to_string(RootPlacement r) { return r == RootPlacement::Mixed ? "mixed" : "divider"; }
const char* to_string(PairKernel k) {
  return k == PairKernel::SimdRsqrt ? "simd-rsqrt" : k == PairKernel::Simd ? "simd" : "scalar";
}

namespace {

inline void add_force(const PairLoop& L, int j, double fx, double fy, double fz) {
  if (j < L.jsplit) {
    Vec3& fj = L.f[j];
    fj.x += fx; fj.y += fy; fj.z += fz;
  } else {
    L.foreign->push_back({j, fx, fy, fz});
  }
}

// ---------------------------------------------------------------- scalar reference
template <bool Damping, bool Clamp, bool Full>
void scalar_loop(const PairLoop& L, double* S) {
  double sxx = 0, syy = 0, szz = 0, sxy = 0, sxz = 0, syz = 0, ncont = 0;
  for (int i = L.i0; i < L.i1; ++i) {
    const Vec3 si = L.s[i], ui = L.u[i];
    double fix = 0, fiy = 0, fiz = 0;
    for (std::size_t k = L.start[i]; k < L.start[i + 1]; ++k) {
      const int j = L.nb[k];
      PairContact c;
      if (!pair_contact<Damping, Clamp>(si, L.s[j], ui, L.u[j], L.frame, L.coeffs, c)) continue;
      ncont += 1;
      const double fx = c.F * c.nx, fy = c.F * c.ny, fz = c.F * c.nz;
      fix -= fx; fiy -= fy; fiz -= fz;
      add_force(L, j, fx, fy, fz);
      const double Fd = c.F * c.d;
      syy += Fd * c.ny * c.ny;
      if constexpr (Full) {
        sxx += Fd * c.nx * c.nx; szz += Fd * c.nz * c.nz;
        sxy += Fd * c.nx * c.ny; sxz += Fd * c.nx * c.nz; syz += Fd * c.ny * c.nz;
      }
    }
    L.f[i].x += fix; L.f[i].y += fiy; L.f[i].z += fiz;
  }
  S[0] += sxx; S[1] += syy; S[2] += szz; S[3] += sxy; S[4] += sxz; S[5] += syz; S[6] += ncont;
}

// ---------------------------------------------------------------- vectorised
// Over the flattened list (a grain has only ~4-5 neighbours in the half list: too few to fill vector
// lanes grain by grain), in blocks of B entries:
//   1. gather: each entry's row differences r_j - r_i of the packed rows {s, 0, u, 0} (two 4-wide
//      loads per grain instead of six scalar ones), transposed 4 x 4 into the block's SoA arrays;
//   2. force: branch-free over the block (omp simd on contiguous arrays: a lane out of contact is
//      evaluated at a harmless distance and its force masked to 0), forces into fbx/fby/fbz and
//      the stress sums as lane reductions;
//   3. scatter, grain by grain (f_i -= F n, f_j += F n).
// Compiled for AVX-512, AVX2+FMA and the baseline, picked at run time (simd_target.hpp).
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

// The buffers of one chunk of entries (ChunkBuffers::at(e) for the chunk's e-th entry).
struct ChunkBuffers {
  double *fx, *fy, *fz, *rx, *ry, *rz;
};

#if defined(FL_MULTI_TARGET)
// The force stage of one block with the three square roots and the division replaced by the AVX-512
// reciprocal square root (vrsqrt14pd, 14 bits) and Newton steps r <- r (3/2 - x r^2 / 2) (two: ~2^-56):
// 1/d = r(d^2), d = d^2 r with one residual correction d += r (d^2 - d d) / 2 (an FMA residual: d as
// accurate as a rounded square root, so h = 1 - d loses no more than with sqrt), sqrt(h) = h r(h),
// h^{1/4} = sqrt(h) r(sqrt(h)). On CPUs whose 512-bit divide/square-root unit is slow (docs/performance.md).
// vrsqrt14pd is specified only to 2^-14: its bits, and so the run's, may differ between CPU makers.
FL_TARGET_AVX512 [[gnu::always_inline]] inline __m512d rsqrt(__m512d x) {  // 1/sqrt(x), x > 0
  const __m512d hx = _mm512_mul_pd(_mm512_set1_pd(0.5), x), three_halves = _mm512_set1_pd(1.5);
  __m512d r = _mm512_rsqrt14_pd(x);
  for (int it = 0; it < 2; ++it) r = _mm512_mul_pd(r, _mm512_fnmadd_pd(hx, _mm512_mul_pd(r, r), three_halves));
  return r;
}
FL_TARGET_AVX512 [[gnu::always_inline]] inline __m512d norm2(__m512d rx, __m512d ry, __m512d rz) {
  return _mm512_fmadd_pd(rx, rx, _mm512_fmadd_pd(ry, ry, _mm512_mul_pd(rz, rz)));
}
// |r|^2 as each loop's twin over every entry computes it, so that a contact is selected and evaluated
// with the full loop's bits: force_block_rsqrt's norm2, or simd_loop's sum with the fused
// multiply-adds GCC 12 chose there, written out
template <bool Rsqrt>
FL_TARGET_AVX512 [[gnu::always_inline]] inline __m512d contact_d2(__m512d rx, __m512d ry, __m512d rz) {
  if constexpr (Rsqrt) return norm2(rx, ry, rz);
  return _mm512_fmadd_pd(rz, rz, _mm512_fmadd_pd(rx, rx, _mm512_mul_pd(ry, ry)));
}
// r = h ds of eight scaled differences ds (their minimum image through the cell), and |r|^2
struct Separation8 { __m512d rx, ry, rz, d2; };
FL_TARGET_AVX512 [[gnu::always_inline]] inline Separation8 separation(__m512d dx, __m512d dy, __m512d dz, const CellFrame& P) {
  dx = min_image(dx); dy = min_image(dy); dz = min_image(dz);
  const __m512d rx = _mm512_fmadd_pd(_mm512_set1_pd(P.L1), dx, _mm512_mul_pd(_mm512_set1_pd(P.tilt), dy));
  const __m512d ry = _mm512_mul_pd(_mm512_set1_pd(P.L2), dy), rz = _mm512_mul_pd(_mm512_set1_pd(P.L3), dz);
  return {rx, ry, rz, norm2(rx, ry, rz)};
}
// The force F and normal n of eight pairs from r, x = |r|^2 (or a harmless 0.25 in a lane that is no
// pair) and, with Damping, the peculiar velocity difference w0 = u_j - u_i: the equations above.
struct Force8 { __m512d F, nx, ny, nz; };
template <bool Damping, bool Clamp>
FL_TARGET_AVX512 [[gnu::always_inline]] inline Force8 rsqrt_force(__m512d rx, __m512d ry, __m512d rz, __m512d x, __m512d w0x,
                                                                  __m512d w0y, __m512d w0z, const CellFrame& P, double ke,
                                                                  double cv) {
  const __m512d one = _mm512_set1_pd(1.0), half = _mm512_set1_pd(0.5);
  const __m512d inv = rsqrt(x);
  __m512d d = _mm512_mul_pd(x, inv);
  d = _mm512_fmadd_pd(_mm512_fnmadd_pd(d, d, x), _mm512_mul_pd(half, inv), d);
  // d is an estimate, not a correctly rounded sqrt: should it round to 1 or above where d^2 < 1, h is
  // held at >= 0 and the estimates' arguments above 0 (rsqrt(0) = inf, and 0 * inf = NaN)
  const __m512d tiny = _mm512_set1_pd(std::numeric_limits<double>::min()), zero = _mm512_setzero_pd();
  const __m512d h = _mm512_max_pd(_mm512_sub_pd(one, d), zero), sh = _mm512_mul_pd(h, rsqrt(_mm512_max_pd(h, tiny)));
  const __m512d nx = _mm512_mul_pd(rx, inv), ny = _mm512_mul_pd(ry, inv), nz = _mm512_mul_pd(rz, inv);
  __m512d F = _mm512_mul_pd(_mm512_mul_pd(_mm512_set1_pd(ke), h), sh);
  if constexpr (Damping) {
    const __m512d q = _mm512_mul_pd(sh, rsqrt(_mm512_max_pd(sh, tiny)));  // h^{1/4}
    const __m512d wx = _mm512_add_pd(_mm512_add_pd(w0x, _mm512_mul_pd(_mm512_set1_pd(P.e1), rx)), _mm512_mul_pd(_mm512_set1_pd(P.gd), ry));
    const __m512d wy = _mm512_add_pd(w0y, _mm512_mul_pd(_mm512_set1_pd(P.e2), ry));
    const __m512d wz = _mm512_add_pd(w0z, _mm512_mul_pd(_mm512_set1_pd(P.e3), rz));
    const __m512d wn = _mm512_fmadd_pd(wx, nx, _mm512_fmadd_pd(wy, ny, _mm512_mul_pd(wz, nz)));
    F = _mm512_fnmadd_pd(_mm512_mul_pd(_mm512_set1_pd(cv), q), wn, F);
  }
  if constexpr (Clamp) F = _mm512_max_pd(F, zero);
  return {F, nx, ny, nz};
}
// The same from x = |r|^2 (contact_d2<false>) with simd_loop's arithmetic, operation for operation
// (the fused multiply-adds GCC 12 chose there written out, so that the bits are its); with mixed, 1/d
// and sqrt(sqrt h) on the FMA ports (exact_roots.hpp: the same bits). Measured on the Intel VM, any
// one or two of the four roots there gave the same gain (docs/performance.md); all four were slower.
template <bool Damping, bool Clamp>
FL_TARGET_AVX512 [[gnu::always_inline]] inline Force8 exact_force(__m512d rx, __m512d ry, __m512d rz, __m512d x, __m512d w0x,
                                                                  __m512d w0y, __m512d w0z, const CellFrame& P, double ke,
                                                                  double cv, bool mixed) {
  const __m512d one = _mm512_set1_pd(1.0);
  const __m512d d = _mm512_sqrt_pd(x);
  const __m512d inv = mixed ? exact::reciprocal(d) : _mm512_div_pd(one, d);
  const __m512d h = _mm512_sub_pd(one, d);
  const __m512d sh = _mm512_sqrt_pd(h);
  const __m512d nx = _mm512_mul_pd(rx, inv), ny = _mm512_mul_pd(ry, inv), nz = _mm512_mul_pd(rz, inv);
  const __m512d keh = _mm512_mul_pd(_mm512_set1_pd(ke), h);
  __m512d F = _mm512_mul_pd(keh, sh);
  if constexpr (Damping) {
    const __m512d wx = _mm512_fmadd_pd(_mm512_set1_pd(P.gd), ry, _mm512_fmadd_pd(_mm512_set1_pd(P.e1), rx, w0x));
    const __m512d wy = _mm512_fmadd_pd(_mm512_set1_pd(P.e2), ry, w0y);
    const __m512d wz = _mm512_fmadd_pd(_mm512_set1_pd(P.e3), rz, w0z);
    const __m512d cq = _mm512_mul_pd(_mm512_set1_pd(cv), mixed ? exact::sqrt(sh) : _mm512_sqrt_pd(sh));
    // w.n: GCC 12 contracted the two loops' sums differently (wy ny first with the clamp)
    if constexpr (Clamp) {
      const __m512d wn = _mm512_fmadd_pd(wz, nz, _mm512_fmadd_pd(wx, nx, _mm512_mul_pd(wy, ny)));
      F = _mm512_fmsub_pd(keh, sh, _mm512_mul_pd(wn, cq));
    } else {
      F = _mm512_fnmadd_pd(cq, _mm512_fmadd_pd(wz, nz, _mm512_fmadd_pd(wy, ny, _mm512_mul_pd(wx, nx))), F);
    }
  }
  if constexpr (Clamp) F = _mm512_max_pd(F, _mm512_setzero_pd());  // F > 0 ? F : 0 (a NaN or -0 gives +0)
  return {F, nx, ny, nz};
}
template <bool Damping, bool Clamp>
FL_TARGET_AVX512 void force_block_rsqrt(const double* DX, const double* DY, const double* DZ, const double* WX,
                                        const double* WY, const double* WZ, int m, const CellFrame& P, double ke,
                                        double cv, double* fx, double* fy, double* fz, double* ox, double* oy,
                                        double* oz, double& nc) {
  const __m512d one = _mm512_set1_pd(1.0), quarter = _mm512_set1_pd(0.25);
  __m512d cnt = _mm512_setzero_pd();
  for (int l = 0; l < m; l += 8) {
    const __mmask8 live = m - l >= 8 ? __mmask8(0xFF) : __mmask8((1u << (m - l)) - 1);
    const Separation8 r = separation(_mm512_maskz_load_pd(live, DX + l), _mm512_maskz_load_pd(live, DY + l),
                                     _mm512_maskz_load_pd(live, DZ + l), P);
    const __mmask8 in = _mm512_mask_cmp_pd_mask(live, r.d2, one, _CMP_LT_OQ);
    const __m512d x = _mm512_mask_blend_pd(in, quarter, r.d2);  // a lane out of contact: a harmless distance
    __m512d w0x = _mm512_setzero_pd(), w0y = w0x, w0z = w0x;
    if constexpr (Damping) {
      w0x = _mm512_maskz_load_pd(live, WX + l); w0y = _mm512_maskz_load_pd(live, WY + l); w0z = _mm512_maskz_load_pd(live, WZ + l);
    }
    const Force8 c = rsqrt_force<Damping, Clamp>(r.rx, r.ry, r.rz, x, w0x, w0y, w0z, P, ke, cv);
    const __m512d F = _mm512_maskz_mov_pd(in, c.F);
    _mm512_mask_storeu_pd(fx + l, live, _mm512_mul_pd(F, c.nx));
    _mm512_mask_storeu_pd(fy + l, live, _mm512_mul_pd(F, c.ny));
    _mm512_mask_storeu_pd(fz + l, live, _mm512_mul_pd(F, c.nz));
    _mm512_mask_storeu_pd(ox + l, live, r.rx);
    _mm512_mask_storeu_pd(oy + l, live, r.ry);
    _mm512_mask_storeu_pd(oz + l, live, r.rz);
    cnt = _mm512_mask_add_pd(cnt, in, cnt, one);
  }
  nc += _mm512_reduce_add_pd(cnt);  // an integer count: exact in any lane order
}
#endif

// The end ib > ia of a chunk of grains from ia: as many as fit in `limit` list entries, at least one
inline int chunk_end(const std::size_t* start, int ia, int i1, std::size_t limit) {
  int ib = ia + 1;
  while (ib < i1 && start[ib + 1] - start[ia] <= limit) ++ib;
  return ib;
}

#if defined(FL_MULTI_TARGET)
// ---------------------------------------------------------------- AVX-512: contacts compacted
// About half the entries of the half list are out of contact (the skin: at the sheared N = 4000
// state 8687 contacts of 16983 entries). Here each block's entries are first reduced to their
// separations r and d^2 < 1, the lanes in contact compressed (vcompresspd into a register, then a
// plain store: the compress-to-memory form is microcoded on some AMD cores) into the chunk's contact
// arrays, and only those get their velocity rows, the square roots and the scatter. Per contact the
// arithmetic is the full loop's, and an entry out of contact added exact zeros there, so the bits
// are the same.
constexpr std::size_t kCompactChunk = 256;

struct CompactBuffers {
  double *rx, *ry, *rz, *wx, *wy, *wz;  // per contact: the separation r, and the force F n
  int* i;                               // the contact's grain i (one slot more: the scatter's sentinel)
  int* j;                               // and its neighbour j
};

FL_TARGET_AVX512 [[gnu::always_inline]] inline void compress8(__mmask8 m, __m512d v, double* to) {
  _mm512_storeu_pd(to, _mm512_maskz_compress_pd(m, v));
}

// Eight entries' row differences rows[J] - rows[I] (off 0: the positions, 4: the velocities) as
// x, y, z vectors, in registers: two entries per 512-bit register, then an 8 x 4 transpose (four
// unpacks, three two-source permutes). The same subtractions as simd_loop's.
struct Diff8 { __m512d x, y, z; };
FL_TARGET_AVX512 [[gnu::always_inline]] inline __m512d two_rows(const double* rows, int a, int b, int off) {  // (row a | row b)
  return _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_load_pd(rows + 8 * std::size_t(a) + off)),
                            _mm256_load_pd(rows + 8 * std::size_t(b) + off), 1);
}
FL_TARGET_AVX512 [[gnu::always_inline]] inline Diff8 row_differences(const double* rows, const int* I, const int* J, int off) {
  const __m512d t0 = _mm512_sub_pd(two_rows(rows, J[0], J[4], off), two_rows(rows, I[0], I[4], off));  // (e0 | e4)
  const __m512d t1 = _mm512_sub_pd(two_rows(rows, J[1], J[5], off), two_rows(rows, I[1], I[5], off));
  const __m512d t2 = _mm512_sub_pd(two_rows(rows, J[2], J[6], off), two_rows(rows, I[2], I[6], off));
  const __m512d t3 = _mm512_sub_pd(two_rows(rows, J[3], J[7], off), two_rows(rows, I[3], I[7], off));
  const __m512d u0 = _mm512_unpacklo_pd(t0, t1), u1 = _mm512_unpackhi_pd(t0, t1);  // x z pairs, y w pairs
  const __m512d u2 = _mm512_unpacklo_pd(t2, t3), u3 = _mm512_unpackhi_pd(t2, t3);
  const __m512i lo = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13), hi = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  return {_mm512_permutex2var_pd(u0, lo, u2), _mm512_permutex2var_pd(u1, lo, u3), _mm512_permutex2var_pd(u0, hi, u2)};
}

// Eight entries (I, J; live lanes) to the contacts among them, appended at n: their separations r,
// the lanes with d^2 < 1 (contact_d2: the force stage recomputes it from r) compressed. Returns the
// new count.
template <bool Rsqrt>
FL_TARGET_AVX512 [[gnu::always_inline]] inline int select8(const double* rows, const int* I, const int* J, __mmask8 live,
                                                            const CellFrame& P, const CompactBuffers& c, int n) {
  const Diff8 ds = row_differences(rows, I, J, 0);
  const Separation8 r = separation(ds.x, ds.y, ds.z, P);
  const __mmask8 in = _mm512_mask_cmp_pd_mask(live, contact_d2<Rsqrt>(r.rx, r.ry, r.rz), _mm512_set1_pd(1.0), _CMP_LT_OQ);
  compress8(in, r.rx, c.rx + n);
  compress8(in, r.ry, c.ry + n);
  compress8(in, r.rz, c.rz + n);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(c.i + n), _mm256_maskz_compress_epi32(in, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(I))));
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(c.j + n), _mm256_maskz_compress_epi32(in, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(J))));
  return n + __builtin_popcount(in);
}

// The force F n of contacts 0 .. n (every one with d^2 < 1) into c.wx, c.wy, c.wz, with the
// velocity rows of the contacts' grains (the indices past n: a valid grain).
template <bool Damping, bool Clamp, bool Rsqrt>
FL_TARGET_AVX512 [[gnu::always_inline]] inline void contact_forces(const CompactBuffers& c, int n, const double* rows,
                                                                   const CellFrame& P, double ke, double cv, RootPlacement roots) {
  const double* __restrict cx = c.rx; const double* __restrict cy = c.ry; const double* __restrict cz = c.rz;
  double* __restrict wxs = c.wx; double* __restrict wys = c.wy; double* __restrict wzs = c.wz;
  const bool mixed = roots == RootPlacement::Mixed;
  for (int l = 0; l < n; l += 8) {  // the lanes past n compute junk into the buffers' padding
    const __m512d rx = _mm512_loadu_pd(cx + l), ry = _mm512_loadu_pd(cy + l), rz = _mm512_loadu_pd(cz + l);
    const __mmask8 live = n - l >= 8 ? __mmask8(0xFF) : __mmask8((1u << (n - l)) - 1);
    const __m512d x = _mm512_mask_blend_pd(live, _mm512_set1_pd(0.25), contact_d2<Rsqrt>(rx, ry, rz));  // past n: no root of 0
    __m512d w0x = _mm512_setzero_pd(), w0y = w0x, w0z = w0x;
    if constexpr (Damping) {
      const Diff8 w = row_differences(rows, c.i + l, c.j + l, 4);  // u_j - u_i
      w0x = w.x; w0y = w.y; w0z = w.z;
    }
    Force8 f;
    if constexpr (Rsqrt) f = rsqrt_force<Damping, Clamp>(rx, ry, rz, x, w0x, w0y, w0z, P, ke, cv);
    else f = exact_force<Damping, Clamp>(rx, ry, rz, x, w0x, w0y, w0z, P, ke, cv, mixed);
    _mm512_storeu_pd(wxs + l, _mm512_mul_pd(f.F, f.nx));
    _mm512_storeu_pd(wys + l, _mm512_mul_pd(f.F, f.ny));
    _mm512_storeu_pd(wzs + l, _mm512_mul_pd(f.F, f.nz));
  }
}

// Grains [ia, ib): their list entries' contacts into c (positions gathered as in simd_loop for every
// entry, velocities only for the contacts); returns their count.
template <bool Damping, bool Clamp, bool Rsqrt>
FL_TARGET_AVX512 int compact_chunk(const PairLoop& L, int ia, int ib, const CompactBuffers& c) {
  const CellFrame P = L.frame;
  const double* __restrict rows = L.rows;
  const int* __restrict nb = L.nb;
  const int* __restrict pi = L.pi;
  const std::size_t k0 = L.start[ia], k1 = L.start[ib];
  int n = 0;
  std::size_t k = k0;
  for (; k + 8 <= k1; k += 8) n = select8<Rsqrt>(rows, pi + k, nb + k, 0xFF, P, c, n);
  if (k < k1) {  // the last few entries, with grain 0 in the dead lanes (a valid row, masked out)
    alignas(32) int I[8] = {0, 0, 0, 0, 0, 0, 0, 0}, J[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    for (std::size_t q = k; q < k1; ++q) { I[q - k] = pi[q]; J[q - k] = nb[q]; }
    n = select8<Rsqrt>(rows, I, J, static_cast<__mmask8>((1u << (k1 - k)) - 1), P, c, n);
  }
  for (int q = n; q < n + 8; ++q) c.i[q] = c.j[q] = 0;  // the lanes past n read grain 0's row (a valid one)
  contact_forces<Damping, Clamp, Rsqrt>(c, n, rows, P, L.coeffs.ke, L.coeffs.cv, L.roots);
  return n;
}
template <bool Rsqrt>
FL_TARGET_AVX512 int compact_chunk_any(const PairLoop& L, int ia, int ib, const CompactBuffers& c) {
  if (L.damping) return L.clamp ? compact_chunk<true, true, Rsqrt>(L, ia, ib, c) : compact_chunk<true, false, Rsqrt>(L, ia, ib, c);
  return L.clamp ? compact_chunk<false, true, Rsqrt>(L, ia, ib, c) : compact_chunk<false, false, Rsqrt>(L, ia, ib, c);
}

// The row masks of contacts 0 .. n (is = c.i, is[n] the sentinel, readable to n + 16): all ones
// where a grain's row starts (fresh) and where it goes on past the contact (cont), 16 contacts per
// vector compare instead of a compare-and-set chain per mask and contact in the scatter.
FL_TARGET_AVX512 void row_masks(const int* is, int n, std::uint64_t* fresh, std::uint64_t* cont) {
  __m512i before = _mm512_set1_epi32(-1);  // no grain: contact 0 starts a row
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

// Branch-free: a on an all-zeros mask, +0 on all ones, in SSE registers (a branch on a row's start
// mispredicts; a select through the integer registers puts two transfers on the sums' chains).
[[gnu::always_inline]] inline double keep(__m128d m, double a) { return _mm_cvtsd_f64(_mm_andnot_pd(m, _mm_set_sd(a))); }

// Scatter and stress sums, contact by contact in list order and per grain as in simd_kernel; compiled
// for the baseline like it (no fused multiply-adds: the same bits).
template <bool Full>
void compact_kernel(const PairLoop& L, double* S, bool rsqrt) {
  const std::size_t* __restrict start = L.start;
  Vec3* __restrict f = L.f;
  const int jsplit = L.jsplit;
  thread_local std::vector<double> buf;
  thread_local std::vector<int> ij;  // the contacts' i, then their j
  thread_local std::vector<std::uint64_t> masks;  // their row masks: fresh, then cont
  double ncont = 0, sxx = 0, syy = 0, szz = 0, sxy = 0, sxz = 0, syz = 0;
  for (int ia = L.i0; ia < L.i1;) {
    const int ib = chunk_end(start, ia, L.i1, kCompactChunk);
    const std::size_t stride = start[ib] - start[ia] + 16;  // + 16: whole-vector stores past the last contact
    if (buf.size() < 6 * stride) buf.resize(6 * std::max(stride, kCompactChunk + 16));
    if (ij.size() < 2 * stride) ij.resize(2 * std::max(stride, kCompactChunk + 16));
    if (masks.size() < 2 * stride) masks.resize(2 * std::max(stride, kCompactChunk + 16));
    double* b = buf.data();
    const CompactBuffers c{b, b + stride, b + 2 * stride, b + 3 * stride, b + 4 * stride, b + 5 * stride, ij.data(), ij.data() + stride};
    const int n = rsqrt ? compact_chunk_any<true>(L, ia, ib, c) : compact_chunk_any<false>(L, ia, ib, c);
    ncont += n;
    const double* __restrict fxs = c.wx;
    const double* __restrict fys = c.wy;
    const double* __restrict fzs = c.wz;
    const double* __restrict rxs = c.rx;
    const double* __restrict rys = c.ry;
    const double* __restrict rzs = c.rz;
    const int* __restrict js = c.j;
    // One flat loop over the contacts (a loop per grain mispredicts its exit on every grain: ~a fifth
    // of the step), with the full loop's sums: a grain's contacts are consecutive, the running sums
    // restart where its row starts (masks from row_masks, not branches), and f_i and the stress sums take the row's
    // sums at its last contact - stores elsewhere go to a scratch slot, so that f_i is never reloaded
    // behind its own stores.
    const int* __restrict is = c.i;
    c.i[n] = -1;  // sentinel: the last contact ends its row
    const std::uint64_t* __restrict fm = masks.data();
    const std::uint64_t* __restrict cm = masks.data() + stride;
    row_masks(c.i, n, masks.data(), masks.data() + stride);
    Vec3 scratch;
    double fix = 0, fiy = 0, fiz = 0, txx = 0, tyy = 0, tzz = 0, txy = 0, txz = 0, tyz = 0;
    for (int e = 0; e < n; ++e) {
      const int i = is[e], j = js[e];
      const __m128d fresh = _mm_castsi128_pd(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(fm + e)));  // ones where the row starts
      const __m128d cont = _mm_castsi128_pd(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(cm + e)));   // ones unless it ends here
      const bool continues = i == is[e + 1];
      const double cx = fxs[e], cy = fys[e], cz = fzs[e];
      fix = keep(fresh, fix) - cx; fiy = keep(fresh, fiy) - cy; fiz = keep(fresh, fiz) - cz;
      const Vec3 fi = f[i];
      Vec3* to = continues ? &scratch : &f[i];
      *to = {fi.x + fix, fi.y + fiy, fi.z + fiz};
      tyy = keep(fresh, tyy) + cy * rys[e];
      syy += keep(cont, tyy);  // + 0 before the row's end: no change
      if constexpr (Full) {
        txx = keep(fresh, txx) + cx * rxs[e]; tzz = keep(fresh, tzz) + cz * rzs[e];
        txy = keep(fresh, txy) + cx * rys[e]; txz = keep(fresh, txz) + cx * rzs[e];
        tyz = keep(fresh, tyz) + cy * rzs[e];
        sxx += keep(cont, txx); szz += keep(cont, tzz); sxy += keep(cont, txy);
        sxz += keep(cont, txz); syz += keep(cont, tyz);
      }
      if (j < jsplit) {
        f[j].x += cx; f[j].y += cy; f[j].z += cz;
      } else if (cx != 0 || cy != 0 || cz != 0) {
        L.foreign->push_back({j, cx, cy, cz});
      }
    }
    ia = ib;
  }
  S[0] += sxx; S[1] += syy; S[2] += szz; S[3] += sxy; S[4] += sxz; S[5] += syz; S[6] += ncont;
}
#endif

template <bool Damping, bool Clamp, bool Rsqrt = false>
[[gnu::always_inline]] inline void simd_loop(const PairLoop& L, int ia, int ib, const ChunkBuffers& cb, double& ncont) {
  constexpr int B = 64;
  alignas(64) double DX[B], DY[B], DZ[B], WX[B], WY[B], WZ[B];
  const CellFrame P = L.frame;
  const double ke = L.coeffs.ke, cv = L.coeffs.cv;
  const double* __restrict rows = L.rows;
  const int* __restrict nb = L.nb;
  const int* __restrict pi = L.pi;
  const std::size_t k0 = L.start[ia], k1 = L.start[ib];
  double* __restrict fbx = cb.fx - k0;  // indexed by the list entry
  double* __restrict fby = cb.fy - k0;
  double* __restrict fbz = cb.fz - k0;
  double* __restrict brx = cb.rx - k0;
  double* __restrict bry = cb.ry - k0;
  double* __restrict brz = cb.rz - k0;
  double nc = 0;
  for (std::size_t kb = k0; kb < k1; kb += B) {
    const int m = static_cast<int>(std::min<std::size_t>(B, k1 - kb));
    int q = 0;
    for (; q + 4 <= m; q += 4) {
      v4d a[4], w[4];
      for (int l = 0; l < 4; ++l) {
        const double* rj = rows + 8 * std::size_t(nb[kb + q + l]);
        const double* ri = rows + 8 * std::size_t(pi[kb + q + l]);
        a[l] = load4(rj) - load4(ri);
        if constexpr (Damping) w[l] = load4(rj + 4) - load4(ri + 4);
      }
      transpose3(a, DX + q, DY + q, DZ + q);
      if constexpr (Damping) transpose3(w, WX + q, WY + q, WZ + q);
    }
    for (; q < m; ++q) {
      const double* rj = rows + 8 * std::size_t(nb[kb + q]);
      const double* ri = rows + 8 * std::size_t(pi[kb + q]);
      DX[q] = rj[0] - ri[0]; DY[q] = rj[1] - ri[1]; DZ[q] = rj[2] - ri[2];
      WX[q] = rj[4] - ri[4]; WY[q] = rj[5] - ri[5]; WZ[q] = rj[6] - ri[6];
    }
#if defined(FL_MULTI_TARGET)
    if constexpr (Rsqrt) {
      force_block_rsqrt<Damping, Clamp>(DX, DY, DZ, WX, WY, WZ, m, P, ke, cv, fbx + kb, fby + kb, fbz + kb,
                                        brx + kb, bry + kb, brz + kb, nc);
      continue;
    }
#endif
#pragma omp simd reduction(+ : nc)
    for (int l = 0; l < m; ++l) {
      double dx = DX[l], dy = DY[l], dz = DZ[l];
      // minimum image: |ds| < 1.5 (positions wrapped)
      dx -= (dx > 0.5 ? 1.0 : 0.0) - (dx < -0.5 ? 1.0 : 0.0);
      dy -= (dy > 0.5 ? 1.0 : 0.0) - (dy < -0.5 ? 1.0 : 0.0);
      dz -= (dz > 0.5 ? 1.0 : 0.0) - (dz < -0.5 ? 1.0 : 0.0);
      const double rx = P.L1 * dx + P.tilt * dy, ry = P.L2 * dy, rz = P.L3 * dz;
      const double d2 = rx * rx + ry * ry + rz * rz;
      const bool in = d2 < 1.0;
      const double d = std::sqrt(in ? d2 : 0.25), inv = 1.0 / d;  // 0.25: a lane out of contact
      const double h = 1.0 - d, sh = std::sqrt(h);
      const double nx = rx * inv, ny = ry * inv, nz = rz * inv;
      double F = ke * h * sh;
      if constexpr (Damping) {
        const double wx = WX[l] + P.e1 * rx + P.gd * ry, wy = WY[l] + P.e2 * ry, wz = WZ[l] + P.e3 * rz;
        F -= cv * std::sqrt(sh) * (wx * nx + wy * ny + wz * nz);
      }
      if constexpr (Clamp) F = F > 0 ? F : 0.0;
      F = in ? F : 0.0;
      fbx[kb + l] = F * nx; fby[kb + l] = F * ny; fbz[kb + l] = F * nz;
      brx[kb + l] = rx; bry[kb + l] = ry; brz[kb + l] = rz;
      nc += in ? 1.0 : 0.0;  // an integer count: exact in any lane order
    }
  }
  ncont += nc;
}


template <bool Damping, bool Rsqrt = false>
[[gnu::always_inline]] inline void simd_pass(const PairLoop& L, int ia, int ib, const ChunkBuffers& cb, double& n) {
  if (L.clamp) simd_loop<Damping, true, Rsqrt>(L, ia, ib, cb, n); else simd_loop<Damping, false, Rsqrt>(L, ia, ib, cb, n);
}
void simd_pass_baseline(const PairLoop& L, int ia, int ib, const ChunkBuffers& cb, double& n) {
  if (L.damping) simd_pass<true>(L, ia, ib, cb, n); else simd_pass<false>(L, ia, ib, cb, n);
}
#if defined(FL_MULTI_TARGET)
FL_TARGET_AVX2 void simd_pass_avx2(const PairLoop& L, int ia, int ib, const ChunkBuffers& cb, double& n) {
  if (L.damping) simd_pass<true>(L, ia, ib, cb, n); else simd_pass<false>(L, ia, ib, cb, n);
}
FL_TARGET_AVX512 void simd_pass_avx512(const PairLoop& L, int ia, int ib, const ChunkBuffers& cb, double& n) {
  if (L.damping) simd_pass<true>(L, ia, ib, cb, n); else simd_pass<false>(L, ia, ib, cb, n);
}
FL_TARGET_AVX512 void simd_pass_avx512_rsqrt(const PairLoop& L, int ia, int ib, const ChunkBuffers& cb, double& n) {
  if (L.damping) simd_pass<true, true>(L, ia, ib, cb, n); else simd_pass<false, true>(L, ia, ib, cb, n);
}
#endif

// Grains in chunks of at most kChunkEntries list entries (a grain's row never split): the force
// pass writes a chunk's entries into a buffer small enough to stay in L1 and the scatter reads them
// back at once, instead of a pass over the whole list through memory (6 doubles per entry).
constexpr std::size_t kChunkEntries = 512;

template <bool Full>
void simd_kernel(const PairLoop& L, double* S, SimdTarget target, bool rsqrt) {
#if defined(FL_MULTI_TARGET)
  if (target == SimdTarget::Avx512 && L.compact_contacts) {
    compact_kernel<Full>(L, S, rsqrt);
    return;
  }
#endif
  using PassFn = void (*)(const PairLoop&, int, int, const ChunkBuffers&, double&);
  PassFn pass = simd_pass_baseline;
#if defined(FL_MULTI_TARGET)
  if (rsqrt) {
    if (target != SimdTarget::Avx512) throw std::invalid_argument("the simd-rsqrt force loop needs AVX-512");
    pass = simd_pass_avx512_rsqrt;
  } else if (target == SimdTarget::Avx512) pass = simd_pass_avx512;
  else if (target == SimdTarget::Avx2) pass = simd_pass_avx2;
#else
  (void)target;
  if (rsqrt) throw std::invalid_argument("the simd-rsqrt force loop is not in this build (GCC on x86-64 only)");
#endif
  const std::size_t* __restrict start = L.start;
  thread_local std::vector<double> buf;  // 6 blocks of stride entries; grows to the longest chunk
  const int* __restrict nb = L.nb;
  Vec3* __restrict f = L.f;
  const int jsplit = L.jsplit;
  double ncont = 0;
  // per-grain partial sums first: the grains' short chains overlap, the total adds one per grain
  double sxx = 0, syy = 0, szz = 0, sxy = 0, sxz = 0, syz = 0;
  for (int ia = L.i0; ia < L.i1;) {
    const int ib = chunk_end(start, ia, L.i1, kChunkEntries);
    const std::size_t k0 = start[ia], stride = start[ib] - k0 + 64;  // + 64: the pass writes whole blocks
    if (buf.size() < 6 * stride) buf.resize(6 * std::max(stride, kChunkEntries + 64));
    const ChunkBuffers cb{buf.data(), buf.data() + stride, buf.data() + 2 * stride,
                          buf.data() + 3 * stride, buf.data() + 4 * stride, buf.data() + 5 * stride};
    pass(L, ia, ib, cb, ncont);
    // Scatter and the stress sum F d n (x) n = f (x) r, entry by entry in list order: the sums do
    // not depend on where the vector lanes or the chunks fell (an entry out of contact adds exact
    // zeros), so a run resumed with a freshly built list continues bit for bit.
    const double* __restrict bx = cb.fx - k0;
    const double* __restrict by = cb.fy - k0;
    const double* __restrict bz = cb.fz - k0;
    const double* __restrict rx = cb.rx - k0;
    const double* __restrict ry = cb.ry - k0;
    const double* __restrict rz = cb.rz - k0;
    for (int i = ia; i < ib; ++i) {
      double fix = 0, fiy = 0, fiz = 0, txx = 0, tyy = 0, tzz = 0, txy = 0, txz = 0, tyz = 0;
      for (std::size_t k = start[i]; k < start[i + 1]; ++k) {
        const double cx = bx[k], cy = by[k], cz = bz[k];
        fix -= cx; fiy -= cy; fiz -= cz;
        tyy += cy * ry[k];
        if constexpr (Full) {
          txx += cx * rx[k]; tzz += cz * rz[k];
          txy += cx * ry[k]; txz += cx * rz[k]; tyz += cy * rz[k];
        }
        const int j = nb[k];
        if (j < jsplit) {
          f[j].x += cx; f[j].y += cy; f[j].z += cz;
        } else if (cx != 0 || cy != 0 || cz != 0) {
          L.foreign->push_back({j, cx, cy, cz});
        }
      }
      f[i].x += fix; f[i].y += fiy; f[i].z += fiz;
      sxx += txx; syy += tyy; szz += tzz; sxy += txy; sxz += txz; syz += tyz;
    }
    ia = ib;
  }
  S[0] += sxx; S[1] += syy; S[2] += szz; S[3] += sxy; S[4] += sxz; S[5] += syz; S[6] += ncont;
}


template <bool Full>
void scalar_kernel(const PairLoop& L, double* S) {
  if (L.damping) {
    if (L.clamp) scalar_loop<true, true, Full>(L, S); else scalar_loop<true, false, Full>(L, S);
  } else {
    if (L.clamp) scalar_loop<false, true, Full>(L, S); else scalar_loop<false, false, Full>(L, S);
  }
}

}  // namespace

void pair_forces(PairKernel kernel, const PairLoop& L, double* S, SimdTarget target) {
  if (kernel != PairKernel::Scalar) {
    const bool rsqrt = kernel == PairKernel::SimdRsqrt;
    if (L.sigma22_only) simd_kernel<false>(L, S, target, rsqrt); else simd_kernel<true>(L, S, target, rsqrt);
  } else {
    if (L.sigma22_only) scalar_kernel<false>(L, S); else scalar_kernel<true>(L, S);
  }
}

void pair_forces(PairKernel kernel, const PairLoop& L, double* S) { pair_forces(kernel, L, S, L.target); }


}  // namespace fl::granular
