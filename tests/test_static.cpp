// Procedure S (paper Sec. II.B.3): stress-controlled quasistatic shear of small packs.
#include <catch2/catch.hpp>
#include <sstream>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "common/statistics.hpp"
#include "granular/observe/analysis.hpp"
#include "granular/io/configuration.hpp"
#include "granular/protocols/procedure_o.hpp"
#include "granular/protocols/procedure_s.hpp"
#include "fixture_packs.hpp"

using namespace fl::granular;

namespace {
const Configuration& pack(std::size_t N, unsigned long long seed) { return testing::fixture_pack(N, seed); }
std::unique_ptr<Engine> engine_of(const Configuration& c) { return testing::engine_of(c); }

// mu_stat of the committed calibration (docs/data/static_creep: N = 256, both kappa, the default
// protocol) at fail strain g: the mean and standard deviation over its packs (not shear-ordered)
std::pair<double, double> calibration_at(double g) {
  fl::RunningStats packs;
  for (const auto& f : std::filesystem::directory_iterator(FRICTIONLESS_SOURCE_DIR "/docs/data/static_creep")) {
    const std::string name = f.path().filename().string();
    if (name.rfind("S_N256_k", 0) != 0 || f.path().extension() != ".json") continue;
    std::ifstream in(f.path());
    const auto j = nlohmann::json::parse(in);
    if (j.value("ordered", false)) continue;
    for (const auto& c : j["mu_stat_by_fail_strain"])
      if (std::abs(c["fail_strain"].get<double>() - g) < 1e-12 && c["mu_stat"].is_number()) packs.add(c["mu_stat"].get<double>());
  }
  REQUIRE(packs.count() >= 4);
  return {packs.mean(), packs.stddev()};
}

// The CI check of the issue, for one seed: the state saved at tau_max, rebuilt from the file's
// data, is an equilibrium with the procedure-O tolerances; mu_stat is a sample of the calibration's
// distribution at the same fail strain (within 3 of its standard deviations, widened by the coarser
// tau step of this short protocol); Phi stays near Phi_iso at every tau.
void check_staircase(unsigned long long seed) {
  const Configuration c = pack(256, seed);
  auto e = engine_of(c);
  StaticOptions o;
  o.tau_step = 0.01;      // coarser than the paper's 0.005 P to keep CI short
  o.step_budget = 500000;
  o.fail_strain = 0.05;   // (the default 0.5 lets a failing tau flow 10x longer)
  const StaticResult r = procedure_s(*e, o, seed);
  INFO("mu_stat = " << r.mu_stat << ", phi_iso = " << r.phi_iso << ", tau steps " << r.tau_steps());
  REQUIRE(r.records.size() >= 2);
  for (const auto& q : r.records) {
    INFO("tau = " << q.tau);
    // (the records' stresses are not re-checked here: they were recorded because they met the
    // equilibrium criterion; the saved state at tau_max is checked independently below)
    // No dilatancy (Sec. III.E.2): "the volume fraction hardly evolves with the stress deviator ...
    // a slight compaction at the beginning of the shear and a small decompaction near the failure
    // limit". Away from failure (two increments below tau_max) the pack does not expand beyond a few
    // 1e-3; near it the decompaction stays small (a first-order-law pack of seed 2 with the creep
    // law: -2.9e-3 and -5.2e-3 at the last two taus, after strains of 0.05 and 0.02 at them). It may
    // compact: a loose pack (a first-order-law seed 1, Phi_iso = 0.6310) jumped by +7e-3 in one
    // rearrangement at tau = 0.15 P (docs/validation.md, procedure S), not an ordering.
    if (q.tau < r.mu_stat - 1.5 * o.tau_step) CHECK(q.phi - r.phi_iso > -3e-3);
    CHECK(q.phi - r.phi_iso > -1e-2);
    CHECK(q.phi - r.phi_iso < 1e-2);
  }
  // the saved state at tau_max, rebuilt independently, is an equilibrium of procedure O's tolerances
  auto m = engine_of(r.at_max);
  m->refresh_forces();
  CHECK(m->max_force_residual() < o.tol.force);
  CHECK(m->kinetic_energy() / m->size() < o.tol.kinetic);
  const PackingStats ps = analyze(*m);
  CHECK(std::abs(ps.sigma(0, 1) + r.mu_stat) < 2 * o.tol.stress);
  CHECK(r.failed);
  // the calibration ran tau steps of 0.005 and a 5e7-step budget: this run's mu_stat can only be lower
  // by up to one of its tau steps (0.01) from the quantisation; the budget did not end it (failure by strain)
  const auto [mean, sd] = calibration_at(o.fail_strain);
  INFO("calibration at fail strain " << o.fail_strain << ": " << mean << " +- " << sd << " (sd)");
  CHECK(r.failure == "strain");
  CHECK(r.mu_stat > mean - 3 * sd - o.tau_step);
  CHECK(r.mu_stat < mean + 3 * sd);
  CHECK(r.records.back().gamma > 0);  // the pack strained along the applied stress
  CHECK(r.records.back().z_backbone >= 6.0);  // isostatic backbone or more
}
}  // namespace

