#include "granular/engine/engine.hpp"

#include <cstdint>
#include <thread>

#include <algorithm>
#include <chrono>
#include <array>
#include <cmath>
#include <stdexcept>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "granular/model/cell_law.hpp"
#include "granular/engine/team_barrier.hpp"
#include "granular/engine/team_schedule.hpp"
#include "granular/kernels/grain_kernels.hpp"
#include "common/velocity_verlet.hpp"

namespace fl::granular {

namespace {
int thread_index() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}
// this thread's share [i0, i1) of n grains in a parallel region (static, contiguous)
std::pair<long, long> thread_range(long n) {
#ifdef _OPENMP
  const long t = omp_get_thread_num(), nt = omp_get_num_threads();
#else
  const long t = 0, nt = 1;
#endif
  return {n * t / nt, n * (t + 1) / nt};
}
}  // namespace

Engine::Engine(const HertzContact& contact, const LeesEdwardsCell& cell, std::vector<Vec3> s, std::vector<Vec3> u,
               const CellControl& control, const EngineOptions& opt)
    : Engine(Model{contact, opt}, [&] {
        State st;
        st.cell = cell;
        st.control = control;
        st.s = std::move(s);
        st.u = std::move(u);
        return st;
      }()) {}

Engine::Engine(const Model& model, State state) : model_(model), st_(std::move(state)) {
  const EngineOptions& opt = model_.options;
  const HertzContact& c = model_.contact;
  if (st_.s.size() < 2) throw std::invalid_argument("need at least 2 grains");
  if (st_.u.size() != st_.s.size()) throw std::invalid_argument("positions and velocities differ in number");
  check_material(c);  // first: a bad kappa also makes the default dt meaningless
  if (!(opt.dt > 0) || !std::isfinite(opt.dt)) throw std::invalid_argument("--dt (the time step) must be > 0 and finite");
  if (!(opt.skin > 0) || !(opt.skin <= 10)) throw std::invalid_argument("--skin (the Verlet skin) must be in (0, 10]");
  if (opt.threads < 1) throw std::invalid_argument("--threads must be >= 1");
  if (const unsigned hw = std::max(1u, std::thread::hardware_concurrency()); opt.threads > 4 * static_cast<int>(hw))
    throw std::invalid_argument("threads = " + std::to_string(opt.threads) + " is more than 4x the " + std::to_string(hw) +
                                " hardware threads of this machine (each thread needs a core of its own)");
#ifndef _OPENMP
  if (opt.threads > 1) throw std::invalid_argument("threads > 1 needs a build with OpenMP (this one has none)");
#endif
  if (st_.cell.min_width() < 2 * (1.0 + opt.skin))
    throw std::invalid_argument("cell too small for the cutoff: every width must exceed 2 (a + skin)");
  if (opt.backend.kernel == PairKernel::SimdRsqrt && opt.backend.simd != SimdTarget::Avx512)
    throw ParameterError("kernel", std::string("the force loop simd-rsqrt needs the AVX-512 loops; this run's are ") +
                                       to_string(opt.backend.simd));
  ws_.nl.use(opt.backend.simd);
  check_control(st_.control);
  if (st_.id.empty()) st_.id = sequential_ids(st_.s.size());
  check_ids(st_.id, st_.s.size());
  if (st_.memory.width < 0) throw std::invalid_argument("the per-contact memory width must be >= 0");
  k_ = c.coeffs();
  const std::size_t n = st_.s.size();
  ws_.upred = st_.u;
  ws_.disp.assign(n, {0, 0, 0});
  ws_.rows_store.assign(8 * n + 8, 0.0);
  ws_.rows = ws_.rows_store.data();
  ws_.rows += (8 - (reinterpret_cast<std::uintptr_t>(ws_.rows) / sizeof(double)) % 8) % 8;  // 64-byte aligned
  if (opt.threads > 1) ws_.foreign.assign(opt.threads, {});
  const bool exact = st_.has_dynamics && st_.f.size() == n;
  if (!exact) {
    for (int k = 0; k < 3; ++k) st_.erate[k] = st_.control.stress_axis[k] ? 0.0 : st_.control.rate_axis[k];
    st_.gdot = st_.control.stress_shear ? 0.0 : st_.control.shear_rate;
  }
  // The force loop and the list builder take the minimum image of |ds| < 1.5 without rounding calls:
  // positions far outside the cell (an unwrapped input file) are wrapped first. Positions within
  // 0.25 of it (a checkpoint written between two wraps) are left as they are: a restart stays exact.
  for (const Vec3& p : st_.s)
    if (!(p.x >= -0.25 && p.x < 1.25 && p.y >= -0.25 && p.y < 1.25 && p.z >= -0.25 && p.z < 1.25)) {
      wrap_positions();
      break;
    }
  rebuild();
  if (exact) {
    // the forces of the last step (evaluated with the predicted velocities): exact continuation
    if (st_.a.size() != n) { st_.a.assign(n, {0, 0, 0}); accelerations_from_forces(); }
  } else {
    st_.f.assign(n, {0, 0, 0});
    st_.a.assign(n, {0, 0, 0});
    refresh_forces();
  }
  st_.has_dynamics = true;
}

