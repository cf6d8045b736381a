// The 3D engine (docs/granular.md): contact law, cell, neighbour search, stress, procedure O, files.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <filesystem>
#include <fstream>
#include <random>

#include "granular/observe/analysis.hpp"
#include "granular/io/configuration.hpp"
#include "granular/protocols/procedure_o.hpp"
#include "granular/io/scene.hpp"
#include "fixture_packs.hpp"
#include "granular/model/cell_law.hpp"
#include "granular/engine/team_schedule.hpp"

using namespace fl::granular;

namespace {
// An independent integration of the two-grain collision: RK4 with a tiny fixed step.
double restitution_rk4(const HertzContact& c, double v0) {
  auto acc = [&](double h, double v) {
    const double hp = std::max(h, 0.0);
    return -2.0 * (c.elastic_coeff() * hp * std::sqrt(hp) + c.viscous_coeff() * std::pow(hp, 0.25) * v);
  };
  const double tc = std::pow(1.0 / (c.E() * c.E() * v0), 0.2);
  const double dt = tc * 2e-5;
  double h = 0, v = v0;
  for (long k = 0; k < 100000000; ++k) {
    const double k1h = v, k1v = acc(h, v);
    const double k2h = v + 0.5 * dt * k1v, k2v = acc(h + 0.5 * dt * k1h, v + 0.5 * dt * k1v);
    const double k3h = v + 0.5 * dt * k2v, k3v = acc(h + 0.5 * dt * k2h, v + 0.5 * dt * k2v);
    const double k4h = v + dt * k3v, k4v = acc(h + dt * k3h, v + dt * k3v);
    const double hn = h + dt / 6 * (k1h + 2 * k2h + 2 * k3h + k4h), vn = v + dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (hn < 0) {  // separation: interpolate the velocity at h = 0
      const double th = h / (h - hn);
      return -(v + th * (vn - v)) / v0;
    }
    h = hn; v = vn;
    if (k * dt > 50 * tc) return 0.0;  // sticks
  }
  return 0.0;
}

std::unique_ptr<Engine> gas_engine(std::size_t N, double phi, double vscale, unsigned seed, const HertzContact& c,
                                   const CellControl& ctl = {}, double dt = 0) {
  std::mt19937_64 rng(seed);
  double L;
  auto r = random_gas(N, phi, rng, L);
  LeesEdwardsCell cell;
  cell.L1 = cell.L2 = cell.L3 = L;
  std::vector<Vec3> s(N), u(N);
  std::normal_distribution<double> g(0.0, vscale);
  Vec3 mean{0, 0, 0};
  for (std::size_t i = 0; i < N; ++i) {
    s[i] = cell.to_scaled(r[i]);
    u[i] = {g(rng), g(rng), g(rng)};
    mean.x += u[i].x / N; mean.y += u[i].y / N; mean.z += u[i].z / N;
  }
  for (auto& v : u) { v.x -= mean.x; v.y -= mean.y; v.z -= mean.z; }
  EngineOptions eo = testing::options();
  eo.dt = dt > 0 ? dt : default_dt(c);
  return std::make_unique<Engine>(c, cell, s, u, ctl, eo);
}

const Engine& packing256() {
  static std::unique_ptr<Engine> e = testing::engine_of(testing::fixture_pack(256, 3));
  return *e;
}
}  // namespace

TEST_CASE("two-grain collision: e_N(zeta) in both conventions matches an independent integration") {
  for (auto conv : {DampingConvention::Tangent, DampingConvention::Secant}) {
    for (double z : {0.05, 0.25, 0.55}) {
      HertzContact c;
      c.zeta = z;
      c.convention = conv;
      const double e = collide(c).e_N, e2 = restitution_rk4(c, 1.0);
      INFO(to_string(conv) << " zeta = " << z << ": " << e << " vs " << e2);
      CHECK(e == Approx(e2).epsilon(1e-6));
    }
  }
}

TEST_CASE("the default (secant) convention reproduces the paper's four e_N within 2%") {
  // Sec. III.B.3, from docs/data/paper_values.json (the paper's two digits: 2% covers their rounding)
  std::ifstream f(FRICTIONLESS_SOURCE_DIR "/docs/data/paper_values.json");
  REQUIRE(f);
  const auto rows = nlohmann::json::parse(f).at("e_N").at("rows");
  REQUIRE(rows.size() == 4);
  HertzContact c;
  REQUIRE(c.convention == DampingConvention::Secant);
  for (const auto& row : rows) {
    c.zeta = row.at("zeta").get<double>();
    const double e = collide(c).e_N, paper = row.at("e_N").get<double>();
    INFO("zeta = " << c.zeta << ": e_N = " << e << ", paper " << paper);
    CHECK(e == Approx(paper).epsilon(0.02));
  }
  // the tangent reading of Eq. 2 does not: at zeta = 0.98 the pair sticks
  c.convention = DampingConvention::Tangent;
  c.zeta = 0.98;
  CollisionResult r = collide(c);
  CHECK(r.sticks);
  CHECK(r.e_N == 0.0);
}