TEST_CASE("procedure S, N = 256, seed 1: equilibria, mu_stat a sample of the calibration's, no dilatancy") { check_staircase(1); }
TEST_CASE("procedure S, N = 256, seed 2: equilibria, mu_stat a sample of the calibration's, no dilatancy") { check_staircase(2); }

TEST_CASE("procedure S: a smaller fail strain gives the mu_stat that the larger run's per-tau strains predict") {
  // A run is deterministic, so the tau at which a fail strain g' < g would have stopped it is the
  // first whose largest strain exceeds g': a direct run at g' must end there, with the same taus.
  const Configuration& c = pack(64, 4);
  StaticOptions o;
  o.tau_step = 0.01;
  o.fail_strain = 0.2;
  auto e1 = engine_of(c);
  const StaticResult wide = procedure_s(*e1, o, 4);
  REQUIRE(wide.failed);
  // a g' just below the smallest largest-strain of the taus above 0 that exceeds tau = 0's (so that
  // the narrow run passes tau = 0 and stops earlier than the wide one)
  double g = o.fail_strain;
  for (std::size_t k = 1; k < wide.records.size(); ++k)
    if (wide.records[k].max_strain > wide.records[0].max_strain / 0.9) g = std::min(g, wide.records[k].max_strain);
  const double g_narrow = 0.9 * g;
  const double predicted = mu_stat_at_fail_strain(wide, g_narrow);
  INFO("wide: mu_stat = " << wide.mu_stat << " (" << wide.failure << "), g' = " << g_narrow << " predicts " << predicted);
  o.fail_strain = g_narrow;
  auto e2 = engine_of(c);
  const StaticResult narrow = procedure_s(*e2, o, 4);
  CHECK(narrow.mu_stat == predicted);
  CHECK(narrow.failure == "strain");
  REQUIRE(narrow.records.size() < wide.records.size());  // the smaller fail strain changed the outcome
  for (std::size_t k = 0; k < narrow.records.size(); ++k) CHECK(narrow.records[k].steps == wide.records[k].steps);
  CHECK(narrow.failed_record.max_strain > g_narrow);
}