void check_control(const CellControl& c) {
  auto pos = [](double v, const char* what) {
    if (!(v > 0) || !std::isfinite(v)) throw std::invalid_argument(std::string(what) + " must be > 0 and finite");
  };
  // named by their flags (the scene keys are the same words: [cell] cell_mass, ...)
  pos(c.mass, "--cell-mass (c_W)");
  if (!(c.damping >= 0) || !std::isfinite(c.damping)) throw std::invalid_argument("--cell-damping must be >= 0 and finite");
  pos(c.max_rate, "--max-rate (the largest cell strain rate)");
  pos(c.relax_time, "--relax-time (tau_c)");
  pos(c.creep_rate, "--creep-rate (I_S)");
  pos(c.creep_stress, "--creep-stress (dtau_S)");
}

void Engine::set_control(const CellControl& c) {
  check_control(c);
  st_.control = c;
  for (int k = 0; k < 3; ++k)
    if (!c.stress_axis[k]) st_.erate[k] = c.rate_axis[k];
  if (!c.stress_shear) st_.gdot = c.shear_rate;
}

bool Engine::need_stress() const {
  const CellControl& c = st_.control;
  return c.stress_axis[0] || c.stress_axis[1] || c.stress_axis[2] || c.stress_shear;
}

bool Engine::finite() const {
  double s = 0;
  for (std::size_t i = 0; i < st_.s.size(); ++i) {
    const Vec3& u = st_.u[i];
    const Vec3& f = st_.f[i];
    s += (u.x + u.y + u.z + f.x + f.y + f.z) * 0;
  }
  return s == 0 && st_.stress.allFinite() && std::isfinite(st_.cell.L1 * st_.cell.L2 * st_.cell.L3 + st_.cell.tilt);
}

std::string Engine::blowup() const {
  double worst = 0;
  int axis = -1;
  for (int a = 0; a < 3; ++a)
    if (std::abs(st_.stress(a, a)) > worst) { worst = std::abs(st_.stress(a, a)); axis = a; }
  const double ke = kinetic_energy() / std::max<std::size_t>(1, size());
  std::string what;
  char b[200];
  if (worst > 1e3) {
    std::snprintf(b, sizeof b, "sigma_%d%d = %.3g P", axis + 1, axis + 1, st_.stress(axis, axis));
    what = b;
  } else if (ke > 1e2) {
    std::snprintf(b, sizeof b, "kinetic energy %.3g P a^3 per grain", ke);
    what = b;
  } else {
    return {};
  }
  std::snprintf(b, sizeof b, " in a pack held at P = 1: dt = %.3g is too large for the contact (kappa = %g: "
                "the default dt is %.3g, 1/40 of the contact period at 10 P a^2)",
                model_.options.dt, model_.contact.kappa, default_dt(model_.contact));
  return what + b;
}

CellFrame Engine::frame() const {
  return {st_.cell.L1, st_.cell.L2, st_.cell.L3, st_.cell.tilt, st_.erate[0], st_.erate[1], st_.erate[2], st_.gdot};
}

void Engine::wrap_positions() {
  for (auto& p : st_.s) { p.x = wrap01(p.x); p.y = wrap01(p.y); p.z = wrap01(p.z); }
}

void Engine::rebuild() {
  begin_rebuild(1);
  ws_.nl.rows(0);
  finish_rebuild();
}

void Engine::begin_rebuild(int parts) { ws_.nl.bin(st_.s, st_.cell, 1.0 + model_.options.skin, parts); }

void Engine::finish_rebuild() {
  ws_.nl.assemble();
  std::fill(ws_.disp.begin(), ws_.disp.end(), Vec3{0, 0, 0});
  list_built();
  memory_follows_list();
}

void Engine::memory_follows_list() {
  if (st_.memory.width == 0) return;
  st_.memory = remap(st_.memory, ws_.nl.owners(), ws_.nl.neighbors(), st_.id);
}

void Engine::keep_contact_memory(int width) {
  if (width < 0) throw std::invalid_argument("the per-contact memory width must be >= 0");
  if (width == st_.memory.width) return;
  if (st_.memory.width != 0 && width != 0)
    throw std::invalid_argument("this state keeps " + std::to_string(st_.memory.width) + " values per contact; " +
                                std::to_string(width) + " asked for (another contact law)");
  st_.memory = ContactMemory{};
  st_.memory.width = width;
  memory_follows_list();
}

double* Engine::contact_memory(int i, int j) {
  if (st_.memory.width == 0) return nullptr;
  if (i > j) std::swap(i, j);  // the half list holds the pair in the row of the lower index
  const auto& start = ws_.nl.start();
  const auto& nb = ws_.nl.neighbors();
  for (std::size_t k = start[std::size_t(i)]; k < start[std::size_t(i) + 1]; ++k)
    if (nb[k] == j) return st_.memory.at(k);
  return nullptr;
}

// What a list build resets besides the displacements (a team resets those part by part)
void Engine::list_built() {
  ws_.list_stale = false;
  ws_.cell_at_build = st_.cell;
  if (model_.options.threads > 1) partition();
}

void Engine::maybe_rebuild(double dmax2) {
  if (needs_rebuild(dmax2)) rebuild();
}

bool Engine::needs_rebuild(double dmax2) const { return needs_rebuild(dmax2, ws_.cell_at_build); }