TEST_CASE("e_N does not depend on the impact velocity") {
  HertzContact c;
  c.zeta = 0.25;
  const double e1 = collide(c, 1.0).e_N;
  for (double v : {1e-3, 1e-2, 0.1, 10.0}) CHECK(collide(c, v).e_N == Approx(e1).epsilon(1e-6));
  CHECK(zeta_for_restitution(e1, c.convention) == Approx(0.25).epsilon(1e-6));
}

TEST_CASE("zeta = 0: total energy is conserved without drift over 1e6 steps") {
  // a small dense packing (procedure O), then undamped with random velocities: a vibrating,
  // rearranging contact network at the default time step
  PrepareOptions o;
  o.backend = testing::backend();
  o.N = 32;
  o.seed = 2;
  auto e0 = std::move(procedure_o(o).engine);
  Configuration c = snapshot(*e0, 2);
  std::mt19937_64 rng(4);
  std::normal_distribution<double> g(0.0, 0.03);
  for (auto& u : c.u) u = {g(rng), g(rng), g(rng)};
  c.contact.zeta = 0;
  EngineOptions eo = e0->options();
  // Half the default step: at the default step the error is ~1e-3 and random-walks with each
  // contact that opens or closes (the Hertz force is not smooth at h = 0); docs/granular.md.
  eo.dt *= 0.5;
  Engine e(c.contact, c.cell, c.s, c.u, CellControl{}, eo);
  const double E0 = e.kinetic_energy() + e.potential_energy();
  double max_first = 0, max_second = 0;
  const long n = 1000000, chunk = 1000;
  for (long k = 0; k < n / chunk; ++k) {
    e.run(chunk);
    const double dE = std::abs(e.kinetic_energy() + e.potential_energy() - E0) / E0;
    double& m = k < n / chunk / 2 ? max_first : max_second;
    m = std::max(m, dE);
  }
  INFO("max relative energy error: first half " << max_first << ", second half " << max_second);
  CHECK(max_first < 1e-3);
  CHECK(max_second < 1.5 * max_first);
}

TEST_CASE("momentum is conserved to round-off with and without shear") {
  for (double gdot : {0.0, 0.2}) {
    HertzContact c;
    CellControl ctl;
    ctl.shear_rate = gdot;
    auto e = gas_engine(64, 0.3, 0.3, 7, c, ctl);
    e->run(20000);
    const Vec3 p = e->momentum();
    INFO("gdot = " << gdot);
    CHECK(std::abs(p.x) + std::abs(p.y) + std::abs(p.z) < 1e-11);
  }
}

TEST_CASE("Galilean and Lees-Edwards invariance: a uniform shift or boost changes no relative motion") {
  HertzContact c;
  CellControl ctl;
  ctl.shear_rate = 0.1;
  auto a = gas_engine(64, 0.3, 0.3, 9, c, ctl);
  // the same system translated by a constant vector, and boosted along the vorticity axis x3
  Configuration cb = snapshot(*a, 0);
  for (auto& s : cb.s) { s.x += 0.123; s.y += 0.31; s.z += 0.77; }
  for (auto& u : cb.u) u.z += 0.05;
  EngineOptions eo = a->options();
  eo.sort_interval = 0;
  EngineOptions ea = eo;
  Engine A(a->contact(), a->cell(), snapshot(*a, 0).s, snapshot(*a, 0).u, ctl, ea);
  Engine B(a->contact(), a->cell(), cb.s, cb.u, ctl, eo);
  A.run(3000);
  B.run(3000);
  double worst = 0;
  for (std::size_t i = 0; i < A.size(); ++i) {
    worst = std::max(worst, std::abs(A.forces()[i].x - B.forces()[i].x) + std::abs(A.forces()[i].y - B.forces()[i].y) +
                                std::abs(A.forces()[i].z - B.forces()[i].z));
    CHECK(B.velocities()[i].z - A.velocities()[i].z == Approx(0.05).margin(1e-9));
  }
  CHECK(worst < 1e-8);
}