TEST_CASE("FIRE and the damped dynamics find the same equilibria of a pack loaded elastically from one minimum") {
  // Both end at a minimum of the enthalpy at fixed stress (procedure-O tolerances). From one
  // relaxed state (the seed-1 pack's equilibrium at tau = 0.005, found by the dynamics) a load small enough
  // not to rearrange the contacts has a unique minimum nearby, so the states agree to the
  // tolerances' precision (|sigma_12 + tau| < 1e-4 P: a strain of ~2e-6 at G ~ 50 P), and the FIRE
  // state rebuilt independently is an equilibrium. (From the procedure-O pack itself the two
  // methods relax its residual sigma_12 ~ 0.1 P through slightly different rearrangements: strains
  // differ by ~3e-5 already at tau = 0, ~2e-4 at tau = 0.04.)
  const Configuration& c = pack(256, 1);
  StaticOptions o;
  o.tau_step = 0.005;
  o.tau_limit = 0.005;
  auto e0 = engine_of(c);
  const Configuration relaxed = procedure_s(*e0, o, 1).at_max;
  o.tau_limit = 0.01;
  auto e1 = engine_of(relaxed);
  const StaticResult dyn = procedure_s(*e1, o, 1);
  o.method = StaticMethod::Fire;
  auto e2 = engine_of(relaxed);
  const StaticResult fire = procedure_s(*e2, o, 1);
  REQUIRE(dyn.records.size() == 3);
  REQUIRE(fire.records.size() == 3);
  const double g0 = relaxed.cell.gamma();
  // the load strains the pack well beyond the agreement asked of the two methods (the strain of
  // tau = 0.01 is 0.01 / G, and G differs between 256-grain packs: 52 P and 109 P for the seed-1
  // packs that the AVX-512 and the baseline engines prepare)
  constexpr double kAgree = 2e-5;
  CHECK(dyn.records[2].gamma - dyn.records[0].gamma > 4 * kAgree);
  for (std::size_t k = 0; k < 3; ++k) {
    INFO("tau = " << dyn.records[k].tau << ": strain dynamics " << dyn.records[k].gamma - g0 << ", FIRE "
                  << fire.records[k].gamma - g0);
    CHECK(std::abs(fire.records[k].phi - dyn.records[k].phi) < 1e-6);
    CHECK(std::abs(fire.records[k].gamma - dyn.records[k].gamma) < kAgree);
    CHECK(std::abs(fire.records[k].sigma12 + fire.records[k].tau) < o.tol.stress);
  }
  // the FIRE minimum rebuilt independently is a rest state of the damped dynamics: held at the same
  // stresses for 2000 steps it creeps (|sigma_12 + tau| ~ 1e-4 drives the creep law) by less than
  // 5 % of the elastic strain of one tau step
  auto m = engine_of(fire.at_max);
  const double gf = m->cell().gamma(), step_strain = dyn.records[2].gamma - dyn.records[1].gamma;
  m->run(2000);
  INFO("strain over 2000 steps of dynamics from the FIRE state: " << m->cell().gamma() - gf << " (one tau step: "
                                                                   << step_strain << ")");
  CHECK(std::abs(m->cell().gamma() - gf) < 0.05 * step_strain);
  CHECK(std::abs(m->stress()(0, 1) + o.tau_limit) < 10 * o.tol.stress);
}