bool Engine::needs_rebuild(double dmax2, const LeesEdwardsCell& c0) const {
  const LeesEdwardsCell& c = st_.cell;
  const double e1 = c.L1 / c0.L1 - 1, e2 = c.L2 / c0.L2 - 1, e3 = c.L3 / c0.L3 - 1;
  const double dg = c.gamma() - c0.gamma();
  const double skin = model_.options.skin;
  const double affine = std::sqrt(e1 * e1 + e2 * e2 + e3 * e3 + dg * dg) * (1.0 + skin);
  return 2 * std::sqrt(dmax2) + affine >= skin;
}

void Engine::advance_cell(double dt) {
  // h' = G h with G = diag(e) + gdot e1 e2: L_a' = e_a L_a, tilt' = e1 tilt + gdot L2
  LeesEdwardsCell& c = st_.cell;
  const double* er = st_.erate;
  const double tilt_rate = er[0] * c.tilt + st_.gdot * c.L2;
  c.L1 *= std::exp(er[0] * dt);
  c.L2 *= std::exp(er[1] * dt);
  c.L3 *= std::exp(er[2] * dt);
  c.tilt += tilt_rate * dt;
  // Lees-Edwards flip: same lattice, a2 -> a2 -/+ a1; scaled x1 picks up -/+ s2
  while (c.tilt > 0.5 * c.L1) {
    c.tilt -= c.L1;
    ++c.flips;
    for (auto& p : st_.s) p.x += p.y;
  }
  while (c.tilt < -0.5 * c.L1) {
    c.tilt += c.L1;
    --c.flips;
    for (auto& p : st_.s) p.x -= p.y;
  }
}


void Engine::compute_forces(const std::vector<Vec3>& uu) {
  const int n = static_cast<int>(st_.s.size());
  const double* rows = nullptr;
  if (reads_packed_rows(model_.options.backend.kernel)) {
    if (&uu != &ws_.upred || !ws_.rows_fresh) pack_rows(uu);  // else kick_drift packed them
    rows = ws_.rows;
  }
  ws_.rows_fresh = false;
  std::vector<Vec3>& f = st_.f;
  const bool zeroed = ws_.advanced;  // by the last kick (run())
  double S[7] = {0, 0, 0, 0, 0, 0, 0};
  const int nt = model_.options.threads;
#ifdef _OPENMP
  if (nt > 1) {
    // Thread t owns grains [part_t, part_t+1) (equal pair counts) and writes their forces directly.
    // With a half list (j > i) its contributions to other threads' grains (j >= part_t+1: with the
    // spatial order, the slabs at its boundaries) are appended to a short list, applied after the
    // barrier by the owners in thread order (deterministic for a given thread count).
    const std::vector<int>& b = ws_.part;
    std::vector<std::array<double, 7>> Sl(nt, std::array<double, 7>{0, 0, 0, 0, 0, 0, 0});
#pragma omp parallel num_threads(nt)
    {
      const int t = omp_get_thread_num();
      std::vector<ForeignForce>& mine = ws_.foreign[t];
      mine.clear();
      if (!zeroed) std::fill(f.begin() + b[t], f.begin() + b[t + 1], Vec3{0, 0, 0});
      pair_loop(b[t], b[t + 1], b[t + 1], &mine, uu.data(), rows, Sl[t].data());
#pragma omp barrier
      for (int q = 0; q < t; ++q)
        for (const ForeignForce& ff : ws_.foreign[q])
          if (ff.j >= b[t] && ff.j < b[t + 1]) { f[ff.j].x += ff.fx; f[ff.j].y += ff.fy; f[ff.j].z += ff.fz; }
    }
    for (int t = 0; t < nt; ++t)
      for (int q = 0; q < 7; ++q) S[q] += Sl[t][q];
  } else
#endif
  {
    if (!zeroed) std::fill(f.begin(), f.end(), Vec3{0, 0, 0});
    pair_loop(0, n, n, nullptr, uu.data(), rows, S);
  }
  ws_.contact_stress_sum << S[0], S[3], S[4], S[3], S[1], S[5], S[4], S[5], S[2];
  ws_.overlapping_pairs = static_cast<long>(S[6]);
}

// The force loop (pair_forces.hpp) over grains [i0, i1) with the predicted velocities (packed in
// rows for the vectorised kernel); forces on grains >= jsplit go to *foreign.
void Engine::pair_loop(int i0, int i1, int jsplit, std::vector<ForeignForce>* foreign, const Vec3* u, const double* rows,
                       double* S) {
  PairLoop L{st_.s.data(), u, st_.f.data(), ws_.nl.start().data(), ws_.nl.neighbors().data(),
             ws_.nl.owners().data(), rows, i0, i1, jsplit, foreign,
             frame(), k_, k_.cv != 0.0, model_.contact.clamp, ws_.sigma22_only};
  L.roots = model_.options.backend.roots;
  L.target = model_.options.backend.simd;
  pair_forces(model_.options.backend.kernel, L, S);
}

// packed rows {s, 0, u, 0}: one aligned 64-byte line per grain for the vectorised gather
void Engine::pack_rows(const std::vector<Vec3>& uu) { pack_rows(uu, 0, static_cast<int>(st_.s.size())); }

void Engine::pack_rows(const std::vector<Vec3>& uu, int i0, int i1) {
  double* r = ws_.rows + 8 * std::size_t(i0);
  for (int i = i0; i < i1; ++i, r += 8) {
    r[0] = st_.s[i].x; r[1] = st_.s[i].y; r[2] = st_.s[i].z; r[4] = uu[i].x; r[5] = uu[i].y; r[6] = uu[i].z;
  }
}

