#pragma once
// The grain stages of the velocity-Verlet step (engine.hpp gives the equations), as loops over a
// range of grains so that one thread or several run the same code. Compiled for AVX-512, AVX2+FMA
// and the baseline, picked at run time (simd_target.hpp).
#include "granular/simd/simd_target.hpp"
#include "granular/model/vec3.hpp"

namespace fl::granular {

// u += dt/2 a;  u_pred = u + dt/2 a;  s += dt h_mid^{-1} u;  disp += dt u.  Returns max |disp|^2.
// With rows, also packs {s, 0, u_pred, 0} per grain for the vectorised force loop (pair_forces.hpp).
// Without velocities, u and u_pred are taken as they are: the previous step's kick advanced them
// (KickStage::advance), and only the positions move.
struct DriftStage {
  Vec3* u; Vec3* s; const Vec3* a; Vec3* upred; Vec3* disp; double* rows;
  double dt, iL1, iL2, iL3, tilt_mid;  // h_mid^{-1} of the cell at mid-step
  bool velocities = true;
};
double kick_drift(const DriftStage& d, long i0, long i1, SimdTarget target);  // on that instruction set

// u += dt/2 (f - G u_pred);  a = f - G u;  K += u (x) u (xx yy zz xy xz yz) when K (K[1] only when
// yy_only: a step whose stress only the sigma_22 law reads).
// With advance, also the next step's velocity half of the drift, whose only input is this a:
// u <- u + dt/2 a, u_pred <- u + dt/2 a (the same operations as DriftStage's), a is not stored and
// f is zeroed for the next force loop - one pass over the grains instead of three inside
// Engine::run (the grain stages are bound by the bytes they move; docs/performance.md).
struct KickStage {
  Vec3* upred; Vec3* f; Vec3* u; Vec3* a;
  double dt, e1, e2, e3, gd;
  bool yy_only = false;
  bool advance = false;
};
void kick(const KickStage& k, long i0, long i1, double* K, SimdTarget target);

}  // namespace fl::granular