TEST_CASE("a staircase resumed from its checkpoint ends exactly as the uninterrupted one") {
  const Configuration& c = pack(64, 4);
  StaticOptions o;
  o.tau_step = 0.01;
  o.fail_strain = 0.1;
  o.bond_order = true;
  auto ea = engine_of(c);
  const StaticResult whole = procedure_s(*ea, o, 4);
  REQUIRE(whole.failed);
  REQUIRE(whole.records.size() >= 4);
  // the same staircase stopped after its third tau (as a killed run's last checkpoint), then resumed
  const std::string path = (std::filesystem::temp_directory_path() / "fl_static_ck.cfg").string();
  StaticOptions first = o;
  first.checkpoint = path;
  first.tau_limit = 2 * o.tau_step;
  auto eb = engine_of(c);
  const StaticResult part = procedure_s(*eb, first, 4);
  CHECK_FALSE(part.failed);
  const Configuration ckc = read_configuration(path);
  StaticOptions second = o;
  second.checkpoint = path;
  const StaticCheckpoint ck = read_static_checkpoint(path, second, ckc.steps, eb->options().dt);
  CHECK(ck.next_k == 3);
  auto ec = engine_of(ckc);
  const StaticResult resumed = procedure_s(*ec, second, 4, {}, &ck);
  CHECK(resumed.mu_stat == whole.mu_stat);
  CHECK(resumed.steps == whole.steps);
  CHECK(resumed.failed_tau == whole.failed_tau);
  REQUIRE(resumed.records.size() == whole.records.size());
  for (std::size_t k = 0; k < whole.records.size(); ++k) {
    CHECK(resumed.records[k].gamma == whole.records[k].gamma);
    CHECK(resumed.records[k].phi == whole.records[k].phi);
  }
  CHECK(resumed.at_max.cell.tilt == whole.at_max.cell.tilt);
  CHECK(resumed.bond_tau0.mean_Q6 == whole.bond_tau0.mean_Q6);
  CHECK(resumed.bond_tau_max.mean_Q6 == whole.bond_tau_max.mean_Q6);
  // a checkpoint continued with other options is refused, naming the option (the resumed run went
  // on checkpointing into the same file: read its step count again)
  const long steps_now = read_configuration(path).steps;
  StaticOptions other = second;
  other.tau_step = 0.02;
  CHECK_THROWS_WITH(read_static_checkpoint(path, other, steps_now, eb->options().dt), Catch::Contains("--tau-step"));
  // a configuration that does not belong to the records (an interrupted write) is refused
  CHECK_THROWS_WITH(read_static_checkpoint(path, second, steps_now + 1, eb->options().dt), Catch::Contains("at step"));
  // the same checkpoint in format v1 (no fields line; a record's numbers in the older order: tau phi
  // gamma z z_backbone rattlers F12 sigma11 sigma22 sigma33 sigma12 t strain max_strain) reads alike,
  // so that a campaign's older checkpoint resumes
  const StaticCheckpoint v2 = read_static_checkpoint(path, second, steps_now, eb->options().dt);
  std::ifstream in(path + ".static");
  std::string text((std::istreambuf_iterator<char>(in)), {}), v1;
  in.close();
  std::istringstream lines(text);
  const std::vector<std::string> v1_order{"tau", "phi", "gamma", "z", "z_backbone", "rattler_fraction", "F12", "sigma11",
                                          "sigma22", "sigma33", "sigma12", "t", "strain_at_tau", "max_strain_at_tau"};
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("# frictionless static checkpoint v2", 0) == 0) line = "# frictionless static checkpoint v1";
    if (line.rfind("fields ", 0) == 0) continue;
    if (line.rfind("record ", 0) == 0) {
      std::istringstream is(line);
      std::string key, steps;
      is >> key >> steps;
      std::map<std::string, std::string> by_name;
      for (const auto& f : kTauFields) is >> by_name[f.name];
      line = "record " + steps;
      for (const auto& n : v1_order) line += " " + by_name.at(n);
    }
    v1 += line + "\n";
  }
  std::ofstream(path + ".static") << v1;
  const StaticCheckpoint old = read_static_checkpoint(path, second, steps_now, eb->options().dt);
  REQUIRE(old.records.size() == v2.records.size());
  bool same = true;
  for (std::size_t k = 0; k < old.records.size(); ++k)
    for (const auto& f : kTauFields) same = same && old.records[k].*f.member == v2.records[k].*f.member;
  CHECK(same);
  std::filesystem::remove(path);
  std::filesystem::remove(path + ".static");
}

