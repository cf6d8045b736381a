#include "granular/protocols/procedure_o.hpp"

#include <unistd.h>

#include <cstdio>

#include "common/interrupt.hpp"
#include "common/step_driver.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace fl::granular {

EquilibriumState equilibrium(const Engine& e, const EquilibriumTolerances& tol) {
  EquilibriumState st;
  st.max_force = e.max_force_residual();
  // the barostat's kinetic energy counts (an inertial cell still breathing is not at rest)
  st.kinetic_per_grain = (e.kinetic_energy() + e.cell_kinetic_energy()) / e.size();
  st.max_stress_error = 0;
  const Mat3& s = e.stress();
  for (int a = 0; a < 3; ++a)
    if (e.control().stress_axis[a])
      st.max_stress_error = std::max(st.max_stress_error, std::abs(s(a, a) / e.control().target_axis[a] - 1.0));
  // procedure S: sigma_12 = -tau (sign convention of the engine), error in units of P = 1
  if (e.control().stress_shear) st.max_stress_error = std::max(st.max_stress_error, std::abs(s(0, 1) + e.control().tau));
  st.reached = st.max_force < tol.force && st.max_stress_error < tol.stress && st.kinetic_per_grain < tol.kinetic;
  return st;
}

std::vector<Vec3> random_gas(std::size_t N, double phi0, std::mt19937_64& rng, double& L) {
  if (!(phi0 > 0 && phi0 <= 0.35)) throw std::invalid_argument("initial solid fraction phi0 must be in (0, 0.35]");
  L = std::cbrt(N * M_PI / 6.0 / phi0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  // grid of cells of side >= 1 for the overlap test
  const int nc = std::max(1, int(L));
  const double cs = L / nc;
  std::vector<std::vector<int>> grid(static_cast<std::size_t>(nc) * nc * nc);
  std::vector<Vec3> r;
  r.reserve(N);
  long attempts = 0;
  const long max_attempts = 1000 * static_cast<long>(N) + 100000;
  while (r.size() < N) {
    if (++attempts > max_attempts) throw std::runtime_error("could not place the random gas (phi0 too high)");
    // a large gas takes minutes to place: a signal stops it here too (nothing to save yet)
    if ((attempts & 4095) == 0 && interrupt_signal())
      throw Interrupted(interrupt_signal(), "procedure O stopped while placing the random gas (" + std::to_string(r.size()) +
                                                " of " + std::to_string(N) + " grains); no pack was written");
    const Vec3 p{U(rng) * L, U(rng) * L, U(rng) * L};
    const int cx = std::min(nc - 1, int(p.x / cs)), cy = std::min(nc - 1, int(p.y / cs)), cz = std::min(nc - 1, int(p.z / cs));
    bool ok = true;
    for (int dz = -1; dz <= 1 && ok; ++dz)
      for (int dy = -1; dy <= 1 && ok; ++dy)
        for (int dx = -1; dx <= 1 && ok; ++dx) {
          const int gx = (cx + dx + nc) % nc, gy = (cy + dy + nc) % nc, gz = (cz + dz + nc) % nc;
          for (int j : grid[(static_cast<std::size_t>(gz) * nc + gy) * nc + gx]) {
            double ddx = p.x - r[j].x, ddy = p.y - r[j].y, ddz = p.z - r[j].z;
            ddx -= L * std::nearbyint(ddx / L); ddy -= L * std::nearbyint(ddy / L); ddz -= L * std::nearbyint(ddz / L);
            if (ddx * ddx + ddy * ddy + ddz * ddz < 1.0) { ok = false; break; }
          }
        }
    if (!ok) continue;
    grid[(static_cast<std::size_t>(cz) * nc + cy) * nc + cx].push_back(static_cast<int>(r.size()));
    r.push_back(p);
  }
  return r;
}

// Memory: about 0.47 kB per grain (state, workspace, neighbour list, bins; measured as the max RSS
// of `granular bench --from <N = 500 pack> --replicate 2, 4, 8`: 7.1, 18.9, 124 MB at N = 4000,
// 32000, 256000). Counting 1 kB (a 2x margin), refuse before allocating what the machine lacks.
void check_memory_for(std::size_t N) {
  const double need = 1024.0 * double(N);
  const double have = double(::sysconf(_SC_PHYS_PAGES)) * double(::sysconf(_SC_PAGE_SIZE));
  if (have > 0 && need > 0.8 * have) {
    char b[200];
    std::snprintf(b, sizeof b, "N = %zu needs up to %.3g GB (0.5-1 kB per grain); this machine has %.3g GB", N, need / 1e9,
                  have / 1e9);
    throw std::invalid_argument(b);
  }
}

PrepareResult procedure_o(const PrepareOptions& o, const std::function<void(const Engine&, const EquilibriumState&)>& progress,
                          const std::function<void(const Engine&)>& sample, long sample_interval) {
  auto t0 = std::chrono::steady_clock::now();
  if (o.N < 2) throw std::invalid_argument("N must be >= 2");
  check_memory_for(o.N);
  std::mt19937_64 rng(o.seed);
  double L;
  std::vector<Vec3> r = random_gas(o.N, o.phi0, rng, L);
  LeesEdwardsCell cell;
  cell.L1 = cell.L2 = cell.L3 = L;
  std::vector<Vec3> s(o.N), u(o.N, {0, 0, 0});
  for (std::size_t i = 0; i < o.N; ++i) s[i] = cell.to_scaled(r[i]);
  CellControl ctl;
  for (int a = 0; a < 3; ++a) { ctl.stress_axis[a] = true; ctl.target_axis[a] = 1.0; }
  ctl.relax_time = o.relax_time;
  ctl.max_rate = o.max_rate;
  ctl.law = o.cell_law;
  ctl.mass = o.cell_mass;
  ctl.damping = o.cell_damping;
  EngineOptions eo;
  eo.dt = resolve_dt(o.dt, o.contact);
  eo.skin = o.skin;
  eo.threads = o.threads;
  eo.backend = o.backend;
  PrepareResult res;
  if (interrupt_signal())
    throw Interrupted(interrupt_signal(), "procedure O stopped after placing the random gas; no pack was written");
  res.engine = std::make_unique<Engine>(o.contact, cell, std::move(s), std::move(u), ctl, eo);
  Engine& e = *res.engine;
  StepRules rules;
  rules.max_steps = o.max_steps;
  rules.until_every = o.check_interval;
  rules.until = [&] { res.eq = equilibrium(e, o.tol); return res.eq.reached; };
  if (progress) rules.progress = [&] { progress(e, res.eq); };
  std::vector<StepObserver> obs;
  if (sample && sample_interval > 0) obs.push_back({sample_interval, true, [&](long) { sample(e); }});
  const DriveResult d = drive(e, rules, obs);
  if (d.reason == StopReason::Failure) throw std::runtime_error("procedure O: " + d.message);
  if (d.reason == StopReason::Interrupted)
    throw Interrupted(interrupt_signal(), "procedure O stopped at step " + std::to_string(e.steps()) +
                                              " before equilibrium; no pack was written (start it again)");
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace fl::granular