// m a = F - m G u (SLLOD) from the current forces and peculiar velocities, outside the step's
// fused loop (restarts, refresh_forces).
void Engine::accelerations_from_forces() {
  const double e1 = st_.erate[0], e2 = st_.erate[1], e3 = st_.erate[2], gd = st_.gdot;
  for (std::size_t i = 0; i < st_.s.size(); ++i) {
    const Vec3& v = st_.u[i];
    const Vec3& f = st_.f[i];
    st_.a[i] = {f.x - (e1 * v.x + gd * v.y), f.y - e2 * v.y, f.z - e3 * v.z};
  }
}

void Engine::refresh_forces() {
  compute_forces(st_.u);
  accelerations_from_forces();
  st_.stress = compute_stress();
}

// Reorder the grains along the cells of side ~1 (z, y, x major) so that neighbours are close in
// memory, and list them again.
void Engine::spatial_sort() {
  reorder();
  rebuild();
}

// The reordering alone (the positions wrapped): the list must be built again before the force loop.
void Engine::reorder() {
  const std::size_t n = st_.s.size();
  const LeesEdwardsCell& cell = st_.cell;
  const int nb[3] = {std::max(1, int(cell.L1)), std::max(1, int(cell.L2)), std::max(1, int(cell.L3))};
  std::vector<std::pair<long, int>> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = wrap01(st_.s[i].x), y = wrap01(st_.s[i].y), z = wrap01(st_.s[i].z);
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
  permute(st_.s); permute(st_.u); permute(st_.f); permute(st_.a); permute(ws_.upred);
  std::vector<GrainId> id(n);  // the ids go with their grains (the memory is keyed by them: remapped at the next build)
  for (std::size_t k = 0; k < n; ++k) id[k] = st_.id[std::size_t(key[k].second)];
  st_.id.swap(id);
  wrap_positions();
}

// ---------------------------------------------------------------- the step
void Engine::step() {
  canonical_bookkeeping(model_.options.threads > 1);  // with threads, the list after a sort as run() builds it
  VerletStages stages{*this};
  velocity_verlet_step(stages, model_.options.dt);  // kick_drift -> contact_forces -> kick_and_measure
  st_.time += model_.options.dt;
  ++st_.steps;
  control_cell();
}

// At absolute step counts (so restarts stay bit-identical): reorder the grains every
// sort_interval steps, and wrap the scaled positions into [0,1) every 500 steps (the force loop's
// minimum image needs |ds| < 1.5). With list_after_sort (threads > 1) the reordered grains are
// listed after the drift, by the step's rebuild (a team's in parts): run() and step() build the
// same list at the same point, so a team's run(n) gives the bits of n step() calls.
void Engine::canonical_bookkeeping(bool list_after_sort) {
  const long si = model_.options.sort_interval;
  if (si > 0 && st_.steps % si == 0) {
    if (list_after_sort) { reorder(); ws_.list_stale = true; } else spatial_sort();
  } else if (st_.steps % 500 == 0) {
    wrap_positions();
  }
}

// Stage 1: the cell strain drifts over the step (a first-order law has no cell momentum to kick),
// then the grains: half kick (u -> u_half), velocity predictor for the dashpots, drift with h^{-1}
// at mid-step, displacement since the list build.
void Engine::kick_drift(double dt) {
  const DriftStage stage = begin_drift(dt);
  const long nn = static_cast<long>(st_.s.size());
  double dmax2 = 0;
  const int nt = model_.options.threads;
  if (nt == 1) {
    dmax2 = granular::kick_drift(stage, 0, nn, model_.options.backend.simd);
  } else {
#pragma omp parallel num_threads(nt) reduction(max : dmax2)
    {
      const auto [i0, i1] = thread_range(nn);
      dmax2 = granular::kick_drift(stage, i0, i1, model_.options.backend.simd);
    }
  }
  ws_.dmax2 = dmax2;
  ws_.rows_fresh = stage.rows != nullptr;
}

// The cell's part of stage 1 (first half kick of an inertial cell, the strain over the step) and
// the grains' drift at the mid-step cell.
DriftStage Engine::begin_drift(double dt) {
  const CellControl& ctl = st_.control;
  if (ctl.law == CellLaw::Inertial) {
    // first half kick of the cell's controlled degrees of freedom: the drift uses the half-step rate
    for (int a = 0; a < 3; ++a)
      if (ctl.stress_axis[a]) st_.erate[a] = cell_first_kick(st_.erate[a], st_.cell_acc[a], dt, ctl.max_rate);
    if (ctl.shear_inertial()) st_.gdot = cell_first_kick(st_.gdot, st_.cell_acc[3], dt, ctl.max_rate);
  }
  const LeesEdwardsCell c0 = st_.cell;
  advance_cell(dt);
  const LeesEdwardsCell& c = st_.cell;
  ws_.flipped = c.flips != c0.flips;
  const double L1m = 0.5 * (c0.L1 + c.L1), L2m = 0.5 * (c0.L2 + c.L2), L3m = 0.5 * (c0.L3 + c.L3);
  // mid-step tilt in the (possibly flipped) current scaled frame: the old tilt seen in the new frame
  const double tilt_mid = 0.5 * (c0.tilt - (c.flips - c0.flips) * c0.L1 + c.tilt);
  const bool velocities = !ws_.advanced;
  return {st_.u.data(), st_.s.data(), st_.a.data(), ws_.upred.data(), ws_.disp.data(),
          reads_packed_rows(model_.options.backend.kernel) ? ws_.rows : nullptr, dt, 1.0 / L1m, 1.0 / L2m, 1.0 / L3m, tilt_mid,
          velocities};
}