TEST_CASE("stress tensor: virial of a hand-built configuration equals the analytic value") {
  HertzContact c;
  LeesEdwardsCell cell;
  cell.L1 = cell.L2 = cell.L3 = 6.0;
  const double h = 0.01;  // overlap along the (1,1,0)/sqrt2 direction
  const double d = 1.0 - h;
  std::vector<Vec3> r{{2.0, 2.0, 2.0}, {2.0 + d / std::sqrt(2.0), 2.0 + d / std::sqrt(2.0), 2.0}};
  std::vector<Vec3> s{cell.to_scaled(r[0]), cell.to_scaled(r[1])}, u{{0.1, 0, 0}, {0, 0, 0}};
  EngineOptions eo = testing::options();
  Engine e(c, cell, s, u, CellControl{}, eo);
  Mat3 contact_part;
  Mat3 sig = e.compute_stress(&contact_part);
  const double F = c.elastic_force(h) + c.viscous_coeff() * std::pow(h, 0.25) * (0.1 / std::sqrt(2.0));
  const double V = 216.0;
  CHECK(contact_part(0, 1) == Approx(F * d * 0.5 / V).epsilon(1e-10));
  CHECK(contact_part(0, 0) == Approx(F * d * 0.5 / V).epsilon(1e-10));
  CHECK(contact_part(2, 2) == Approx(0.0).margin(1e-15));
  CHECK(sig(0, 0) - contact_part(0, 0) == Approx(0.01 / V).epsilon(1e-12));  // kinetic m u u / V
}

TEST_CASE("stress tensor: the contact part equals -(1/V) dE/d(strain) on a random packing") {
  const Engine& p = packing256();
  Configuration c0 = snapshot(p, 0);
  for (auto& u : c0.u) u = {0, 0, 0};  // elastic forces only
  auto energy = [&](int comp, double eps) {
    LeesEdwardsCell cell = c0.cell;
    if (comp == 0) cell.L1 *= 1 + eps;
    if (comp == 1) cell.L2 *= 1 + eps;
    if (comp == 2) cell.L3 *= 1 + eps;
    if (comp == 3) cell.tilt += eps * cell.L2;  // simple shear x1 += eps x2
    EngineOptions eo = testing::options();
    Engine e(c0.contact, cell, c0.s, c0.u, CellControl{}, eo);
    return e.potential_energy();
  };
  EngineOptions eo = testing::options();
  Engine e0(c0.contact, c0.cell, c0.s, c0.u, CellControl{}, eo);
  Mat3 sc;
  e0.compute_stress(&sc);
  const double V = c0.cell.volume(), eps = 1e-7;
  const int idx[4][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}};
  for (int comp = 0; comp < 4; ++comp) {
    const double dEde = (energy(comp, eps) - energy(comp, -eps)) / (2 * eps);
    INFO("component " << comp << ": -dE/de / V = " << -dEde / V << ", virial = " << sc(idx[comp][0], idx[comp][1]));
    CHECK(-dEde / V == Approx(sc(idx[comp][0], idx[comp][1])).epsilon(1e-5).margin(1e-7));
  }
}

TEST_CASE("neighbour list never misses a contact under shear, compression and rebuilds") {
  HertzContact c;
  CellControl ctl;
  ctl.shear_rate = 2.0;   // fast shear: several Lees-Edwards flips
  for (int a = 0; a < 3; ++a) ctl.rate_axis[a] = -2e-3;  // compressing
  auto e = gas_engine(64, 0.33, 0.5, 11, c, ctl, 2e-3);
  NeighborList brute;
  long missed = 0, checks = 0;
  const long flips0 = e->cell().flips;
  for (int k = 0; k < 1500; ++k) {
    e->step();
    brute.build_brute(e->scaled(), e->cell(), 1.0);
    const std::size_t in_contact_brute = brute.pairs();
    const std::size_t in_contact_engine = e->contacts().size();
    missed += static_cast<long>(in_contact_brute) - static_cast<long>(in_contact_engine);
    ++checks;
  }
  INFO("flips " << e->cell().flips - flips0 << ", list builds " << e->neighbor_builds());
  CHECK(missed == 0);
  CHECK(e->cell().flips - flips0 >= 2);
  CHECK(e->neighbor_builds() > 10);
}

