// The vectorised force loop against the scalar reference (pair_forces.hpp), on every instruction set
// this CPU can run, and the engine's use of it.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <utility>
#include <random>
#include <vector>

#include "fixture_packs.hpp"
#include "granular/engine/engine.hpp"
#include "granular/kernels/neighbor_list.hpp"
#include "granular/kernels/pair_forces.hpp"

using namespace fl::granular;

namespace {

std::vector<SimdTarget> targets_here() {
  std::vector<SimdTarget> t{SimdTarget::Baseline};
#if defined(FL_MULTI_TARGET)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("x86-64-v3")) t.push_back(SimdTarget::Avx2);
  if (__builtin_cpu_supports("x86-64-v4")) t.push_back(SimdTarget::Avx512);
#endif
  return t;
}

// the vectorised loops this CPU runs: simd on every target, simd-rsqrt on AVX-512
std::vector<std::pair<PairKernel, SimdTarget>> vector_loops_here() {
  std::vector<std::pair<PairKernel, SimdTarget>> v;
  for (SimdTarget t : targets_here()) {
    v.push_back({PairKernel::Simd, t});
    if (t == SimdTarget::Avx512) v.push_back({PairKernel::SimdRsqrt, t});
  }
  return v;
}

// the packed rows {s, 0, u, 0} the vectorised loops read, 64-byte aligned inside `store`
double* packed_rows(const std::vector<Vec3>& s, const std::vector<Vec3>& u, std::vector<double>& store) {
  store.assign(8 * s.size() + 8, 0.0);
  double* r = store.data();
  r += (8 - (reinterpret_cast<std::uintptr_t>(r) / sizeof(double)) % 8) % 8;
  for (std::size_t i = 0; i < s.size(); ++i) {
    r[8 * i] = s[i].x; r[8 * i + 1] = s[i].y; r[8 * i + 2] = s[i].z;
    r[8 * i + 4] = u[i].x; r[8 * i + 5] = u[i].y; r[8 * i + 6] = u[i].z;
  }
  return r;
}

struct Evaluation {
  std::vector<Vec3> f;
  double S[7] = {0, 0, 0, 0, 0, 0, 0};
};

// Forces in a pack sheared to gamma = 0.3 at I = 0.03 (sigma_22 = P), so the cell is tilted and the
// contact network is a sheared one, with random peculiar velocities added (the dashpots matter),
// over the half list of cutoff 1.2.
struct PairScene {
  std::vector<Vec3> s, u;
  LeesEdwardsCell cell;
  NeighborList nl;
  CellFrame frame{};
  ContactCoeffs k;
  PairScene() {
    const Configuration& c = fl::granular::testing::fixture_pack(256, 1);
    CellControl ctl;
    ctl.shear_rate = 0.03;
    ctl.stress_axis[1] = true;
    EngineOptions o = testing::options();
    o.backend.kernel = PairKernel::Scalar;
    o.dt = default_dt(c.contact);
    Engine e(c.contact, c.cell, c.s, c.u, ctl, o);
    while (e.cell().gamma() < 0.3) e.run(100);
    REQUIRE(e.blowup().empty());
    cell = e.cell();
    s = e.scaled();
    for (auto& p : s) { p.x = wrap01(p.x); p.y = wrap01(p.y); p.z = wrap01(p.z); }
    std::mt19937_64 rng(5);
    std::normal_distribution<double> g(0.0, 0.05);
    u = e.velocities();
    for (auto& v : u) v = {v.x + g(rng), v.y + g(rng), v.z + g(rng)};
    nl.build(s, cell, 1.2);
    frame = {cell.L1, cell.L2, cell.L3, cell.tilt, 1e-3, -2e-3, 5e-4, 0.03};
    k = c.contact.coeffs();
  }
  double* pack_rows(std::vector<double>& store) const { return packed_rows(s, u, store); }
  Evaluation run(PairKernel kernel, SimdTarget target, bool damping, bool clamp, int i0 = 0, int i1 = -1,
                 bool compact = true, bool sigma22_only = false, std::vector<ForeignForce>* foreign = nullptr,
                 RootPlacement roots = auto_root_placement()) const {
    const int n = static_cast<int>(s.size());
    if (i1 < 0) i1 = n;
    Evaluation e;
    e.f.assign(s.size(), {0, 0, 0});
    std::vector<double> rows;
    const double* r = pack_rows(rows);
    ContactCoeffs kk = k;
    if (!damping) kk.cv = 0;
    PairLoop L{s.data(), u.data(), e.f.data(), nl.start().data(), nl.neighbors().data(), nl.owners().data(), r,
               i0, i1, foreign ? i1 : n, foreign, frame, kk, damping, clamp, sigma22_only, compact, roots};
    pair_forces(kernel, L, e.S, target);
    return e;
  }
};

}  // namespace