// Stage 2: neighbours (rebuilt when the skin may be crossed, or after a flip), contact forces
// with the predicted velocities.
void Engine::contact_forces() {
  if (ws_.flipped) { wrap_positions(); rebuild(); ws_.rows_fresh = false; }
  else if (ws_.list_stale) rebuild();  // the grains were reordered at this step's start
  else maybe_rebuild(ws_.dmax2);
  compute_forces(ws_.upred);
}

// Stage 3: second half kick, m u' = F - m G u (with the predicted velocity), accelerations for the
// next step, and the stress of the step when a control needs it.
void Engine::kick_and_measure(double dt) {
  const bool stress_now = need_stress();
  const KickStage stage = kick_stage(dt);
  const long nn = static_cast<long>(st_.s.size());
  double k6[6] = {0, 0, 0, 0, 0, 0};
  const int nt = model_.options.threads;
  if (nt == 1) {
    granular::kick(stage, 0, nn, stress_now ? k6 : nullptr, model_.options.backend.simd);
  } else {
    std::vector<std::array<double, 6>> kt(nt, std::array<double, 6>{0, 0, 0, 0, 0, 0});
#pragma omp parallel num_threads(nt)
    {
      const auto [i0, i1] = thread_range(nn);
      granular::kick(stage, i0, i1, stress_now ? kt[thread_index()].data() : nullptr, model_.options.backend.simd);
    }
    for (int t = 0; t < nt; ++t)
      for (int q = 0; q < 6; ++q) k6[q] += kt[t][q];
  }
  if (stress_now) set_stress(k6);
  ws_.advanced = stage.advance;
}

KickStage Engine::kick_stage(double dt) {
  return {ws_.upred.data(), st_.f.data(), st_.u.data(), st_.a.data(), dt, st_.erate[0], st_.erate[1], st_.erate[2], st_.gdot,
          ws_.sigma22_only, ws_.advance_next};
}

// sigma = (sum F d n n + sum m u u) / V from the force loop's sums and the kick's k6 (xx yy zz xy xz yz)
void Engine::set_stress(const double* k6) {
  Mat3 K;
  K << k6[0], k6[3], k6[4], k6[3], k6[1], k6[5], k6[4], k6[5], k6[2];
  st_.stress = (ws_.contact_stress_sum + K) / st_.cell.volume();
}

// ---------------------------------------------------------------- the step on a thread team
// threads > 1: one parallel region for the whole run, the same stages as step() on every thread:
// drift and kick on equal grain counts, the pair loop on equal pair counts [part_t, part_t+1)
// (fixed between list builds), the list built and assembled in parts (a sort's too); the cell law
// and the sums on thread 0; four barriers a step and four more at a list build (TeamBarrier: brief
// spin, then sleep). Forces on another thread's grains
// go through its foreign list, applied in thread order, so a run is deterministic for a given
// thread count, and the same whether the team runs together or solo (team_schedule.hpp).
namespace {
// The rule of run() and run_team(): a step sums sigma_22 alone when that is all the cell law reads,
// except the run's last step, whose whole stress is what stress() shows after run().
bool lean_step(bool only_sigma22, long steps_after) { return only_sigma22 && steps_after > 0; }
}  // namespace

void Engine::run(long nsteps) {
  const int nt = model_.options.threads;
#ifdef _OPENMP
  if (nt > 1 && nsteps > 1) { run_team(nsteps); return; }
#endif
  (void)nt;
  const bool lean = only_sigma22_controlled();
  for (long k = 0; k < nsteps; ++k) {
    ws_.sigma22_only = lean_step(lean, nsteps - 1 - k);
    ws_.advance_next = k + 1 < nsteps;  // the last step leaves u and a of its end, as step() does
    step();
  }
  ws_.sigma22_only = false;
  ws_.advance_next = false;
}

// The steps inside run() sum only the stress components the cell law reads when that is sigma_22
// alone (procedure D): the other five contact sums cost ~15 % of the pair loop, and are needed only
// where stress() is read, after run() returns.
bool Engine::only_sigma22_controlled() const {
  const CellControl& c = st_.control;
  return !c.stress_axis[0] && c.stress_axis[1] && !c.stress_axis[2] && !c.stress_shear;
}

void Engine::partition() {
  const int nt = model_.options.threads, n = static_cast<int>(st_.s.size());
  const auto& start = ws_.nl.start();
  ws_.part.assign(nt + 1, n);
  const std::size_t total = start[n];
  ws_.part[0] = 0;
  for (int t = 1; t < nt; ++t) {
    const std::size_t target = total * static_cast<std::size_t>(t) / nt;
    ws_.part[t] = static_cast<int>(std::lower_bound(start.begin(), start.begin() + n, target) - start.begin());
  }
}