TEST_CASE("procedure O at N = 256: equilibrium criteria met, random close packing, isostatic backbone") {
  const Engine& e = packing256();
  EquilibriumState eq = equilibrium(e, EquilibriumTolerances{});
  CHECK(eq.reached);
  CHECK(eq.max_force < 1e-4);
  CHECK(eq.max_stress_error < 1e-4);
  CHECK(eq.kinetic_per_grain < 1e-8);
  PackingStats st = analyze(e);
  INFO("phi = " << st.phi << ", z_backbone = " << st.z_backbone << ", rattlers " << st.rattler_fraction);
  CHECK(st.phi > 0.62);
  CHECK(st.phi < 0.65);
  CHECK(st.z_backbone == Approx(6.0).margin(0.3));
  CHECK(st.rattler_fraction < 0.05);
}

TEST_CASE("a restart from a configuration file reproduces the run bit for bit") {
  HertzContact c;
  CellControl ctl;
  ctl.shear_rate = 0.05;
  ctl.stress_axis[1] = true;
  const Engine& p = packing256();
  Configuration c0 = snapshot(p, 3);
  EngineOptions eo = p.options();
  eo.sort_interval = 700;
  Engine A(c0.contact, c0.cell, c0.s, c0.u, ctl, eo);
  A.run(2000);
  Engine B(c0.contact, c0.cell, c0.s, c0.u, ctl, eo);
  B.run(1000);
  const std::string path = (std::filesystem::temp_directory_path() / "fl_restart.cfg").string();
  write_configuration(path, snapshot(B, 3));
  Configuration r = read_configuration(path);
  Engine C(Model{r.contact, eo}, r);  // the file's State, continued exactly
  C.run(1000);
  bool same = A.cell().L2 == C.cell().L2 && A.cell().tilt == C.cell().tilt;
  for (std::size_t i = 0; i < A.size(); ++i)
    same = same && A.scaled()[i].x == C.scaled()[i].x && A.scaled()[i].y == C.scaled()[i].y &&
           A.velocities()[i].z == C.velocities()[i].z;
  CHECK(same);
  std::filesystem::remove(path);
}

TEST_CASE("LAMMPS data files round-trip") {
  const Engine& p = packing256();
  Configuration c0 = snapshot(p, 3);
  c0.cell.tilt = 0.7;
  const std::string path = (std::filesystem::temp_directory_path() / "fl_rt.data").string();
  write_lammps_data(path, c0);
  Configuration r = read_any(path);
  REQUIRE(r.s.size() == c0.s.size());
  CHECK_FALSE(r.has_material);
  CHECK(r.cell.tilt == Approx(0.7));
  double worst = 0;
  std::map<GrainId, std::size_t> at;  // the file lists the grains by atom id (test_grain_ids.cpp checks the ids)
  for (std::size_t i = 0; i < c0.s.size(); ++i) at[c0.id[i]] = i;
  for (std::size_t k = 0; k < r.s.size(); ++k) {
    const std::size_t i = at.at(r.id[k]);
    const Vec3 a = c0.cell.to_real({wrap01(c0.s[i].x), wrap01(c0.s[i].y), wrap01(c0.s[i].z)});
    const Vec3 b = r.cell.to_real(r.s[k]);
    worst = std::max(worst, std::abs(a.x - b.x) + std::abs(a.y - b.y) + std::abs(a.z - b.z));
  }
  CHECK(worst < 1e-12);
  std::filesystem::remove(path);
}

TEST_CASE("corrupt configuration files are errors, not crashes") {
  const auto dir = std::filesystem::temp_directory_path();
  const Engine& p = packing256();
  const std::string good = (dir / "fl_good.cfg").string();
  write_configuration(good, snapshot(p, 3));
  std::string text;
  { std::ifstream f(good); std::stringstream ss; ss << f.rdbuf(); text = ss.str(); }
  auto write = [&](const std::string& name, const std::string& t) {
    const std::string path = (dir / name).string();
    std::ofstream(path) << t;
    return path;
  };
  CHECK_THROWS_WITH(read_configuration(write("fl_trunc.cfg", text.substr(0, text.size() / 2))), Catch::Contains("truncated"));
  std::string nan = text;
  const std::size_t first_grain = nan.find('\n', nan.find("grains")) + 1;
  nan.replace(first_grain, nan.find(' ', first_grain) - first_grain, "nan");
  CHECK_THROWS(read_configuration(write("fl_nan.cfg", nan)));
  CHECK_THROWS_WITH(read_configuration(write("fl_junk.cfg", "hello\n")), Catch::Contains("not a frictionless"));
  CHECK_THROWS(read_any((dir / "does-not-exist.cfg").string()));
}