TEST_CASE("a staircase resumed from a checkpoint inside a tau ends exactly as the uninterrupted one") {
  // checkpoints every 500 steps inside each tau: the last one the run leaves lies inside its failed
  // tau (the expensive one at large N: up to the 5e7-step budget); resumed there, the run must end as
  // the uninterrupted one, bit for bit, and checkpointing must not change the run
  const Configuration& c = pack(64, 4);
  StaticOptions o;
  o.tau_step = 0.01;
  o.fail_strain = 0.1;
  auto ea = engine_of(c);
  const StaticResult plain = procedure_s(*ea, o, 4);
  REQUIRE(plain.failed);
  const std::string path = (std::filesystem::temp_directory_path() / "fl_static_ck_inside.cfg").string();
  StaticOptions w = o;
  w.checkpoint = path;
  w.checkpoint_steps = 500;
  auto eb = engine_of(c);
  const StaticResult whole = procedure_s(*eb, w, 4);
  CHECK(whole.steps == plain.steps);
  CHECK(whole.failed_record.gamma == plain.failed_record.gamma);
  const Configuration ckc = read_configuration(path);
  const StaticCheckpoint ck = read_static_checkpoint(path, w, ckc.steps, eb->options().dt);
  REQUIRE(ck.in_tau);
  CHECK(ck.next_k * o.tau_step == Approx(whole.failed_tau));
  CHECK(ckc.steps > ck.tau_start_step);  // saved partway through the failed tau
  CHECK(ck.at_max.steps == ck.at_max_steps);
  auto ec = engine_of(ckc);
  const StaticResult resumed = procedure_s(*ec, w, 4, {}, &ck);
  CHECK(resumed.mu_stat == whole.mu_stat);
  CHECK(resumed.failed_tau == whole.failed_tau);
  CHECK(resumed.steps == whole.steps);
  CHECK(resumed.failed_record.steps == whole.failed_record.steps);
  CHECK(resumed.failed_record.gamma == whole.failed_record.gamma);
  CHECK(resumed.failed_record.max_strain == whole.failed_record.max_strain);
  REQUIRE(resumed.records.size() == whole.records.size());
  CHECK(resumed.records.back().phi == whole.records.back().phi);
  CHECK(resumed.at_max.cell.tilt == whole.at_max.cell.tilt);  // the last equilibrium, from path.at_max
  CHECK(resumed.at_max.steps == whole.at_max.steps);
  // an .at_max that is not the one the checkpoint names is refused
  Configuration other = ck.at_max;
  other.steps += 1;
  write_configuration(path + ".at_max", other);
  CHECK_THROWS_WITH(read_static_checkpoint(path, w, read_configuration(path).steps, eb->options().dt), Catch::Contains("at_max"));
  // FIRE keeps no state file of its own: its staircase checkpoints after each equilibrated tau only
  for (const auto& f : {path, path + ".static", path + ".at_max"}) std::filesystem::remove(f);
  StaticOptions fo = w;
  fo.method = StaticMethod::Fire;
  fo.tau_limit = 0.02;
  auto ed = engine_of(c);
  procedure_s(*ed, fo, 4);
  CHECK_FALSE(std::filesystem::exists(path + ".at_max"));
  CHECK_FALSE(read_static_checkpoint(path, fo, read_configuration(path).steps, ed->options().dt).in_tau);
  for (const auto& f : {path, path + ".static", path + ".at_max"}) std::filesystem::remove(f);
}

TEST_CASE("procedure S rejects bad options with the option's name") {
  const Configuration c = pack(64, 4);
  auto e = engine_of(c);
  StaticOptions o;
  o.tau_step = -0.01;
  CHECK_THROWS_WITH(procedure_s(*e, o, 4), Catch::Contains("--tau-step"));
  o = StaticOptions{};
  o.step_budget = 10;
  CHECK_THROWS_WITH(procedure_s(*e, o, 4), Catch::Contains("--budget"));
  o = StaticOptions{};
  o.fail_strain = 0;
  CHECK_THROWS_WITH(procedure_s(*e, o, 4), Catch::Contains("--fail-strain"));
  o = StaticOptions{};
  o.creep_rate = -1;
  CHECK_THROWS_WITH(procedure_s(*e, o, 4), Catch::Contains("--creep-rate"));
}