void Engine::run_team(long nsteps) {
#ifdef _OPENMP
  const int nt = model_.options.threads;
  const double dt = model_.options.dt;
  TeamBarrier barrier(nt);
  // each worker's sums on cache lines of its own: written in its stages, read by thread 0 after a barrier
  struct alignas(64) WorkerSums { double dmax = 0; std::array<double, 7> S{}; std::array<double, 6> K{}; };
  std::vector<WorkerSums> sums(nt);
  DriftStage drift{};
  bool stress_now = need_stress();
  LeesEdwardsCell built{};  // the cell of the last list build as of this step's start (thread 0 may rebuild)
  if (ws_.part.size() != std::size_t(nt) + 1) partition();
  const long nn = static_cast<long>(st_.s.size());

  // The stages of one step for worker v < nt: a thread of the team, or thread 0 playing every
  // worker in turn (solo). Drift and kick split the grains in equal counts, the pair loop in equal
  // pair counts (part); a worker's sums are its own, so both ways give the same bits.
  auto grains = [&](int v) { return std::pair<int, int>(int(nn * v / nt), int(nn * (v + 1) / nt)); };
  const bool lean = only_sigma22_controlled();
  long left = nsteps;  // steps after this one, counted by thread 0
  auto begin_step = [&] {
    ws_.sigma22_only = lean_step(lean, --left);
    ws_.advance_next = left > 0;
    canonical_bookkeeping(true);
    drift = begin_drift(dt);
    stress_now = need_stress();
    built = ws_.cell_at_build;
  };
  auto drift_part = [&](int v) {
    const auto [g0, g1] = grains(v);
    sums[v].dmax = granular::kick_drift(drift, g0, g1, model_.options.backend.simd);
  };
  auto rebuild_due = [&] {  // the same answer on every thread: the data stay fixed until the kick
    double dmax2 = 0;
    for (const WorkerSums& w : sums) dmax2 = std::max(dmax2, w.dmax);
    return ws_.list_stale || ws_.flipped || needs_rebuild(dmax2, built);
  };
  auto begin_list = [&] {
    if (ws_.flipped) wrap_positions();
    begin_rebuild(nt);
  };
  auto list_offsets = [&] {  // thread 0, once every part is listed: what the parts' copies need
    ws_.nl.offsets();
    list_built();
  };
  auto list_part = [&](int v) {
    ws_.nl.assemble_part(v);
    const auto [g0, g1] = grains(v);
    std::fill(ws_.disp.begin() + g0, ws_.disp.begin() + g1, Vec3{0, 0, 0});
    if (drift.rows && ws_.flipped) pack_rows(ws_.upred, g0, g1);  // the wrap moved s (else the drift's rows stand)
  };
  auto pair_part = [&](int v) {
    const int j0 = ws_.part[v], j1 = ws_.part[v + 1];
    std::vector<ForeignForce>& mine = ws_.foreign[v];
    mine.clear();
    if (drift.velocities) std::fill(st_.f.begin() + j0, st_.f.begin() + j1, Vec3{0, 0, 0});  // else the last kick zeroed f
    sums[v].S.fill(0.0);
    pair_loop(j0, j1, j1, &mine, ws_.upred.data(), drift.rows, sums[v].S.data());
  };
  auto kick_part = [&](int v) {
    const auto [g0, g1] = grains(v);
    // a grain's foreign forces in worker order, whoever applies them
    for (int q = 0; q < nt; ++q)
      for (const ForeignForce& ff : ws_.foreign[q])
        if (ff.j >= g0 && ff.j < g1) { st_.f[ff.j].x += ff.fx; st_.f[ff.j].y += ff.fy; st_.f[ff.j].z += ff.fz; }
    sums[v].K.fill(0.0);
    granular::kick(kick_stage(dt), g0, g1, stress_now ? sums[v].K.data() : nullptr, model_.options.backend.simd);
  };
  auto end_step = [&] {
    double S[7] = {0, 0, 0, 0, 0, 0, 0}, k6[6] = {0, 0, 0, 0, 0, 0};
    for (int q = 0; q < nt; ++q) {
      for (int c = 0; c < 7; ++c) S[c] += sums[q].S[c];
      for (int c = 0; c < 6; ++c) k6[c] += sums[q].K[c];
    }
    ws_.contact_stress_sum << S[0], S[3], S[4], S[3], S[1], S[5], S[4], S[5], S[2];
    ws_.overlapping_pairs = static_cast<long>(S[6]);
    if (stress_now) set_stress(k6);
    ws_.rows_fresh = false;
    ws_.advanced = ws_.advance_next;
    st_.time += dt;
    ++st_.steps;
    control_cell();
  };
  auto team_step = [&](int t) {
    if (t == 0) begin_step();
    barrier.wait();  // the cell of this step
    drift_part(t);
    barrier.wait();  // every grain drifted (rows packed)
    if (rebuild_due()) {
      if (t == 0) begin_list();
      barrier.wait();  // grains binned
      ws_.nl.rows(t);
      barrier.wait();  // every part listed
      if (t == 0) list_offsets();
      barrier.wait();  // the list's offsets and the partition
      list_part(t);
      barrier.wait();  // the new list
      if (st_.memory.width > 0) {
        if (t == 0) memory_follows_list();
        barrier.wait();  // the memory on the new list
      }
    }
    pair_part(t);
    barrier.wait();  // every worker's foreign forces listed
    kick_part(t);
    barrier.wait();  // every grain kicked
    if (t == 0) end_step();
  };
  auto solo_step = [&] {
    begin_step();
    for (int v = 0; v < nt; ++v) drift_part(v);
    if (rebuild_due()) {
      begin_list();
      for (int v = 0; v < nt; ++v) ws_.nl.rows(v);
      list_offsets();
      for (int v = 0; v < nt; ++v) list_part(v);
      memory_follows_list();
    }
    for (int v = 0; v < nt; ++v) pair_part(v);
    for (int v = 0; v < nt; ++v) kick_part(v);
    end_step();
  };

  // Segments of steps, planned and timed by thread 0 (team_schedule.hpp): together or solo.
  const TeamSchedule::Policy policy = model_.options.backend.team;
  TeamSchedule::Segment plan[2] = {{false, 0}, {false, 0}};  // by parity: a late reader never sees the next plan
  long done = 0;
  std::chrono::steady_clock::time_point seg_start{};
#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num();
    for (long seg = 0;; ++seg) {
      if (t == 0) {
        const auto now = std::chrono::steady_clock::now();
        if (seg > 0) ws_.team.record(plan[(seg - 1) & 1], std::chrono::duration<double>(now - seg_start).count());
        seg_start = now;
        plan[seg & 1] = ws_.team.next(nsteps - done, policy);
        done += plan[seg & 1].len;
      }
      barrier.wait();  // the plan of this segment
      const TeamSchedule::Segment my = plan[seg & 1];
      if (my.len == 0) break;
      if (!my.solo) {
        for (long k = 0; k < my.len; ++k) team_step(t);
      } else if (t == 0) {
        for (long k = 0; k < my.len; ++k) solo_step();
      }
    }
  }
  ws_.sigma22_only = false;
  ws_.advance_next = false;