TEST_CASE("engine rejects bad parameters") {
  HertzContact c;
  LeesEdwardsCell cell;
  cell.L1 = cell.L2 = cell.L3 = 5;
  std::vector<Vec3> one{{0.5, 0.5, 0.5}};
  CHECK_THROWS_WITH(Engine(c, cell, one, one, CellControl{}, EngineOptions{}), Catch::Contains("at least 2"));
  std::vector<Vec3> two{{0.1, 0.1, 0.1}, {0.5, 0.5, 0.5}};
  c.kappa = -1;
  CHECK_THROWS_WITH(Engine(c, cell, two, two, CellControl{}, EngineOptions{}), Catch::Contains("kappa"));
}

TEST_CASE("scenes: unknown keys and out-of-range values are errors that name the key") {
  const auto dir = std::filesystem::temp_directory_path();
  Scene s;
  const std::string p1 = (dir / "fl_scene1.toml").string();
  std::ofstream(p1) << "procedure = \"prepare\"\n[material]\nkapa = 3\n";
  CHECK_THROWS_WITH(load_scene(p1, s), Catch::Contains("material.kapa"));
  const std::string p2 = (dir / "fl_scene2.toml").string();
  std::ofstream(p2) << "[system]\nN = 1\n";
  Scene s2;
  CHECK_THROWS_WITH(load_scene(p2, s2), Catch::Contains("system.N"));
  const std::string p3 = (dir / "fl_scene3.toml").string();
  std::ofstream(p3) << "[material]\nkappa = 3.9e4\n[system]\nN = 500\n";
  Scene s3;
  load_scene(p3, s3);
  CHECK(s3.kappa == 3.9e4);
  CHECK(s3.N == 500);
  // the printed scene is itself a valid scene with the same values
  const std::string p4 = (dir / "fl_scene4.toml").string();
  std::ofstream(p4) << scene_toml(s3);
  Scene s4;
  load_scene(p4, s4);
  CHECK(s4.kappa == 3.9e4);
  CHECK(s4.N == 500);
  CHECK(s4.zeta == s3.zeta);
}

TEST_CASE("bond order: a perfect fcc crystal is all fcc-like, the random close packing is not") {
  // fcc, 4 x 4 x 4 cubic cells, nearest-neighbour distance 1 (lattice constant sqrt 2)
  const int n = 4;
  const double al = std::sqrt(2.0);
  LeesEdwardsCell cell;
  cell.L1 = cell.L2 = cell.L3 = n * al;
  std::vector<Vec3> s, u;
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  for (int i = 0; i < n; ++i) for (int j = 0; j < n; ++j) for (int k = 0; k < n; ++k)
    for (const auto& b : basis) {
      s.push_back({(i + b[0] + 0.01) / n, (j + b[1] + 0.01) / n, (k + b[2] + 0.01) / n});
      u.push_back({0, 0, 0});
    }
  Engine e(HertzContact{}, cell, s, u, CellControl{}, EngineOptions{});
  BondOrder bo = bond_order(e);
  CHECK(bo.mean_Q4 == Approx(0.1909).epsilon(1e-3));
  CHECK(bo.mean_Q6 == Approx(0.5745).epsilon(1e-3));
  CHECK(bo.fcc_fraction == 1.0);
  BondOrder rcp = bond_order(packing256());
  INFO("RCP: fcc " << rcp.fcc_fraction << ", hcp " << rcp.hcp_fraction);
  CHECK(rcp.fcc_fraction + rcp.hcp_fraction < 0.3);
}

// The N = 256 packing with random velocities (sd 0.05): a state where every force term is active.
static Configuration agitated_packing(unsigned seed) {
  Configuration c = snapshot(packing256(), 3);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 0.05);
  for (auto& u : c.u) u = {g(rng), g(rng), g(rng)};
  return c;
}

TEST_CASE("two OpenMP threads compute the same forces and stress as one") {
  const Configuration c = agitated_packing(8);
  CellControl ctl;
  ctl.shear_rate = 0.05;
  ctl.stress_axis[1] = true;
  EngineOptions e1 = testing::options(), e2 = testing::options();
  e2.threads = 2;
  Engine A(c.contact, c.cell, c.s, c.u, ctl, e1), B(c.contact, c.cell, c.s, c.u, ctl, e2);
  A.run(200);
  B.run(200);
  double worst = 0, scale = 0;
  for (std::size_t i = 0; i < A.size(); ++i) {
    worst = std::max(worst, std::abs(A.forces()[i].x - B.forces()[i].x) + std::abs(A.forces()[i].y - B.forces()[i].y) +
                                std::abs(A.forces()[i].z - B.forces()[i].z));
    scale = std::max(scale, std::abs(A.forces()[i].x) + std::abs(A.forces()[i].y) + std::abs(A.forces()[i].z));
  }
  INFO("largest force difference " << worst << " (largest force " << scale << ")");
  CHECK(worst < 1e-9 * scale);
  CHECK(B.stress()(0, 1) == Approx(A.stress()(0, 1)).epsilon(1e-9));
  CHECK(B.overlapping_pairs() == A.overlapping_pairs());
}

