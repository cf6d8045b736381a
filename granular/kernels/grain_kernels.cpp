#include "granular/kernels/grain_kernels.hpp"

#include <algorithm>

#include "granular/simd/simd_target.hpp"

namespace fl::granular {

namespace {
static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 arrays are read as flat arrays of doubles");
template <bool Rows>
[[gnu::always_inline]] inline double drift_loop(const DriftStage& d, long i0, long i1) {
  const double hdt = 0.5 * d.dt, dt = d.dt, iL1 = d.iL1, iL2 = d.iL2, iL3 = d.iL3, tm = d.tilt_mid;
  double* __restrict u = &d.u[0].x;
  const double* __restrict a = &d.a[0].x;
  double* __restrict up = &d.upred[0].x;
  double* __restrict disp = &d.disp[0].x;
  double* __restrict s = &d.s[0].x;
  double dmax2 = 0;
  // in blocks of grains whose arrays fit in L1, so that the second pass reads the first's writes there
  constexpr long kBlock = 128;
  for (long b0 = i0; b0 < i1; b0 += kBlock) {
    const long b1 = std::min(i1, b0 + kBlock);
    // the component-wise updates over flat arrays of 3n doubles: they vectorise without shuffles
    if (d.velocities) {
      for (long k = 3 * b0; k < 3 * b1; ++k) {
        const double v = u[k] + hdt * a[k];
        u[k] = v;
        up[k] = v + hdt * a[k];
        disp[k] = disp[k] + dt * v;
      }
    } else {  // the last kick advanced u and u_pred
      for (long k = 3 * b0; k < 3 * b1; ++k) disp[k] = disp[k] + dt * u[k];
    }
    // the scaled positions (the shear couples x to y), the list's rows and the largest displacement
    for (long i = b0; i < b1; ++i) {
      const long x = 3 * i, y = x + 1, z = x + 2;
      const double sy = u[y] * iL2;
      s[x] += dt * (u[x] - tm * sy) * iL1;
      s[y] += dt * sy;
      s[z] += dt * u[z] * iL3;
      if constexpr (Rows) {
        double* r = d.rows + 8 * i;
        r[0] = s[x]; r[1] = s[y]; r[2] = s[z]; r[4] = up[x]; r[5] = up[y]; r[6] = up[z];
      }
      dmax2 = std::max(dmax2, disp[x] * disp[x] + disp[y] * disp[y] + disp[z] * disp[z]);
    }
  }
  return dmax2;
}

double drift_baseline(const DriftStage& d, long i0, long i1) {
  return d.rows ? drift_loop<true>(d, i0, i1) : drift_loop<false>(d, i0, i1);
}
#if defined(FL_MULTI_TARGET)
FL_TARGET_AVX2 double drift_avx2(const DriftStage& d, long i0, long i1) {
  return d.rows ? drift_loop<true>(d, i0, i1) : drift_loop<false>(d, i0, i1);
}
FL_TARGET_AVX512 double drift_avx512(const DriftStage& d, long i0, long i1) {
  return d.rows ? drift_loop<true>(d, i0, i1) : drift_loop<false>(d, i0, i1);
}
#endif
}  // namespace

double kick_drift(const DriftStage& d, long i0, long i1, [[maybe_unused]] SimdTarget target) {
#if defined(FL_MULTI_TARGET)
  switch (target) {
    case SimdTarget::Avx512: return drift_avx512(d, i0, i1);
    case SimdTarget::Avx2: return drift_avx2(d, i0, i1);
    default: break;
  }
#endif
  return drift_baseline(d, i0, i1);
}

namespace {
// Stress: 0 none, 1 yy only (a sigma_22-only step), 2 the six sums
template <int Stress, bool Advance>
[[gnu::always_inline]] inline void kick_loop(const KickStage& k, long i0, long i1, double* K) {
  const double hdt = 0.5 * k.dt, e1 = k.e1, e2 = k.e2, e3 = k.e3, gd = k.gd;
  Vec3* __restrict up = k.upred;
  Vec3* __restrict f = k.f;
  Vec3* __restrict u = k.u;
  Vec3* __restrict a = k.a;
  [[maybe_unused]] double kxx = 0, kyy = 0, kzz = 0, kxy = 0, kxz = 0, kyz = 0;
  for (long i = i0; i < i1; ++i) {
    const Vec3 p = up[i];
    const double vx = u[i].x + hdt * (f[i].x - (e1 * p.x + gd * p.y));
    const double vy = u[i].y + hdt * (f[i].y - e2 * p.y);
    const double vz = u[i].z + hdt * (f[i].z - e3 * p.z);
    const Vec3 ai = {f[i].x - (e1 * vx + gd * vy), f[i].y - e2 * vy, f[i].z - e3 * vz};
    if constexpr (Advance) {  // the next drift's velocity half, as drift_loop writes it
      const double hx = vx + hdt * ai.x, hy = vy + hdt * ai.y, hz = vz + hdt * ai.z;
      u[i] = {hx, hy, hz};
      up[i] = {hx + hdt * ai.x, hy + hdt * ai.y, hz + hdt * ai.z};
      f[i] = {0, 0, 0};
    } else {
      u[i] = {vx, vy, vz};
      a[i] = ai;
    }
    if constexpr (Stress >= 1) kyy += vy * vy;
    if constexpr (Stress == 2) {
      kxx += vx * vx; kzz += vz * vz;
      kxy += vx * vy; kxz += vx * vz; kyz += vy * vz;
    }
  }
  if constexpr (Stress >= 1) K[1] += kyy;
  if constexpr (Stress == 2) { K[0] += kxx; K[2] += kzz; K[3] += kxy; K[4] += kxz; K[5] += kyz; }
}

template <bool Advance>
[[gnu::always_inline]] inline void kick_stress(const KickStage& k, long i0, long i1, double* K) {
  if (!K) kick_loop<0, Advance>(k, i0, i1, nullptr);
  else if (k.yy_only) kick_loop<1, Advance>(k, i0, i1, K);
  else kick_loop<2, Advance>(k, i0, i1, K);
}
[[gnu::always_inline]] inline void kick_any(const KickStage& k, long i0, long i1, double* K) {
  if (k.advance) kick_stress<true>(k, i0, i1, K); else kick_stress<false>(k, i0, i1, K);
}
void kick_baseline(const KickStage& k, long i0, long i1, double* K) { kick_any(k, i0, i1, K); }
#if defined(FL_MULTI_TARGET)
FL_TARGET_AVX2 void kick_avx2(const KickStage& k, long i0, long i1, double* K) { kick_any(k, i0, i1, K); }
FL_TARGET_AVX512 void kick_avx512(const KickStage& k, long i0, long i1, double* K) { kick_any(k, i0, i1, K); }
#endif
}  // namespace

void kick(const KickStage& k, long i0, long i1, double* K, [[maybe_unused]] SimdTarget target) {
#if defined(FL_MULTI_TARGET)
  switch (target) {
    case SimdTarget::Avx512: kick_avx512(k, i0, i1, K); return;
    case SimdTarget::Avx2: kick_avx2(k, i0, i1, K); return;
    default: break;
  }
#endif
  kick_baseline(k, i0, i1, K);
}

}  // namespace fl::granular