#else
  (void)nsteps;
#endif
}

// Stage 4: the cell law. First-order: the rates of the next step from this step's stress.
// Inertial: the second half kick of the cell's degrees of freedom with the force V s - eta x'
// (x' predicted to the end of the step, as the grains' dashpots are), and the acceleration kept
// for the next step's first half kick.
void Engine::control_cell() {
  if (!need_stress()) return;
  const CellControl& ctl = st_.control;
  const Mat3& sg = st_.stress;
  const double V = st_.cell.volume();
  const bool inertial = ctl.law == CellLaw::Inertial;
  const double scale = 1.0 / (model_.contact.kappa * ctl.relax_time);
  // x' (half-step rate on entry), stress error s, dof index -> new rate
  auto law = [&](double rate, double s, int dof) {
    if (!inertial) return std::clamp(s * scale, -ctl.max_rate, ctl.max_rate);
    return cell_second_kick(rate, st_.cell_acc[dof], V, s, cell_inertia(dof), cell_damping_coeff(dof),
                            model_.options.dt, ctl.max_rate);
  };
  for (int a = 0; a < 3; ++a)
    if (ctl.stress_axis[a]) {
      if (!inertial && sg(a, a) < 0.5 * ctl.target_axis[a]) {
        // first-order law far below the target (a gas being compressed): the largest rate, whatever
        // kappa (the inertial law gets there by itself: the cap on |rate| bounds its free fall)
        st_.erate[a] = -ctl.max_rate;
      } else {
        st_.erate[a] = law(st_.erate[a], sg(a, a) - ctl.target_axis[a], a);
      }
    }
  if (ctl.stress_shear) {
    const double s12 = sg(0, 1) + ctl.tau;
    st_.gdot = ctl.shear_law == ShearLaw::Creep
                   ? std::clamp(ctl.creep_rate * s12 / ctl.creep_stress, -ctl.max_rate, ctl.max_rate)
                   : law(st_.gdot, s12, 3);
  }
}

// W = c_W N m L^2 (m = 1): with V = L^3 the breathing period is 2 pi sqrt(c_W) sound-crossing times
double Engine::cell_inertia(int dof) const {
  const LeesEdwardsCell& c = st_.cell;
  const double L = dof == 0 ? c.L1 : dof == 1 ? c.L2 : dof == 2 ? c.L3 : c.L2;
  return st_.control.mass * double(st_.s.size()) * L * L;
}

// eta = zeta_c 2 sqrt(W V M), M = 0.4 kappa P: zeta_c of the critical damping of the elastic breathing mode
double Engine::cell_damping_coeff(int dof) const {
  return st_.control.damping * 2.0 * std::sqrt(cell_inertia(dof) * st_.cell.volume() * 0.4 * model_.contact.kappa);
}

double Engine::cell_kinetic_energy() const {
  const CellControl& ctl = st_.control;
  if (ctl.law != CellLaw::Inertial) return 0;
  double k = 0;
  for (int a = 0; a < 3; ++a)
    if (ctl.stress_axis[a]) k += 0.5 * cell_inertia(a) * st_.erate[a] * st_.erate[a];
  if (ctl.shear_inertial()) k += 0.5 * cell_inertia(3) * st_.gdot * st_.gdot;
  return k;
}

// ---------------------------------------------------------------- FIRE
namespace {
// the inertial cell's controlled degrees of freedom: rate and acceleration of axis 0..2, shear 3
template <class F> void for_cell_dofs(const CellControl& c, F&& f) {
  if (c.law != CellLaw::Inertial) return;
  for (int a = 0; a < 3; ++a)
    if (c.stress_axis[a]) f(a);
  if (c.shear_inertial()) f(3);
}
}  // namespace