TEST_CASE("a two-thread run gives the same bits whether its threads run together or thread 0 plays both (shared cores)") {
  const Configuration c = agitated_packing(9);
  CellControl ctl;
  ctl.shear_rate = 0.5;  // list builds within the run
  ctl.stress_axis[1] = true;
  EngineOptions o = testing::options();
  o.threads = 2;
  auto run = [&](TeamSchedule::Policy policy) {
    EngineOptions po = o;
    po.backend.team = policy;
    auto e = std::make_unique<Engine>(c.contact, c.cell, c.s, c.u, ctl, po);
    e->run(1500);
    return e;
  };
  auto team = run(TeamSchedule::Policy::Team), solo = run(TeamSchedule::Policy::Solo);
  INFO("list builds " << team->neighbor_builds());
  REQUIRE(team->neighbor_builds() > 3);
  CHECK(solo->neighbor_builds() == team->neighbor_builds());
  long differ = 0;
  for (std::size_t i = 0; i < team->size(); ++i)
    differ += team->scaled()[i].x != solo->scaled()[i].x || team->scaled()[i].y != solo->scaled()[i].y ||
              team->scaled()[i].z != solo->scaled()[i].z || team->forces()[i].x != solo->forces()[i].x;
  CHECK(differ == 0);
  CHECK(team->stress()(0, 1) == solo->stress()(0, 1));
  CHECK(team->cell().L2 == solo->cell().L2);
}

// The team's schedule on a simulated machine: each segment's wall time is its steps times the
// way's cost per step, except for the readings listed as outliers (segment index -> cost).
struct ScheduleRun { long team = 0, solo = 0; long slower(bool solo_faster) const { return solo_faster ? team : solo; } };
static ScheduleRun simulate_schedule(double team_cost, double solo_cost, long steps, std::map<int, double> outliers = {}) {
  fl::granular::TeamSchedule ts;
  ScheduleRun r;
  for (int seg = 0; steps > 0; ++seg) {
    const auto s = ts.next(steps, fl::granular::TeamSchedule::Policy::Auto);
    const auto it = outliers.find(seg);
    const double cost = it != outliers.end() ? it->second : s.solo ? solo_cost : team_cost;
    ts.record(s, cost * double(s.len));
    (s.solo ? r.solo : r.team) += s.len;
    steps -= s.len;
  }
  return r;
}

TEST_CASE("a thread team misled by one slow solo probe on a shared machine runs solo within a few probes, and a long run spends under 1 % of its steps in the slower way") {
  // Beside another busy process (measured on an Intel VM, N = 4000): together 270 us a step, solo
  // 180 us; one solo probe read 334 us (it landed on the busy core). Probes: 25 ms / 270 us = 93 steps.
  const double team = 270e-6, solo = 180e-6;
  const long probe = 93;
  const ScheduleRun misled = simulate_schedule(team, solo, 32 * probe, {{2, 334e-6}});  // a 3000-step bench run
  INFO("steps together " << misled.team << ", solo " << misled.solo);
  CHECK(misled.team < 8 * probe);  // was the whole run with a 40-probe first hold
  const ScheduleRun longer = simulate_schedule(team, solo, 20000 * probe, {{2, 334e-6}});
  CHECK(double(longer.team) < 0.01 * double(longer.team + longer.solo));
  // idle cores: together is faster, solo is the probe
  const ScheduleRun idle = simulate_schedule(100e-6, 190e-6, 20000 * probe);
  CHECK(double(idle.solo) < 0.01 * double(idle.team + idle.solo));
  // a machine that changes: shared at first, idle later: the schedule follows within a few holds
  fl::granular::TeamSchedule ts;
  long steps = 0, late_solo = 0;
  while (steps < 40000) {
    const auto s = ts.next(40000 - steps, fl::granular::TeamSchedule::Policy::Auto);
    const bool shared = steps < 20000;
    ts.record(s, (s.solo ? (shared ? 180e-6 : 190e-6) : (shared ? 270e-6 : 100e-6)) * double(s.len));
    if (!shared && steps >= 30000 && s.solo) late_solo += s.len;
    steps += s.len;
  }
  CHECK(late_solo < 2000);
}