// The two loops round differently (fused multiply-adds): a contact's force then differs by the
// rounding of its overlap h = a - |r| (~eps a) times dF/dh, which for a stiff contact is ~1e-12 of
// the largest force. The bound per grain: 16 eps sum over its contacts (|F| + a |dF/dh|); a wrong
// lane, sign or term gives O(F).
std::vector<double> rounding_scale(const PairScene& sc, bool damping) {
  std::vector<double> w(sc.s.size(), 0.0);
  const double eps = std::numeric_limits<double>::epsilon();
  const auto& st = sc.nl.start();
  const auto& nb = sc.nl.neighbors();
  for (std::size_t i = 0; i < sc.s.size(); ++i)
    for (std::size_t q = st[i]; q < st[i + 1]; ++q) {
      const int j = nb[q];
      PairContact c;
      if (!pair_contact<true, false>(sc.s[i], sc.s[j], sc.u[i], sc.u[j], sc.frame, sc.k, c)) continue;
      const double sh = std::sqrt(c.h), hdot = (c.F - sc.k.ke * c.h * sh) / (sc.k.cv * std::sqrt(sh));
      double dFdh = 1.5 * sc.k.ke * sh;
      if (damping) dFdh += 0.25 * sc.k.cv * std::abs(hdot) / (std::sqrt(sh) * c.h);
      const double bound = 16 * eps * (std::abs(c.F) + dFdh);
      w[i] += bound;
      w[j] += bound;
    }
  return w;
}

TEST_CASE("the vectorised force loops give the scalar reference's forces to the rounding of the overlaps, and its stress to 1e-12, on every instruction set here") {
  const PairScene scene;
  for (bool damping : {true, false})
    for (bool clamp : {true, false}) {
      const Evaluation ref = scene.run(PairKernel::Scalar, SimdTarget::Baseline, damping, clamp);
      const std::vector<double> w = rounding_scale(scene, damping);
      double fscale = 0;
      for (const auto& f : ref.f) fscale = std::max({fscale, std::abs(f.x), std::abs(f.y), std::abs(f.z)});
      REQUIRE(ref.S[6] > 2.0 * scene.s.size());  // a contact network: > 2 contacts per grain (z > 4)
      REQUIRE(std::abs(scene.cell.tilt) > 0.05 * scene.cell.L1);
      const double sscale = std::max({std::abs(ref.S[0]), std::abs(ref.S[1]), std::abs(ref.S[2])});
      for (auto [k, t] : vector_loops_here()) {
        const Evaluation v = scene.run(k, t, damping, clamp);
        double worst = 0, worst_ratio = 0;
        for (std::size_t i = 0; i < ref.f.size(); ++i) {
          const double dfi = std::max({std::abs(v.f[i].x - ref.f[i].x), std::abs(v.f[i].y - ref.f[i].y),
                                       std::abs(v.f[i].z - ref.f[i].z)});
          worst = std::max(worst, dfi);
          worst_ratio = std::max(worst_ratio, w[i] > 0 ? dfi / w[i] : (dfi > 0 ? 1e300 : 0.0));
        }
        INFO(to_string(k) << " on " << to_string(t) << ", damping " << damping << ", clamp " << clamp << ": largest force difference " << worst
                          << " (" << worst / fscale << " of the largest force component " << fscale
                          << "; largest ratio to the rounding bound " << worst_ratio << ")");
        CHECK(worst_ratio <= 1.0);
        for (int q = 0; q < 6; ++q) CHECK(std::abs(v.S[q] - ref.S[q]) <= 1e-12 * sscale);
        CHECK(v.S[6] == ref.S[6]);
      }
    }
}