Engine::FireSums Engine::fire_sums() const {
  FireSums r{0, 0, 0};
  for (std::size_t i = 0; i < st_.u.size(); ++i) {
    const Vec3& u = st_.u[i];
    const Vec3& f = st_.f[i];
    r.power += f.x * u.x + f.y * u.y + f.z * u.z;
    r.v2 += u.x * u.x + u.y * u.y + u.z * u.z;
    r.f2 += f.x * f.x + f.y * f.y + f.z * f.z;
  }
  for_cell_dofs(st_.control, [&](int d) {
    const double W = cell_inertia(d), v = d < 3 ? st_.erate[d] : st_.gdot;
    r.power += W * st_.cell_acc[d] * v;  // F~ v~ = (W x'' / sqrt W)(sqrt W x')
    r.v2 += W * v * v;
    r.f2 += W * st_.cell_acc[d] * st_.cell_acc[d];
  });
  return r;
}

void Engine::fire_mix(double alpha, const FireSums& sums) {
  if (!(sums.f2 > 0)) return;
  const double c = alpha * std::sqrt(sums.v2 / sums.f2);  // alpha |v~| / |F~|
  for (std::size_t i = 0; i < st_.u.size(); ++i) {
    Vec3& u = st_.u[i];
    const Vec3& f = st_.f[i];
    u.x = (1 - alpha) * u.x + c * f.x;
    u.y = (1 - alpha) * u.y + c * f.y;
    u.z = (1 - alpha) * u.z + c * f.z;
  }
  const double cap = st_.control.max_rate;
  for_cell_dofs(st_.control, [&](int d) {
    // v~ = sqrt W x' and F~ = sqrt W x'': the mixing of v~ is the same mixing of x' with x''
    double& v = d < 3 ? st_.erate[d] : st_.gdot;
    v = std::clamp((1 - alpha) * v + c * st_.cell_acc[d], -cap, cap);
  });
}

void Engine::fire_freeze() {
  for (Vec3& u : st_.u) u = {0, 0, 0};
  for_cell_dofs(st_.control, [&](int d) { (d < 3 ? st_.erate[d] : st_.gdot) = 0; });
}

CellLaw parse_cell_law(const std::string& s) {
  if (s == "first-order") return CellLaw::FirstOrder;
  if (s == "inertial") return CellLaw::Inertial;
  throw std::invalid_argument("cell law must be 'first-order' or 'inertial', got '" + s + "'");
}
const char* to_string(CellLaw l) { return l == CellLaw::Inertial ? "inertial" : "first-order"; }

ShearLaw parse_shear_law(const std::string& s) {
  if (s == "cell") return ShearLaw::Cell;
  if (s == "creep") return ShearLaw::Creep;
  throw std::invalid_argument("shear law must be 'cell' or 'creep', got '" + s + "'");
}
const char* to_string(ShearLaw l) { return l == ShearLaw::Creep ? "creep" : "cell"; }

// ---------------------------------------------------------------- observables
Mat3 Engine::compute_stress(Mat3* contact_part) const { return compute_stress(contacts(), contact_part); }

Mat3 Engine::compute_stress(const std::vector<ContactRecord>& cs, Mat3* contact_part) const {
  Mat3 S = Mat3::Zero(), K = Mat3::Zero();
  for (const auto& c : cs) {
    Eigen::Vector3d nn(c.n.x, c.n.y, c.n.z);
    S += c.force * (1.0 - c.overlap) * nn * nn.transpose();
  }
  for (const auto& v : st_.u) {
    Eigen::Vector3d w(v.x, v.y, v.z);
    K += w * w.transpose();
  }
  const double V = st_.cell.volume();
  if (contact_part) *contact_part = S / V;
  return (S + K) / V;
}

std::vector<Engine::ContactRecord> Engine::contacts() const {
  std::vector<ContactRecord> out;
  const auto& start = ws_.nl.start();
  const auto& nb = ws_.nl.neighbors();
  const CellFrame P = frame();
  const bool clamp = model_.contact.clamp;
  for (std::size_t i = 0; i < st_.s.size(); ++i) {
    for (std::size_t k = start[i]; k < start[i + 1]; ++k) {
      const int j = nb[k];
      PairContact c;
      const bool hit = clamp ? pair_contact<true, true>(st_.s[i], st_.s[j], st_.u[i], st_.u[j], P, k_, c)
                             : pair_contact<true, false>(st_.s[i], st_.s[j], st_.u[i], st_.u[j], P, k_, c);
      if (hit) out.push_back({static_cast<int>(i), j, c.F, c.h, {c.nx, c.ny, c.nz}});
    }
  }
  return out;
}

double Engine::kinetic_energy() const {
  double k = 0;
  for (const auto& v : st_.u) k += norm2(v);
  return 0.5 * k;
}

double Engine::max_force_residual() const {
  double m = 0;
  for (const auto& f : st_.f) m = std::max(m, norm2(f));
  return std::sqrt(m);
}

double Engine::solid_fraction() const { return st_.s.size() * M_PI / 6.0 / st_.cell.volume(); }

double Engine::potential_energy() const {
  double e = 0;
  for (const auto& c : contacts()) e += model_.contact.elastic_energy(c.overlap);
  return e;
}

Vec3 Engine::momentum() const {
  Vec3 p{0, 0, 0};
  for (const auto& v : st_.u) p += v;
  return p;
}

}  // namespace fl::granular