TEST_CASE("sigma_22-controlled steps that sum only sigma_22 give the same trajectory and stress as steps that sum all six") {
  // run(n) sums the whole contact stress on its last step only (the cell law reads sigma_22 alone);
  // step() sums all six every time. Both ways must give the same bits, on one thread and on a team.
  const Configuration c = agitated_packing(9);
  CellControl ctl;
  ctl.shear_rate = 0.5;  // list builds within the run
  ctl.stress_axis[1] = true;
  for (int threads : {1, 2}) {
    EngineOptions o = testing::options();
    o.threads = threads;
    o.sort_interval = 300;  // spatial sorts inside the run too (a team lists the sorted grains in parts)
    Engine lean(c.contact, c.cell, c.s, c.u, ctl, o), full(c.contact, c.cell, c.s, c.u, ctl, o);
    REQUIRE(lean.only_sigma22_controlled());
    lean.run(800);
    for (int k = 0; k < 800; ++k) full.step();
    INFO("threads " << threads << ", list builds " << lean.neighbor_builds());
    REQUIRE(lean.neighbor_builds() > 2);
    long differ = 0;
    for (std::size_t i = 0; i < lean.size(); ++i)
      differ += lean.scaled()[i].x != full.scaled()[i].x || lean.scaled()[i].y != full.scaled()[i].y ||
                lean.scaled()[i].z != full.scaled()[i].z || lean.velocities()[i].x != full.velocities()[i].x;
    CHECK(differ == 0);
    CHECK(lean.cell().L2 == full.cell().L2);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) CHECK(lean.stress()(a, b) == full.stress()(a, b));
    CHECK(lean.stress()(0, 1) != 0.0);  // the whole tensor, not only sigma_22
  }
  CellControl iso;  // procedure O: three axes, every step sums the whole tensor
  for (int a = 0; a < 3; ++a) iso.stress_axis[a] = true;
  Engine o3(c.contact, c.cell, c.s, c.u, iso, EngineOptions{});
  CHECK_FALSE(o3.only_sigma22_controlled());
}

TEST_CASE("the neighbour list built in parts (one per thread) and assembled in parts is the list built at once") {
  const Engine& e = packing256();
  NeighborList whole, parts;
  whole.build(e.scaled(), e.cell(), 1.1);
  parts.bin(e.scaled(), e.cell(), 1.1, 3);
  for (int p = 2; p >= 0; --p) parts.rows(p);  // any order
  parts.assemble();
  REQUIRE(whole.pairs() > 0);
  CHECK(parts.start() == whole.start());
  CHECK(parts.neighbors() == whole.neighbors());
  CHECK(parts.owners() == whole.owners());
  // assembled in parts too (a thread team: the offsets on one thread, then each part's copy)
  NeighborList staged;
  staged.bin(e.scaled(), e.cell(), 1.1, 3);
  for (int p = 0; p < 3; ++p) staged.rows(p);
  staged.offsets();
  for (int p : {1, 2, 0}) staged.assemble_part(p);
  CHECK(staged.start() == whole.start());
  CHECK(staged.neighbors() == whole.neighbors());
  CHECK(staged.owners() == whole.owners());
  CHECK(staged.builds() == whole.builds());
}

TEST_CASE("the binned neighbour list (its vectorised scan where the CPU has AVX-512) holds exactly the brute-force list's pairs in a sheared, tilted cell") {
  auto pack = testing::engine_of(testing::fixture_pack(256, 1));
  Engine* e = pack.get();
  CellControl k = e->control();
  k.shear_rate = 0.03;
  k.stress_axis[1] = true;
  e->set_control(k);
  while (e->cell().gamma() < 0.3) e->run(100);
  REQUIRE(std::abs(e->cell().tilt) > 0.05 * e->cell().L1);
  for (double rc : {1.1, 1.2, 1.5}) {
    NeighborList binned, brute;
    binned.build(e->scaled(), e->cell(), rc);
    brute.build_brute(e->scaled(), e->cell(), rc);
    INFO("cutoff " << rc << ": " << binned.pairs() << " pairs binned, " << brute.pairs() << " brute force");
    REQUIRE(brute.pairs() > 2 * 256);
    CHECK(binned.start() == brute.start());
    CHECK(binned.neighbors() == brute.neighbors());
  }
}