TEST_CASE("every force loop gives a finite force to a pair whose distance rounds to the contact distance (h = 0 to a few ulps)") {
  // two grains approaching along x at r_x = 1 - k 2^-53 (k = 0 .. 63: scaled 0.5 - k 2^-54 times L1 = 2,
  // exact), with r_y = 0 or 2^-27 (then d^2 = 1 - 2^-53 is reached too, whose square root a correctly
  // rounded sqrt gives below 1 and an estimate may round to 1): the overlap is 0 or a few ulps, where
  // 1/sqrt(h) is huge or infinite - an estimate of it must not turn into NaN
  const ContactCoeffs k = fl::granular::testing::fixture_pack(64, 4).contact.coeffs();
  const CellFrame frame{2.0, 2.0, 3.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  const std::size_t start[3] = {0, 1, 1};
  const int nb[1] = {1}, pi[1] = {0};
  std::vector<std::pair<PairKernel, SimdTarget>> loops = vector_loops_here();
  loops.push_back({PairKernel::Scalar, SimdTarget::Baseline});
  int touching = 0;
  for (double yoff : {0.0, std::ldexp(1.0, -28)}) {
    std::vector<Vec3> s{{0.0, 0.2, 0.3}, {0.5, 0.2 + yoff, 0.3}}, u{{0.01, 0, 0}, {-0.01, 0, 0}};
    for (int step = 0; step < 64; ++step, s[1].x = std::nextafter(s[1].x, 0.0)) {
      std::vector<double> store;
      const double* r = packed_rows(s, u, store);
      for (auto [kern, t] : loops)
        for (bool clamp : {true, false}) {
          std::vector<Vec3> f(2, {0, 0, 0});
          double S[7] = {0, 0, 0, 0, 0, 0, 0};
          PairLoop L{s.data(), u.data(), f.data(), start, nb, pi, r, 0, 2, 2, nullptr, frame, k, true, clamp};
          pair_forces(kern, L, S, t);
          INFO(to_string(kern) << " on " << to_string(t) << ", clamp " << clamp << ", r_y " << 2 * yoff << ", step " << step);
          CHECK(std::isfinite(f[0].x));
          CHECK(std::isfinite(f[1].x));
          CHECK(std::isfinite(S[0]));
          if (clamp) CHECK(f[1].x >= 0);  // repulsive or nothing
          touching += kern == PairKernel::Scalar && S[6] > 0;
        }
    }
  }
  CHECK(touching > 0);  // the sweep really reached overlapping pairs
}

TEST_CASE("the vectorised force loops over two grain ranges send the forces on the other range to the foreign list") {
  const PairScene scene;
  const int n = static_cast<int>(scene.s.size()), half = n / 2;
  const Evaluation ref = scene.run(PairKernel::Scalar, SimdTarget::Baseline, true, true);
  for (auto [k, t] : vector_loops_here()) {
    // grains [0, half) with jsplit = half: forces on j >= half go to the foreign list
    std::vector<Vec3> f(n, {0, 0, 0});
    std::vector<ForeignForce> foreign;
    std::vector<double> rows;
    const double* r = scene.pack_rows(rows);
    double S[7] = {0, 0, 0, 0, 0, 0, 0};
    PairLoop A{scene.s.data(), scene.u.data(), f.data(), scene.nl.start().data(), scene.nl.neighbors().data(),
               scene.nl.owners().data(), r, 0, half, half, &foreign,
               scene.frame, scene.k, true, true};
    pair_forces(k, A, S, t);
    for (const Vec3& fj : std::vector<Vec3>(f.begin() + half, f.end())) CHECK((fj.x == 0 && fj.y == 0 && fj.z == 0));
    REQUIRE(!foreign.empty());
    PairLoop B = A;
    B.i0 = half; B.i1 = n; B.jsplit = n; B.foreign = nullptr;
    pair_forces(k, B, S, t);
    for (const ForeignForce& ff : foreign) { f[ff.j].x += ff.fx; f[ff.j].y += ff.fy; f[ff.j].z += ff.fz; }
    double worst = 0, scale = 0;
    for (int i = 0; i < n; ++i) {
      worst = std::max({worst, std::abs(f[i].x - ref.f[i].x), std::abs(f[i].y - ref.f[i].y), std::abs(f[i].z - ref.f[i].z)});
      scale = std::max({scale, std::abs(ref.f[i].x), std::abs(ref.f[i].y), std::abs(ref.f[i].z)});
    }
    INFO(to_string(k) << " on " << to_string(t) << ": largest force difference " << worst << " (largest force " << scale << ")");
    CHECK(worst <= 1e-10 * scale);  // the split changes no rounding but the other loop's (test above)
    CHECK(S[6] == ref.S[6]);
  }
}

TEST_CASE("on AVX-512 the loops over the compacted contacts give the bits of the loops over every list entry: forces, stress sums, count, foreign forces, with the roots on either unit") {
  const PairScene scene;
  const int n = static_cast<int>(scene.s.size());
  int compared = 0;
  for (auto [k, t] : vector_loops_here()) {
    if (t != SimdTarget::Avx512) continue;
    for (RootPlacement roots : {RootPlacement::Divider, RootPlacement::Mixed}) {
      for (bool damping : {true, false})
        for (bool clamp : {true, false})
          for (bool s22 : {false, true})
            for (int i0 : {0, n / 3}) {  // the whole list, and a range whose forces on j >= i1 go to the foreign list
              const int i1 = i0 == 0 ? n : 2 * n / 3;
              std::vector<ForeignForce> fa, fb;
              const Evaluation a = scene.run(k, t, damping, clamp, i0, i1, false, s22, i0 == 0 ? nullptr : &fa);
              const Evaluation b = scene.run(k, t, damping, clamp, i0, i1, true, s22, i0 == 0 ? nullptr : &fb, roots);
              INFO(to_string(k) << ", roots " << to_string(roots) << ", damping " << damping << ", clamp " << clamp << ", sigma22 only " << s22 << ", grains " << i0 << ".." << i1);
              int differ = 0;
              for (int i = 0; i < n; ++i) differ += a.f[i].x != b.f[i].x || a.f[i].y != b.f[i].y || a.f[i].z != b.f[i].z;
              CHECK(differ == 0);
              for (int q = 0; q < 7; ++q) CHECK(a.S[q] == b.S[q]);
              REQUIRE(fa.size() == fb.size());
              for (std::size_t q = 0; q < fa.size(); ++q)
                CHECK((fa[q].j == fb[q].j && fa[q].fx == fb[q].fx && fa[q].fy == fb[q].fy && fa[q].fz == fb[q].fz));
              CHECK((i0 == 0 || !fa.empty()));
              CHECK(a.S[6] > 0);  // contacts, and (the list's cutoff 1.2) entries out of contact between them
              ++compared;
            }
    }
  }
  if (compared == 0) WARN("no AVX-512 on this CPU: the compacted loops are not compiled in or not run here");
}

TEST_CASE("a sheared run with a vectorised kernel follows the scalar one (same contacts, stress within 1e-9 after 100 steps)") {
  const Configuration& c = fl::granular::testing::fixture_pack(256, 1);
  CellControl ctl;
  ctl.shear_rate = 0.03;
  ctl.stress_axis[1] = true;
  std::vector<PairKernel> kernels{PairKernel::Simd};
#if defined(FL_MULTI_TARGET)
  if (testing::backend().simd == SimdTarget::Avx512) kernels.push_back(PairKernel::SimdRsqrt);
#endif
  for (PairKernel k : kernels) {
    EngineOptions a = testing::options(), b = testing::options();
    a.backend.kernel = PairKernel::Scalar;
    b.backend.kernel = k;
    Engine A(c.contact, c.cell, c.s, c.u, ctl, a), B(c.contact, c.cell, c.s, c.u, ctl, b);
    A.run(100);
    B.run(100);
    INFO("sigma_12: scalar " << A.stress()(0, 1) << ", " << to_string(k) << " " << B.stress()(0, 1));
    CHECK(B.overlapping_pairs() == A.overlapping_pairs());
    CHECK(std::abs(B.stress()(0, 1) - A.stress()(0, 1)) < 1e-9);
    CHECK(std::abs(B.stress()(1, 1) - A.stress()(1, 1)) < 1e-9);
  }
}

TEST_CASE("the backend's settings name an instruction set, a force loop, a root placement and a team policy, and refuse another name naming the parameter") {
  const SimdTarget w = widest_simd_target();
  CHECK_THROWS_WITH(pair_kernel_named("fast", w), Catch::Contains("'auto', 'scalar', 'simd' or 'simd-rsqrt'"));
  CHECK(pair_kernel_named("scalar", w) == PairKernel::Scalar);
  // simd-rsqrt where the AVX-512 loops run, a clear refusal elsewhere (never a silent fallback)
  bool avx512_loops = false;
#if defined(FL_MULTI_TARGET)
  avx512_loops = widest_simd_target() == SimdTarget::Avx512;
#endif
  if (avx512_loops) CHECK(pair_kernel_named("simd-rsqrt", w) == PairKernel::SimdRsqrt);
  else CHECK_THROWS_WITH(pair_kernel_named("simd-rsqrt", w), Catch::Contains("needs the AVX-512 loops"));
  CHECK_THROWS_WITH(pair_kernel_named("simd-rsqrt", SimdTarget::Baseline), Catch::Contains("needs the AVX-512 loops"));
  CHECK(pair_kernel_named("auto", w) == Backend{}.kernel);
  const std::string t = to_string(w);
  CHECK((t == "baseline" || t == "avx2" || t == "avx512"));
  // the backend as a program resolves it: every setting checked, the error naming its parameter
  CHECK(resolve_backend({}).simd == w);
  CHECK(resolve_backend({"baseline", "scalar", "divider", "solo"}).team == TeamSchedule::Policy::Solo);
  for (const auto& [bad, name] : std::vector<std::pair<BackendSettings, std::string>>{
           {{"sse9", "auto", "auto", "auto"}, "simd"}, {{"auto", "fast", "auto", "auto"}, "kernel"},
           {{"auto", "auto", "abacus", "auto"}, "roots"}, {{"auto", "auto", "auto", "sometimes"}, "team"}}) {
    try {
      resolve_backend(bad);
      FAIL("resolve_backend accepted a bad " << name);
    } catch (const ParameterError& e) {
      CHECK(e.parameter == name);
    }
  }
}

TEST_CASE("the Verlet skin changes no bit of a sheared trajectory (out-of-contact entries add exact zeros)") {
  const Configuration& c = fl::granular::testing::fixture_pack(256, 1);
  CellControl ctl;
  ctl.shear_rate = 0.05;
  ctl.stress_axis[1] = true;
  std::vector<PairKernel> kernels{PairKernel::Scalar, PairKernel::Simd};
#if defined(FL_MULTI_TARGET)
  if (testing::backend().simd == SimdTarget::Avx512) kernels.push_back(PairKernel::SimdRsqrt);
#endif
  for (PairKernel k : kernels) {
    EngineOptions a = testing::options(), b = testing::options();
    a.backend.kernel = b.backend.kernel = k;
    a.skin = 0.1;
    b.skin = 0.3;
    Engine A(c.contact, c.cell, c.s, c.u, ctl, a), B(c.contact, c.cell, c.s, c.u, ctl, b);
    A.run(3000);
    B.run(3000);
    INFO(to_string(k) << ": list builds " << A.neighbor_builds() << " (skin 0.1) and " << B.neighbor_builds() << " (0.3)");
    REQUIRE(A.neighbor_builds() > B.neighbor_builds());  // the two lists really differ
    CHECK(A.stress()(0, 1) == B.stress()(0, 1));
    CHECK(A.stress()(1, 1) == B.stress()(1, 1));
    CHECK(A.cell().L2 == B.cell().L2);
    bool same = true;
    for (std::size_t i = 0; i < A.size(); ++i)
      same = same && A.scaled()[i].x == B.scaled()[i].x && A.velocities()[i].y == B.velocities()[i].y;
    CHECK(same);
  }
}
