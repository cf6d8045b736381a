#include "engine.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace fl::granular {

namespace {
inline Vec3 sub(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
}  // namespace

Engine::Engine(const HertzContact& contact, const LeesEdwardsCell& cell, std::vector<Vec3> s, std::vector<Vec3> u,
               const CellControl& control, const EngineOptions& opt)
    : contact_(contact), cell_(cell), control_(control), opt_(opt), s_(std::move(s)), u_(std::move(u)) {
  if (s_.size() < 2) throw std::invalid_argument("need at least 2 grains");
  if (u_.size() != s_.size()) throw std::invalid_argument("positions and velocities differ in number");
  if (!(opt_.dt > 0) || !std::isfinite(opt_.dt)) throw std::invalid_argument("dt must be > 0");
  if (!(opt_.skin > 0)) throw std::invalid_argument("skin must be > 0");
  if (opt_.threads < 1) throw std::invalid_argument("threads must be >= 1");
  if (!(contact_.kappa > 0) || !std::isfinite(contact_.kappa)) throw std::invalid_argument("kappa must be > 0");
  if (!(contact_.zeta >= 0) || !std::isfinite(contact_.zeta)) throw std::invalid_argument("zeta must be >= 0");
  if (cell_.min_width() < 2 * (1.0 + opt_.skin))
    throw std::invalid_argument("cell too small for the cutoff: every width must exceed 2 (a + skin)");
  ke_coef_ = contact_.elastic_coeff();
  cv_coef_ = contact_.viscous_coeff();
  const std::size_t n = s_.size();
  f_.assign(n, {0, 0, 0});
  a_.assign(n, {0, 0, 0});
  upred_ = u_;
  disp_.assign(n, {0, 0, 0});
  if (opt_.threads > 1) foreign_.assign(opt_.threads, {});
  id_.resize(n);
  for (std::size_t i = 0; i < n; ++i) id_[i] = static_cast<long>(i);
  for (int k = 0; k < 3; ++k) erate_[k] = control_.stress_axis[k] ? 0.0 : control_.rate_axis[k];
  gdot_ = control_.stress_shear ? 0.0 : control_.shear_rate;
  rebuild();
  refresh_forces();
}

void Engine::restore(double time, long steps, const double erate[3], double gdot, const Mat3& stress,
                     const std::vector<Vec3>* forces, const std::vector<Vec3>* accelerations) {
  time_ = time;
  steps_ = steps;
  for (int k = 0; k < 3; ++k) erate_[k] = erate[k];
  gdot_ = gdot;
  stress_ = stress;
  if (forces && forces->size() == s_.size()) {
    // the forces of the last step (evaluated with the predicted velocities): exact continuation
    f_ = *forces;
    if (accelerations && accelerations->size() == s_.size())
      a_ = *accelerations;  // as computed at the end of the last step (before the control update)
    else
      accelerations_from_forces();
  } else {
    refresh_forces();
    stress_ = stress;
  }
}

void Engine::set_control(const CellControl& c) {
  control_ = c;
  for (int k = 0; k < 3; ++k)
    if (!control_.stress_axis[k]) erate_[k] = control_.rate_axis[k];
  if (!control_.stress_shear) gdot_ = control_.shear_rate;
}

bool Engine::need_stress() const {
  return opt_.always_stress || control_.stress_axis[0] || control_.stress_axis[1] || control_.stress_axis[2] ||
         control_.stress_shear;
}

void Engine::wrap_positions() {
  for (auto& p : s_) { p.x = wrap01(p.x); p.y = wrap01(p.y); p.z = wrap01(p.z); }
}

void Engine::rebuild() {
  nl_.build(s_, cell_, 1.0 + opt_.skin);
  std::fill(disp_.begin(), disp_.end(), Vec3{0, 0, 0});
  cell_at_build_ = cell_;
}

void Engine::maybe_rebuild(double dmax2) {
  const LeesEdwardsCell& c0 = cell_at_build_;
  const double e1 = cell_.L1 / c0.L1 - 1, e2 = cell_.L2 / c0.L2 - 1, e3 = cell_.L3 / c0.L3 - 1;
  const double dg = cell_.gamma() - c0.gamma();
  const double affine = std::sqrt(e1 * e1 + e2 * e2 + e3 * e3 + dg * dg) * (1.0 + opt_.skin);
  if (2 * std::sqrt(dmax2) + affine >= opt_.skin) rebuild();
}

void Engine::update_cell(double dt) {
  // h' = G h with G = diag(e) + gdot e1 e2: L_a' = e_a L_a, tilt' = e1 tilt + gdot L2
  const double tilt_rate = erate_[0] * cell_.tilt + gdot_ * cell_.L2;
  cell_.L1 *= std::exp(erate_[0] * dt);
  cell_.L2 *= std::exp(erate_[1] * dt);
  cell_.L3 *= std::exp(erate_[2] * dt);
  cell_.tilt += tilt_rate * dt;
  // Lees-Edwards flip: same lattice, a2 -> a2 -/+ a1; scaled x1 picks up -/+ s2
  while (cell_.tilt > 0.5 * cell_.L1) {
    cell_.tilt -= cell_.L1;
    ++cell_.flips;
    for (auto& p : s_) p.x += p.y;
  }
  while (cell_.tilt < -0.5 * cell_.L1) {
    cell_.tilt += cell_.L1;
    --cell_.flips;
    for (auto& p : s_) p.x -= p.y;
  }
}

namespace {
struct PairParams {
  double L1, L2, L3, tilt, e1, e2, e3, gd, ke, cv;
};

// Hertz + viscous forces over the half list for grains [i0, i1) (paper Eqs. 1-2); accumulates
// forces into fo, sum F d n (x) n into S[0..5] (xx yy zz xy xz yz) and the number of overlapping
// pairs into S[6]. Templated on the features the
// scene uses, so that an undamped or unclamped run pays nothing for them.
// Forces on grains j >= jsplit (another thread's range) are appended to `foreign` instead.
template <bool Damping, bool Clamp>
void pair_forces(const Vec3* __restrict s, const Vec3* __restrict u, Vec3* __restrict fo, std::vector<ForeignForce>* foreign,
                 int jsplit, const std::size_t* __restrict start, const int* __restrict nb, int i0, int i1,
                 const PairParams& P, double* __restrict S) {
  double sxx = 0, syy = 0, szz = 0, sxy = 0, sxz = 0, syz = 0, ncont = 0;
  const double L1 = P.L1, L2 = P.L2, L3 = P.L3, tilt = P.tilt, ke = P.ke, cv = P.cv;
  for (int i = i0; i < i1; ++i) {
    const Vec3 si = s[i];
    const Vec3 ui = u[i];
    double fix = 0, fiy = 0, fiz = 0;
    const std::size_t k1 = start[i + 1];
    for (std::size_t k = start[i]; k < k1; ++k) {
      const int j = nb[k];
      double dx = s[j].x - si.x, dy = s[j].y - si.y, dz = s[j].z - si.z;
      // minimum image: |ds| < 1 + skin/L since positions are wrapped at every list build
      dx -= double(dx > 0.5) - double(dx < -0.5);
      dy -= double(dy > 0.5) - double(dy < -0.5);
      dz -= double(dz > 0.5) - double(dz < -0.5);
      const double rx = L1 * dx + tilt * dy, ry = L2 * dy, rz = L3 * dz;
      const double d2 = rx * rx + ry * ry + rz * rz;
      if (d2 >= 1.0) continue;
      const double d = std::sqrt(d2), inv = 1.0 / d;
      const double h = 1.0 - d, sh = std::sqrt(h);
      const double nx = rx * inv, ny = ry * inv, nz = rz * inv;
      double F = ke * h * sh;  // F_e = (E~/3) h^{3/2}
      if constexpr (Damping) {
        // relative velocity of j w.r.t. i: peculiar + affine G r
        const double wx = u[j].x - ui.x + P.e1 * rx + P.gd * ry;
        const double wy = u[j].y - ui.y + P.e2 * ry;
        const double wz = u[j].z - ui.z + P.e3 * rz;
        const double hdot = -(wx * nx + wy * ny + wz * nz);
        F += cv * std::sqrt(sh) * hdot;  // F_v = c_v h^{1/4} hdot
      }
      if constexpr (Clamp) F = F > 0 ? F : 0;
      ncont += 1;
      const double fx = F * nx, fy = F * ny, fz = F * nz;
      fix -= fx; fiy -= fy; fiz -= fz;
      if (j < jsplit) {
        fo[j].x += fx; fo[j].y += fy; fo[j].z += fz;
      } else {
        foreign->push_back({j, fx, fy, fz});
      }
      const double Fd = F * d;
      sxx += Fd * nx * nx; syy += Fd * ny * ny; szz += Fd * nz * nz;
      sxy += Fd * nx * ny; sxz += Fd * nx * nz; syz += Fd * ny * nz;
    }
    fo[i].x += fix; fo[i].y += fiy; fo[i].z += fiz;
  }
  S[0] += sxx; S[1] += syy; S[2] += szz; S[3] += sxy; S[4] += sxz; S[5] += syz; S[6] += ncont;
}

void pair_forces_dispatch(bool damping, bool clamp, const Vec3* s, const Vec3* u, Vec3* fo,
                          std::vector<ForeignForce>* foreign, int jsplit, const std::size_t* start, const int* nb,
                          int i0, int i1, const PairParams& P, double* S) {
  if (damping) {
    if (clamp) pair_forces<true, true>(s, u, fo, foreign, jsplit, start, nb, i0, i1, P, S);
    else pair_forces<true, false>(s, u, fo, foreign, jsplit, start, nb, i0, i1, P, S);
  } else {
    if (clamp) pair_forces<false, true>(s, u, fo, foreign, jsplit, start, nb, i0, i1, P, S);
    else pair_forces<false, false>(s, u, fo, foreign, jsplit, start, nb, i0, i1, P, S);
  }
}
}  // namespace

void Engine::compute_forces(const std::vector<Vec3>& uu) {
  const int n = static_cast<int>(s_.size());
  const auto& start = nl_.start();
  const auto& nb = nl_.neighbors();
  const PairParams P{cell_.L1, cell_.L2, cell_.L3, cell_.tilt, erate_[0], erate_[1], erate_[2], gdot_, ke_coef_, cv_coef_};
  const bool clamp = contact_.clamp;
  const bool damping = cv_coef_ != 0.0;
  double S[7] = {0, 0, 0, 0, 0, 0, 0};
  if (opt_.threads <= 1) {
    std::fill(f_.begin(), f_.end(), Vec3{0, 0, 0});
    pair_forces_dispatch(damping, clamp, s_.data(), uu.data(), f_.data(), nullptr, n, start.data(), nb.data(), 0, n,
                         P, S);
  } else {
#ifdef _OPENMP
    // Thread t owns grains [b_t, b_{t+1}) (equal pair counts) and writes their forces directly.
    // With a half list (j > i) its contributions to other threads' grains (j >= b_{t+1}: with the
    // spatial order, the slabs at its boundaries) are appended to a short list, applied after the
    // barrier by the owners in thread order (deterministic for a given thread count).
    const int nt = opt_.threads;
    std::vector<int> b(nt + 1);
    const std::size_t total = start[n];
    for (int t = 0; t <= nt; ++t) {
      const std::size_t target = total * static_cast<std::size_t>(t) / nt;
      b[t] = t == nt ? n : static_cast<int>(std::lower_bound(start.begin(), start.begin() + n, target) - start.begin());
    }
    std::vector<std::array<double, 7>> Sl(nt, std::array<double, 7>{0, 0, 0, 0, 0, 0, 0});
#pragma omp parallel num_threads(nt)
    {
      const int t = omp_get_thread_num();
      std::vector<ForeignForce>& mine = foreign_[t];
      mine.clear();
      std::fill(f_.begin() + b[t], f_.begin() + b[t + 1], Vec3{0, 0, 0});
#pragma omp barrier
      pair_forces_dispatch(damping, clamp, s_.data(), uu.data(), f_.data(), &mine, b[t + 1], start.data(),
                           nb.data(), b[t], b[t + 1], P, Sl[t].data());
#pragma omp barrier
      for (int q = 0; q < t; ++q)
        for (const ForeignForce& ff : foreign_[q])
          if (ff.j >= b[t] && ff.j < b[t + 1]) { f_[ff.j].x += ff.fx; f_[ff.j].y += ff.fy; f_[ff.j].z += ff.fz; }
    }
    for (int t = 0; t < nt; ++t)
      for (int q = 0; q < 7; ++q) S[q] += Sl[t][q];
#else
    std::fill(f_.begin(), f_.end(), Vec3{0, 0, 0});
    pair_forces_dispatch(damping, clamp, s_.data(), uu.data(), f_.data(), nullptr, n, start.data(), nb.data(), 0, n,
                         P, S);
#endif
  }
  contact_stress_sum_ << S[0], S[3], S[4], S[3], S[1], S[5], S[4], S[5], S[2];
  overlapping_pairs_ = static_cast<long>(S[6]);
}

// m a = F - m G u (SLLOD) from the current forces and peculiar velocities, outside the step's
// fused loop (restarts, refresh_forces).
void Engine::accelerations_from_forces() {
  const double e1 = erate_[0], e2 = erate_[1], e3 = erate_[2], gd = gdot_;
  for (std::size_t i = 0; i < s_.size(); ++i) {
    const Vec3& v = u_[i];
    a_[i] = {f_[i].x - (e1 * v.x + gd * v.y), f_[i].y - e2 * v.y, f_[i].z - e3 * v.z};
  }
}

void Engine::refresh_forces() {
  compute_forces(u_);
  accelerations_from_forces();
  stress_ = compute_stress();
}

// Reorder the grains along the cells of side ~1 (z, y, x major) so that neighbours are close in
// memory. Done at fixed absolute step counts, so a restarted run reorders exactly when the
// uninterrupted one does (bit-identical restarts).
void Engine::spatial_sort() {
  const std::size_t n = s_.size();
  const int nb[3] = {std::max(1, int(cell_.L1)), std::max(1, int(cell_.L2)), std::max(1, int(cell_.L3))};
  std::vector<std::pair<long, int>> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = wrap01(s_[i].x), y = wrap01(s_[i].y), z = wrap01(s_[i].z);
    const long bx = std::min(nb[0] - 1, int(x * nb[0])), by = std::min(nb[1] - 1, int(y * nb[1])),
               bz = std::min(nb[2] - 1, int(z * nb[2]));
    key[i] = {(bz * nb[1] + by) * nb[0] + bx, static_cast<int>(i)};
  }
  std::stable_sort(key.begin(), key.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  auto permute = [&](std::vector<Vec3>& v) {
    std::vector<Vec3> w(n);
    for (std::size_t k = 0; k < n; ++k) w[k] = v[key[k].second];
    v.swap(w);
  };
  permute(s_); permute(u_); permute(f_); permute(a_); permute(upred_);
  std::vector<long> ids(n);
  for (std::size_t k = 0; k < n; ++k) ids[k] = id_[key[k].second];
  id_.swap(ids);
  wrap_positions();
  rebuild();
}

void Engine::step() {
  const double dt = opt_.dt, hdt = 0.5 * dt;
  const std::size_t n = s_.size();
  // Canonical bookkeeping at absolute step counts (so restarts stay bit-identical): reorder the
  // grains every sort_interval steps, and wrap the scaled positions into [0,1) every 500 steps
  // (the force loop's minimum image needs |ds| < 1.5).
  if (opt_.sort_interval > 0 && steps_ % opt_.sort_interval == 0) spatial_sort();
  else if (steps_ % 500 == 0) wrap_positions();
  // cell over the step; drift with h^{-1} at mid-step
  const LeesEdwardsCell c0 = cell_;
  const long flips0 = cell_.flips;
  update_cell(dt);
  const bool flipped = cell_.flips != flips0;
  const double L1m = 0.5 * (c0.L1 + cell_.L1), L2m = 0.5 * (c0.L2 + cell_.L2), L3m = 0.5 * (c0.L3 + cell_.L3);
  // mid-step tilt in the (possibly flipped) current scaled frame: the old tilt seen in the new frame
  const double tilt_mid = 0.5 * (c0.tilt - (cell_.flips - flips0) * c0.L1 + cell_.tilt);
  const double iL1 = 1.0 / L1m, iL2 = 1.0 / L2m, iL3 = 1.0 / L3m;
  // half kick (u -> u_half), velocity predictor for the dissipative forces, drift, displacement
  double dmax2 = 0;
  const long nn = static_cast<long>(n);
#pragma omp parallel for num_threads(opt_.threads) schedule(static) reduction(max : dmax2) if (opt_.threads > 1)
  for (long i = 0; i < nn; ++i) {
    Vec3& v = u_[i];
    const Vec3& a = a_[i];
    v.x += hdt * a.x; v.y += hdt * a.y; v.z += hdt * a.z;
    upred_[i] = {v.x + hdt * a.x, v.y + hdt * a.y, v.z + hdt * a.z};
    const double sy = v.y * iL2;
    s_[i].x += dt * (v.x - tilt_mid * sy) * iL1;
    s_[i].y += dt * sy;
    s_[i].z += dt * v.z * iL3;
    Vec3& d = disp_[i];
    d.x += dt * v.x; d.y += dt * v.y; d.z += dt * v.z;
    dmax2 = std::max(dmax2, d.x * d.x + d.y * d.y + d.z * d.z);
  }
  if (flipped) { wrap_positions(); rebuild(); } else maybe_rebuild(dmax2);
  compute_forces(upred_);
  // second half kick: m u' = F - m G u (evaluated with the predicted velocity); kinetic stress
  const double e1 = erate_[0], e2 = erate_[1], e3 = erate_[2], gd = gdot_;
  const bool stress_now = need_stress();
  double kxx = 0, kyy = 0, kzz = 0, kxy = 0, kxz = 0, kyz = 0;
#pragma omp parallel for num_threads(opt_.threads) schedule(static) reduction(+ : kxx, kyy, kzz, kxy, kxz, kyz) if (opt_.threads > 1)
  for (long i = 0; i < nn; ++i) {
    const Vec3& p = upred_[i];
    Vec3& v = u_[i];
    const Vec3& f = f_[i];
    v.x += hdt * (f.x - (e1 * p.x + gd * p.y));
    v.y += hdt * (f.y - e2 * p.y);
    v.z += hdt * (f.z - e3 * p.z);
    a_[i] = {f.x - (e1 * v.x + gd * v.y), f.y - e2 * v.y, f.z - e3 * v.z};
    if (stress_now) {
      kxx += v.x * v.x; kyy += v.y * v.y; kzz += v.z * v.z;
      kxy += v.x * v.y; kxz += v.x * v.z; kyz += v.y * v.z;
    }
  }
  time_ += dt;
  ++steps_;
  if (stress_now) {
    Mat3 K;
    K << kxx, kxy, kxz, kxy, kyy, kyz, kxz, kyz, kzz;
    stress_ = (contact_stress_sum_ + K) / cell_.volume();
    // first-order cell control for the next step
    const double scale = 1.0 / (contact_.kappa * control_.relax_time);
    for (int a = 0; a < 3; ++a)
      if (control_.stress_axis[a]) {
        // far below the target (a gas being compressed) approach at the largest rate, whatever kappa
        erate_[a] = stress_(a, a) < 0.5 * control_.target_axis[a]
                        ? -control_.max_rate
                        : std::clamp((stress_(a, a) - control_.target_axis[a]) * scale, -control_.max_rate, control_.max_rate);
      }
    if (control_.stress_shear)
      gdot_ = std::clamp((stress_(0, 1) + control_.tau) * scale, -control_.max_rate, control_.max_rate);
  }
}

Mat3 Engine::compute_stress(Mat3* contact_part) const { return compute_stress(contacts(), contact_part); }

Mat3 Engine::compute_stress(const std::vector<ContactRecord>& cs, Mat3* contact_part) const {
  Mat3 S = Mat3::Zero(), K = Mat3::Zero();
  for (const auto& c : cs) {
    Eigen::Vector3d nn(c.n.x, c.n.y, c.n.z);
    S += c.force * (1.0 - c.overlap) * nn * nn.transpose();
  }
  for (const auto& v : u_) {
    Eigen::Vector3d w(v.x, v.y, v.z);
    K += w * w.transpose();
  }
  const double V = cell_.volume();
  if (contact_part) *contact_part = S / V;
  return (S + K) / V;
}

std::vector<Engine::ContactRecord> Engine::contacts() const {
  std::vector<ContactRecord> out;
  const auto& start = nl_.start();
  const auto& nb = nl_.neighbors();
  const double e1 = erate_[0], e2 = erate_[1], e3 = erate_[2], gd = gdot_;
  for (std::size_t i = 0; i < s_.size(); ++i) {
    for (std::size_t k = start[i]; k < start[i + 1]; ++k) {
      const int j = nb[k];
      const Vec3 r = cell_.min_image(sub(s_[j], s_[i]));
      const double d = std::sqrt(r.x * r.x + r.y * r.y + r.z * r.z);
      if (d >= 1.0) continue;
      const double h = 1.0 - d;
      const Vec3 n{r.x / d, r.y / d, r.z / d};
      const double wx = u_[j].x - u_[i].x + e1 * r.x + gd * r.y, wy = u_[j].y - u_[i].y + e2 * r.y,
                   wz = u_[j].z - u_[i].z + e3 * r.z;
      const double hdot = -(wx * n.x + wy * n.y + wz * n.z);
      double F = ke_coef_ * h * std::sqrt(h) + cv_coef_ * std::sqrt(std::sqrt(h)) * hdot;
      if (contact_.clamp && F < 0) F = 0;
      out.push_back({static_cast<int>(i), j, F, h, n});
    }
  }
  return out;
}

double Engine::kinetic_energy() const {
  double k = 0;
  for (const auto& v : u_) k += v.x * v.x + v.y * v.y + v.z * v.z;
  return 0.5 * k;
}

double Engine::max_force_residual() const {
  double m = 0;
  for (const auto& f : f_) m = std::max(m, f.x * f.x + f.y * f.y + f.z * f.z);
  return std::sqrt(m);
}

double Engine::solid_fraction() const { return s_.size() * M_PI / 6.0 / cell_.volume(); }

double Engine::potential_energy() const {
  double e = 0;
  for (const auto& c : contacts()) e += contact_.elastic_energy(c.overlap);
  return e;
}

Vec3 Engine::momentum() const {
  Vec3 p{0, 0, 0};
  for (const auto& v : u_) { p.x += v.x; p.y += v.y; p.z += v.z; }
  return p;
}

}  // namespace fl::granular