TEST_CASE("stress-controlled shear: sigma_12 is driven to -tau with sigma_aa = P (procedure S control law)") {
  auto pack = testing::engine_of(testing::fixture_pack(128, 3));
  Engine* e = pack.get();
  const double gamma0 = e->cell().gamma();
  CellControl k = e->control();
  for (int a = 0; a < 3; ++a) { k.stress_axis[a] = true; k.target_axis[a] = 1.0; }
  k.stress_shear = true;
  k.tau = 0.02;
  k.relax_time = 0.02;
  e->set_control(k);
  const double s12_0 = e->stress()(0, 1) + k.tau;
  EquilibriumTolerances tol;
  EquilibriumState eq{};
  long n = 0;
  for (; n < 400000 && !(eq = equilibrium(*e, tol)).reached; n += 100) e->run(100);
  INFO("steps " << n << ", sigma12 = " << e->stress()(0, 1));
  REQUIRE(eq.reached);
  CHECK(std::abs(e->stress()(0, 1) + 0.02) < tol.stress);
  // the cell shears in the direction that reduces the initial stress error sigma_12 + tau (this pack
  // starts at sigma_12 = -0.098 P: already past -tau, so it has to shear back)
  INFO("initial sigma_12 + tau = " << s12_0 << ", strain " << e->cell().gamma() - gamma0);
  CHECK((e->cell().gamma() - gamma0) * s12_0 > 0);
}

TEST_CASE("creep shear law: gdot = I_S (sigma_12 + tau) / dtau_S whatever kappa, and it survives a restart exactly") {
  const Configuration& c = testing::fixture_pack(128, 3);
  for (double kappa : {8.4e3, 3.9e4}) {
    Configuration ck = c;
    ck.contact.kappa = kappa;
    auto e = testing::engine_of(ck);
    CellControl k = e->control();
    for (int a = 0; a < 3; ++a) { k.stress_axis[a] = true; k.target_axis[a] = 1.0; }
    k.stress_shear = true;
    k.shear_law = ShearLaw::Creep;
    k.creep_rate = 2e-6;  // small enough that the rate stays below the cap for this stress error
    k.creep_stress = 0.02;
    k.tau = 0.01;
    e->set_control(k);
    e->step();
    const double s12 = e->stress()(0, 1) + k.tau;
    INFO("kappa = " << kappa << ", sigma_12 + tau = " << s12);
    REQUIRE(std::abs(2e-6 * s12 / 0.02) < k.max_rate);
    CHECK(e->shear_rate() == Approx(2e-6 * s12 / 0.02).epsilon(1e-14));
    k.tau = 1e4;  // a large stress error: the rate cap bounds the creep
    e->set_control(k);
    e->step();
    CHECK(e->shear_rate() == k.max_rate);
    // the law and its parameters are part of the restart state
    const std::string path = (std::filesystem::temp_directory_path() / "fl_creep.cfg").string();
    write_configuration(path, snapshot(*e, 3));
    const Configuration r = read_configuration(path);
    std::filesystem::remove(path);
    CHECK(r.control.shear_law == ShearLaw::Creep);
    CHECK(r.control.creep_rate == k.creep_rate);
    CHECK(r.control.creep_stress == k.creep_stress);
    Engine A(Model{r.contact, e->options()}, r);
    e->run(50);
    A.run(50);
    CHECK(A.shear_rate() == e->shear_rate());
    CHECK(A.cell().tilt == e->cell().tilt);
  }
  CellControl bad;
  bad.creep_stress = 0;
  auto e = testing::engine_of(c);
  CHECK_THROWS_WITH(e->set_control(bad), Catch::Contains("dtau_S"));
}

TEST_CASE("inertial cell law: one degree of freedom under a linear stress law is a damped oscillator, integrated to second order") {
  // W x'' = V s - eta x',  s = -K x  ->  x(t) = e^{-g t} (cos(w t) + (g/w) sin(w t)),  g = eta/(2W), w^2 = V K/W - g^2
  const double W = 2.0, V = 3.0, K = 5.0, eta = 0.8;
  const double g = eta / (2 * W), w = std::sqrt(V * K / W - g * g);
  auto error_at = [&](double h) {
    double x = 1, rate = 0, acc = (V * -K * x) / W;  // at rest, displaced
    const long n = std::lround(5.0 / h);
    for (long k = 0; k < n; ++k) {
      const double half = cell_first_kick(rate, acc, h, 1e9);
      x += h * half;
      rate = cell_second_kick(half, acc, V, -K * x, W, eta, h, 1e9);
    }
    const double t = n * h;
    return std::abs(x - std::exp(-g * t) * (std::cos(w * t) + g / w * std::sin(w * t)));
  };
  const double e1 = error_at(0.01), e2 = error_at(0.005);
  INFO("errors " << e1 << ", " << e2);
  CHECK(e1 < 1e-3);
  CHECK(std::log2(e1 / e2) == Approx(2.0).margin(0.15));
}
