#pragma once
// The force loop over the half neighbour list (paper Eqs. 1-2, contact_law.hpp):
//   f_i -= F n,  f_j += F n,  S += F d n (x) n   for every pair (i < j) with d = |r_ij| < a,
// for grains [i0, i1). The law and the geometry are contact_law.hpp's templates in every loop:
//   Scalar - the reference: pair by pair, skipping pairs out of contact (W = double);
//   Simd   - branch-free over the flattened list (row gathers, masked force, lane reductions):
//            on AVX-512 with W = F64x8 (lanes.hpp), the entries in contact (about half) first
//            compressed out of each block so that only they pay the roots and a branch-free scatter;
//            on AVX2 and the baseline an auto-vectorised loop with W = double; picked at run time
//            (simd_target.hpp); the forces scattered a chunk of grains (<= 512 entries) at a time so
//            that the per-entry buffers stay in L1.
// They differ in the order of the floating-point sums and in fused multiply-adds (F64x8's mul_add;
// the test bounds the difference at 1e-12 of the largest contact force); a run is bit-reproducible
// for a given kernel and instruction set (simd_target.hpp).
#include <cstddef>
#include <string>
#include <vector>

#include "granular/model/contact_law.hpp"
#include "granular/simd/simd_target.hpp"

namespace fl::granular {

struct ForeignForce { int j; double fx, fy, fz; };  // a force on another thread's grain

enum class PairKernel { Scalar, Simd, SimdRsqrt };
// "scalar" | "simd" | "auto": Simd where it is the faster (AVX-512: measured 2.3x the scalar loop),
// else Scalar (AVX2 ties with it, the SSE2 baseline is 2x slower; docs/performance.md).
// "simd-rsqrt": Simd with the square roots and the division by vrsqrt14pd and Newton steps (AVX-512
// only; for CPUs whose 512-bit square roots are slow, docs/performance.md).
// Throws std::invalid_argument for another name, or simd-rsqrt without the AVX-512 loops.
PairKernel pair_kernel_named(const std::string& s, SimdTarget t);
PairKernel auto_pair_kernel(SimdTarget t);
const char* to_string(PairKernel k);
// Where the AVX-512 Simd loop takes the contact's square roots and division (d, 1/d, sqrt h,
// sqrt sqrt h): Divider - all four on vsqrtpd / vdivpd; Mixed - 1/d and sqrt sqrt h on the FMA
// ports (exact_roots.hpp), so that the two units work side by side. The same bits either way: a pure
// speed choice (backend.hpp): auto | divider | mixed (auto - Mixed on Intel CPUs, whose
// 512-bit divider bounds the loop, Divider elsewhere; docs/performance.md). Throws
// std::invalid_argument for another name.
enum class RootPlacement { Divider, Mixed };
RootPlacement root_placement_named(const std::string& s);
RootPlacement auto_root_placement();
const char* to_string(RootPlacement r);
// The vectorised loops read each grain's position and velocity from the packed rows (PairLoop::rows).
inline bool reads_packed_rows(PairKernel k) { return k != PairKernel::Scalar; }

struct PairLoop {
  const Vec3* s;          // scaled positions (wrapped: |s_j - s_i| < 1.5 per axis)
  const Vec3* u;          // peculiar velocities for the dashpots
  Vec3* f;                // forces, accumulated
  const std::size_t* start;  // CSR half list: neighbours of i are nb[start[i] .. start[i+1])
  const int* nb;
  const int* pi;          // the i of every pair (Simd)
  const double* rows;     // packed rows {s, 0, u, 0} per grain, 64-byte aligned (Simd)
  int i0, i1;             // grains of this call
  int jsplit;             // forces on grains j >= jsplit go to *foreign (another thread's range)
  std::vector<ForeignForce>* foreign;
  CellFrame frame;
  ContactCoeffs coeffs;
  bool damping, clamp;
  bool sigma22_only = false;  // sum only S[1] (yy): a step whose stress only the sigma_22 law reads
  // AVX-512: the contacts compacted before the square roots and the scatter (the same bits as the
  // loop over every entry, which a test runs with false)
  bool compact_contacts = true;
  RootPlacement roots = RootPlacement::Divider;  // where that loop's square roots run (the same bits)
  SimdTarget target = SimdTarget::Baseline;     // the instruction set of pair_forces(kernel, loop, S)
};

// Accumulates forces into loop.f and sum F d n (x) n into S[0..5] (xx yy zz xy xz yz), the number of
// overlapping pairs into S[6]; with loop.sigma22_only only S[1] and S[6] (the same bits as in a full
// sum: each component is its own sum). On loop.target's instruction set.
void pair_forces(PairKernel kernel, const PairLoop& loop, double* S);
// The same on a given instruction set (tests: every path this CPU can run).
void pair_forces(PairKernel kernel, const PairLoop& loop, double* S, SimdTarget target);


}  // namespace fl::granular
