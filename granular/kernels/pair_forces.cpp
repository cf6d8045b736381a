#include "granular/kernels/pair_forces.hpp"

#include "granular/simd/simd_target.hpp"

#include <algorithm>

#include "granular/model/contact_law.hpp"
#include "granular/simd/lanes.hpp"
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
using lanes::load4;
using lanes::transpose3;
using lanes::v4d;

// The buffers of one chunk of entries (ChunkBuffers::at(e) for the chunk's e-th entry).
struct ChunkBuffers {
  double *fx, *fy, *fz, *rx, *ry, *rz;
};

#if defined(FL_MULTI_TARGET)
using lanes::F64x8;
using lanes::M8;
// The force stage of one block of m entries on F64x8 lanes: the law (contact_law.hpp) with the
// roots Roots, a lane out of contact evaluated at a harmless distance and its force masked to 0.
template <bool Damping, bool Clamp, class Roots>
FL_LANES_AVX512 void force_block(const double* DX, const double* DY, const double* DZ, const double* WX,
                                 const double* WY, const double* WZ, int m, const CellFrame& P, const ContactCoeffs& K,
                                 double* fx, double* fy, double* fz, double* ox, double* oy, double* oz, double& nc) {
  F64x8 cnt = 0.0;
  for (int l = 0; l < m; l += 8) {
    const M8 live = lanes::first(m - l);
    Separation<F64x8> r = separation(lanes::load(live, DX + l), lanes::load(live, DY + l), lanes::load(live, DZ + l), P);
    const M8 in = live & (r.d2 < 1.0);
    r.d2 = lanes::select(in, r.d2, 0.25);
    F64x8 w0x = 0.0, w0y = 0.0, w0z = 0.0;
    if constexpr (Damping) {
      w0x = lanes::load(live, WX + l); w0y = lanes::load(live, WY + l); w0z = lanes::load(live, WZ + l);
    }
    const ContactForce<F64x8> c = normal_force<Damping, Clamp, Roots>(r, w0x, w0y, w0z, P, K);
    const F64x8 F = lanes::zero_unless(in, c.F);
    lanes::store(live, fx + l, F * c.nx);
    lanes::store(live, fy + l, F * c.ny);
    lanes::store(live, fz + l, F * c.nz);
    lanes::store(live, ox + l, r.rx);
    lanes::store(live, oy + l, r.ry);
    lanes::store(live, oz + l, r.rz);
    cnt = lanes::add_where(in, cnt, 1.0);
  }
  nc += lanes::reduce_add(cnt);  // an integer count: exact in any lane order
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

// Eight entries (I, J; live lanes) to the contacts among them, appended at n: their separations r,
// the lanes with d^2 < 1 compressed. Returns the new count.
FL_TARGET_AVX512 inline int select8(const double* rows, const int* I, const int* J, M8 live, const CellFrame& P,
                                    const CompactBuffers& c, int n) {
  const lanes::Rows8 ds = lanes::row_differences(rows, I, J, 0);
  const Separation<F64x8> r = separation(ds.x, ds.y, ds.z, P);
  const M8 in = live & (r.d2 < 1.0);
  lanes::compress_store(in, r.rx, c.rx + n);
  lanes::compress_store(in, r.ry, c.ry + n);
  lanes::compress_store(in, r.rz, c.rz + n);
  lanes::compress_store(in, I, c.i + n);
  lanes::compress_store(in, J, c.j + n);
  return n + lanes::count(in);
}

// The force F n of contacts 0 .. n (every one with d^2 < 1) into c.wx, c.wy, c.wz, with the
// velocity rows of the contacts' grains (the indices past n: a valid grain).
template <bool Damping, bool Clamp, class Roots>
FL_TARGET_AVX512 inline void contact_forces(const CompactBuffers& c, int n, const double* rows, const CellFrame& P,
                                            const ContactCoeffs& K) {
  for (int l = 0; l < n; l += 8) {  // the lanes past n compute junk into the buffers' padding
    Separation<F64x8> r{lanes::load(c.rx + l), lanes::load(c.ry + l), lanes::load(c.rz + l), 0.0};
    r.d2 = lanes::select(lanes::first(n - l), squared_length(r.rx, r.ry, r.rz), 0.25);  // past n: no root of 0
    F64x8 w0x = 0.0, w0y = 0.0, w0z = 0.0;
    if constexpr (Damping) {
      const lanes::Rows8 w = lanes::row_differences(rows, c.i + l, c.j + l, 4);  // u_j - u_i
      w0x = w.x; w0y = w.y; w0z = w.z;
    }
    const ContactForce<F64x8> f = normal_force<Damping, Clamp, Roots>(r, w0x, w0y, w0z, P, K);
    lanes::store(c.wx + l, f.F * f.nx);
    lanes::store(c.wy + l, f.F * f.ny);
    lanes::store(c.wz + l, f.F * f.nz);
  }
}

// Grains [ia, ib): their list entries' contacts into c (positions gathered for every entry,
// velocities only for the contacts); returns their count.
template <bool Damping, bool Clamp, class Roots>
FL_LANES_AVX512 int compact_chunk(const PairLoop& L, int ia, int ib, const CompactBuffers& c) {
  const CellFrame P = L.frame;
  const double* __restrict rows = L.rows;
  const int* __restrict nb = L.nb;
  const int* __restrict pi = L.pi;
  const std::size_t k0 = L.start[ia], k1 = L.start[ib];
  int n = 0;
  std::size_t k = k0;
  for (; k + 8 <= k1; k += 8) n = select8(rows, pi + k, nb + k, lanes::first(8), P, c, n);
  if (k < k1) {  // the last few entries, with grain 0 in the dead lanes (a valid row, masked out)
    alignas(32) int I[8] = {0, 0, 0, 0, 0, 0, 0, 0}, J[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    for (std::size_t q = k; q < k1; ++q) { I[q - k] = pi[q]; J[q - k] = nb[q]; }
    n = select8(rows, I, J, lanes::first(int(k1 - k)), P, c, n);
  }
  for (int q = n; q < n + 8; ++q) c.i[q] = c.j[q] = 0;  // the lanes past n read grain 0's row (a valid one)
  contact_forces<Damping, Clamp, Roots>(c, n, rows, P, L.coeffs);
  return n;
}
template <class Roots>
int compact_chunk_any(const PairLoop& L, int ia, int ib, const CompactBuffers& c) {
  if (L.damping) return L.clamp ? compact_chunk<true, true, Roots>(L, ia, ib, c) : compact_chunk<true, false, Roots>(L, ia, ib, c);
  return L.clamp ? compact_chunk<false, true, Roots>(L, ia, ib, c) : compact_chunk<false, false, Roots>(L, ia, ib, c);
}

// Scatter and stress sums, contact by contact in list order and per grain as in simd_kernel; compiled
// for the baseline like it (no fused multiply-adds: the same bits). Kept out of line: inlined into
// pair_forces its loop got a worse schedule (docs/performance.md, the law written once).
template <bool Full>
[[gnu::noinline]] void compact_kernel(const PairLoop& L, double* S, bool rsqrt) {
  using ChunkFn = int (*)(const PairLoop&, int, int, const CompactBuffers&);
  const ChunkFn chunk = rsqrt ? compact_chunk_any<EstimatedRoots>
                        : L.roots == RootPlacement::Mixed ? compact_chunk_any<MixedRoots>
                                                          : compact_chunk_any<RoundedRoots>;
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
    const int n = chunk(L, ia, ib, c);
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
    lanes::row_masks(c.i, n, masks.data(), masks.data() + stride);
    Vec3 scratch;
    double fix = 0, fiy = 0, fiz = 0, txx = 0, tyy = 0, tzz = 0, txy = 0, txz = 0, tyz = 0;
    for (int e = 0; e < n; ++e) {
      const int i = is[e], j = js[e];
      const lanes::RowMask fresh = lanes::row_mask(fm + e);  // ones where the row starts
      const lanes::RowMask cont = lanes::row_mask(cm + e);    // ones unless it ends here
      const bool continues = i == is[e + 1];
      const double cx = fxs[e], cy = fys[e], cz = fzs[e];
      fix = lanes::keep_unless(fresh, fix) - cx; fiy = lanes::keep_unless(fresh, fiy) - cy; fiz = lanes::keep_unless(fresh, fiz) - cz;
      const Vec3 fi = f[i];
      Vec3* to = continues ? &scratch : &f[i];
      *to = {fi.x + fix, fi.y + fiy, fi.z + fiz};
      tyy = lanes::keep_unless(fresh, tyy) + cy * rys[e];
      syy += lanes::keep_unless(cont, tyy);  // + 0 before the row's end: no change
      if constexpr (Full) {
        txx = lanes::keep_unless(fresh, txx) + cx * rxs[e]; tzz = lanes::keep_unless(fresh, tzz) + cz * rzs[e];
        txy = lanes::keep_unless(fresh, txy) + cx * rys[e]; txz = lanes::keep_unless(fresh, txz) + cx * rzs[e];
        tyz = lanes::keep_unless(fresh, tyz) + cy * rzs[e];
        sxx += lanes::keep_unless(cont, txx); szz += lanes::keep_unless(cont, tzz); sxy += lanes::keep_unless(cont, txy);
        sxz += lanes::keep_unless(cont, txz); syz += lanes::keep_unless(cont, tyz);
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

// Lanes8: the force stage on F64x8 (force_block, with the roots Roots); else on doubles in an
// auto-vectorised loop (omp simd on contiguous arrays), compiled for the caller's target.
template <bool Damping, bool Clamp, bool Lanes8 = false, class Roots = RoundedRoots>
[[gnu::always_inline]] inline void simd_loop(const PairLoop& L, int ia, int ib, const ChunkBuffers& cb, double& ncont) {
  constexpr int B = 64;
  alignas(64) double DX[B], DY[B], DZ[B], WX[B], WY[B], WZ[B];
  const CellFrame P = L.frame;
  const ContactCoeffs K = L.coeffs;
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
    if constexpr (Lanes8) {
      force_block<Damping, Clamp, Roots>(DX, DY, DZ, WX, WY, WZ, m, P, K, fbx + kb, fby + kb, fbz + kb, brx + kb, bry + kb,
                                         brz + kb, nc);
      continue;
    }
#endif
#pragma omp simd reduction(+ : nc)
    for (int l = 0; l < m; ++l) {
      Separation<double> r = separation(DX[l], DY[l], DZ[l], P);
      const bool in = r.d2 < 1.0;
      r.d2 = in ? r.d2 : 0.25;  // a lane out of contact: a harmless distance
      const ContactForce<double> c = normal_force<Damping, Clamp>(r, WX[l], WY[l], WZ[l], P, K);
      const double F = in ? c.F : 0.0;
      fbx[kb + l] = F * c.nx; fby[kb + l] = F * c.ny; fbz[kb + l] = F * c.nz;
      brx[kb + l] = r.rx; bry[kb + l] = r.ry; brz[kb + l] = r.rz;
      nc += in ? 1.0 : 0.0;  // an integer count: exact in any lane order
    }
  }
  ncont += nc;
}


template <bool Damping, bool Lanes8 = false, class Roots = RoundedRoots>
[[gnu::always_inline]] inline void simd_pass(const PairLoop& L, int ia, int ib, const ChunkBuffers& cb, double& n) {
  if (L.clamp) simd_loop<Damping, true, Lanes8, Roots>(L, ia, ib, cb, n); else simd_loop<Damping, false, Lanes8, Roots>(L, ia, ib, cb, n);
}
void simd_pass_baseline(const PairLoop& L, int ia, int ib, const ChunkBuffers& cb, double& n) {
  if (L.damping) simd_pass<true>(L, ia, ib, cb, n); else simd_pass<false>(L, ia, ib, cb, n);
}
#if defined(FL_MULTI_TARGET)
FL_TARGET_AVX2 void simd_pass_avx2(const PairLoop& L, int ia, int ib, const ChunkBuffers& cb, double& n) {
  if (L.damping) simd_pass<true>(L, ia, ib, cb, n); else simd_pass<false>(L, ia, ib, cb, n);
}
template <class Roots>
FL_TARGET_AVX512 void simd_pass_avx512(const PairLoop& L, int ia, int ib, const ChunkBuffers& cb, double& n) {
  if (L.damping) simd_pass<true, true, Roots>(L, ia, ib, cb, n); else simd_pass<false, true, Roots>(L, ia, ib, cb, n);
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
    pass = simd_pass_avx512<EstimatedRoots>;
  } else if (target == SimdTarget::Avx512) {
    pass = L.roots == RootPlacement::Mixed ? simd_pass_avx512<MixedRoots> : simd_pass_avx512<RoundedRoots>;
  } else if (target == SimdTarget::Avx2) {
    pass = simd_pass_avx2;
  }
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
