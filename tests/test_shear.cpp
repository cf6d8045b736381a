// Procedure D (paper Sec. II.B.2): steady shear of a small pack, checkpoints, fixed-volume variant.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "common/statistics.hpp"
#include "granular/io/configuration.hpp"
#include "granular/protocols/procedure_d.hpp"
#include "granular/protocols/procedure_o.hpp"
#include "fixture_packs.hpp"

using namespace fl::granular;

namespace {
const Configuration& pack(std::size_t N) { return testing::fixture_pack(N, 5); }
const Configuration& pack256() { return pack(256); }
std::unique_ptr<Engine> engine_of(const Configuration& c) { return testing::engine_of(c); }
// The standard deviation of one run's `key` between independent packs, for this file's N = 500, I = 0.1,
// strain 5 runs: from the committed sigma_22-controlled runs of that protocol (docs/data/fixed_volume,
// scripts/pack_scatter.sh fixed-volume), the pack of this file's seed left out. A single run's blocking
// error is too small there (docs/validation.md, the sigma_22 law, 6).
double between_pack_sd(const std::string& key, int exclude_seed) {
  fl::RunningStats packs;
  for (int seed = 1; seed <= 64; ++seed) {
    std::ifstream in(std::string(FRICTIONLESS_SOURCE_DIR "/docs/data/fixed_volume/A_s") + std::to_string(seed) + ".json");
    if (!in) continue;
    const auto j = nlohmann::json::parse(in);
    REQUIRE(j.at("N").get<int>() == 500);
    REQUIRE(j.at("I").get<double>() == 0.1);
    if (seed != exclude_seed) packs.add(j.at(key).get<double>());
  }
  REQUIRE(packs.count() >= 5);
  return packs.stddev();
}
}  // namespace

TEST_CASE("procedure D at I = 0.1, N = 500: steady state, sigma_22 = P, mu* as at N = 1372 within 3 errors, physical Phi") {
  auto e = engine_of(pack(500));
  ShearOptions o;
  o.I = 0.1;
  o.strain = 5;
  ShearResult s = procedure_d(*e, o, 5);
  INFO("mu = " << s.mu.mean << ", phi = " << s.phi.mean << ", sigma22 = " << s.sigma22.mean << ", z = " << s.z.mean);
  CHECK(s.strain_transient < 3.0);
  CHECK(std::abs(s.sigma22.mean - 1.0) < 1e-2);
  // mu* hardly depends on N above a few hundred grains (Table III: N = 500 and 1372 within 0.5 % at
  // I = 3.2e-2): the same as the committed N = 1372 kappa2 runs at I = 0.1 (docs/data/cell, two packs)
  // within 3 combined errors; Phi, which moves with N, only in physical bounds
  double ref = 0, ref_e2 = 0;
  for (int seed : {1, 2}) {
    std::ifstream in(std::string(FRICTIONLESS_SOURCE_DIR "/docs/data/cell/D_k8.4e3_s") + std::to_string(seed) + "_I0.1.json");
    REQUIRE(in);
    const auto j = nlohmann::json::parse(in);
    ref += j["mu"].get<double>() / 2;
    ref_e2 += std::pow(j["mu_err"].get<double>() / 2, 2);
  }
  // this run's error: the spread of such runs between packs (its blocking error is ~1.5x too small)
  const double sd = between_pack_sd("mu", 5);
  INFO("N = 1372 reference mu* = " << ref << " +- " << std::sqrt(ref_e2) << "; this run " << s.mu.mean << " +- " << s.mu.err
                                   << " (blocking), " << sd << " (between packs)");
  CHECK(std::abs(s.mu.mean - ref) < 3 * std::sqrt(ref_e2 + sd * sd));
  CHECK(s.phi.mean > 0.59);
  CHECK(s.phi.mean < 0.62);
  CHECK(s.z.mean > 2.0);
  CHECK(s.z.mean < 6.0);  // below the isostatic value in flow (Sec. IV.A)
  CHECK(s.F12 < 0);  // contacts gather along the compression direction (Sec. IV.C)
  // mu fluctuates near-Gaussian: its top percentile lies ~2.7 standard deviations above the mean
  // (a Gaussian: 2.67; every unordered row of Table III: 2.4-2.8), not at the mean nor in a far tail
  const double top_sigmas = (s.mu.top1 - s.mu.mean) / (s.mu.rel_fluct * s.mu.mean);
  INFO("mu top percentile " << s.mu.top1 << " = mean + " << top_sigmas << " sigma");
  CHECK(top_sigmas > 2.3);
  CHECK(top_sigmas < 3.3);
}

TEST_CASE("a sheared run resumed from a checkpoint equals the uninterrupted one") {
  const auto dir = std::filesystem::temp_directory_path();
  ShearOptions o;
  o.I = 0.1;
  o.strain = 0.6;
  auto a = engine_of(pack256());
  ShearResult A = procedure_d(*a, o, 5);
  // interrupted at strain 0.3 (checkpoint), then resumed to 0.6
  const std::string ck = (dir / "fl_shear.ck").string();
  ShearOptions o1 = o;
  o1.strain = 0.3;
  o1.checkpoint = ck;
  auto b = engine_of(pack256());
  procedure_d(*b, o1, 5);
  Configuration c = read_configuration(ck);
  long start = -1;
  double wall1 = -1;
  auto prev = read_samples(ck, start, nullptr, &wall1);
  CHECK(wall1 > 0);  // the first part's wall time, kept in the checkpoint
  auto cb = engine_of(c);
  ShearResult B = procedure_d(*cb, o, 5, prev, start, {}, wall1);
  CHECK(B.wall_s > wall1);  // the resumed run's cost counts both parts
  CHECK(B.wall_s_whole_run);
  CHECK(A.samples.size() == B.samples.size());
  CHECK(A.mu.mean == B.mu.mean);
  CHECK(A.phi.mean == B.phi.mean);
  CHECK(A.samples.back().s12 == B.samples.back().s12);
  // the same samples in format v1 (the field names before the field table: s11 ..., rattlers) read alike,
  // so that a checkpoint written by an older version resumes
  std::ifstream in(ck + ".samples");
  std::string text((std::istreambuf_iterator<char>(in)), {}), v1;
  in.close();
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("# frictionless shear samples v2", 0) == 0) line = "# frictionless shear samples v1";
    if (line.rfind("fields ", 0) == 0) {
      line = "fields";
      for (const auto& f : kSampleFields) line += std::string(" ") + f.v1;
    }
    v1 += line + "\n";
  }
  CHECK(v1.find("fields strain t s11 s22") != std::string::npos);
  std::ofstream(ck + ".samples") << v1;
  long start1 = -1;
  const auto old = read_samples(ck, start1);
  CHECK(start1 == start);
  REQUIRE(old.size() == prev.size());
  bool same = true;
  for (std::size_t k = 0; k < old.size(); ++k)
    for (const auto& f : kSampleFields) same = same && old[k].*f.member == prev[k].*f.member;
  CHECK(same);
  std::filesystem::remove(ck);
  std::filesystem::remove(ck + ".samples");
}

namespace {
// Table V's row of Eq. 11 (1/Phi = 1/Phi_0 + e I^nu) at the stiffness nearest kappa
nlohmann::json table_v_row(double kappa) {
  std::ifstream f(FRICTIONLESS_SOURCE_DIR "/docs/data/paper_values.json");
  REQUIRE(f);
  const nlohmann::json paper = nlohmann::json::parse(f);
  nlohmann::json best;
  for (const auto& row : paper.at("table_V").at("rows"))
    if (best.is_null() || std::abs(std::log(row.at("kappa").get<double>() / kappa)) <
                              std::abs(std::log(best.at("kappa").get<double>() / kappa)))
      best = row;
  return best;
}
// Blocking errors of single runs of strain 5 are about 2x optimistic here: over 4 packs x 2 engines the rms
// of (difference / combined blocking error) in this test was 2.0 for mu and 1.9 for sigma_22, and over the
// twelve packs of docs/data/fixed_volume 1.96 and 1.81 (docs/validation.md, the sigma_22 law, 6).
constexpr double kSingleRunErrorFactor = 2.0;
}  // namespace

TEST_CASE("fixed-volume and sigma_22-controlled shear agree at the same Phi: mu* and sigma_22 = P within 3 errors") {
  ShearOptions o;
  o.I = 0.1;
  o.strain = 8;  // enough samples that 3 errors stay below 10 % of mu* (strain 5 gave 11 % on one engine)
  auto a = engine_of(pack(500));
  ShearResult A = procedure_d(*a, o, 5);
  // the fixed-volume run starts from the controlled run's end, with the mean steady Phi imposed
  Configuration c = snapshot(*a, 5);
  const double phi = A.phi.mean;
  impose_solid_fraction(c, phi);
  auto b = engine_of(c);
  ShearOptions of = o;
  of.fixed_volume = true;
  ShearResult B = procedure_d(*b, of, 5);
  // At a fixed shear rate sigma_22 ~ 1/I^2, and Eq. 11 ties I to Phi: d ln sigma_22 / d Phi =
  // 2 / (Phi^2 nu e I^nu), ~170 here, so the imposed Phi's error (A's) moves sigma_22 too.
  const nlohmann::json eq11 = table_v_row(c.contact.kappa);
  const double eInu = eq11.at("e").get<double>() * std::pow(o.I, eq11.at("nu").get<double>());
  const double slope = 2.0 / (phi * phi * eq11.at("nu").get<double>() * eInu);
  const double k = kSingleRunErrorFactor;
  const double mu_err = k * std::hypot(A.mu.err, B.mu.err);
  const double s22_err = k * std::hypot(B.sigma22.err, slope * A.phi.err);
  INFO("controlled: mu " << A.mu.mean << " +- " << A.mu.err << ", phi " << phi << " +- " << A.phi.err);
  INFO("fixed volume: mu " << B.mu.mean << " +- " << B.mu.err << ", sigma22 " << B.sigma22.mean << " +- "
                           << B.sigma22.err << " (d ln sigma22 / d Phi = " << slope << ")");
  INFO("z(mu) = " << (B.mu.mean - A.mu.mean) / mu_err << ", z(sigma22) = " << (B.sigma22.mean - 1.0) / s22_err);
  CHECK(B.phi.mean == Approx(phi).margin(1e-9));
  CHECK(std::abs(A.mu.mean - B.mu.mean) < 3 * mu_err);
  CHECK(std::abs(B.sigma22.mean - 1.0) < 3 * s22_err);  // the pressure comes out at P
  // the bounds are tests, not blankets: 3 errors stay below 10 % of mu*, and the sigma_22 check (its
  // error dominated by the imposed Phi's, 0.3-0.5e-3 over this strain) still tells P from 0 and from 2P
  CHECK(3 * mu_err < 0.1 * A.mu.mean);
  CHECK(3 * s22_err < 1.0);
}

namespace {
// The rms over the committed packs of docs/data/mass_scatter (scripts/pack_scatter.sh mass: this file's
// protocol at I = 0.32, c_W = 0.005 and 0.02 from each pack) of the light-heavy difference of `key`,
// the pack of exclude_seed left out. Taken about zero, not the mean: a mass effect would widen it,
// and docs/validation.md reports the mean difference with its error.
double mass_difference_rms(const std::string& key, int exclude_seed) {
  double sum2 = 0;
  int n = 0;
  for (int seed = 1; seed <= 64; ++seed) {
    if (seed == exclude_seed) continue;
    const std::string base = std::string(FRICTIONLESS_SOURCE_DIR "/docs/data/mass_scatter/D_s") + std::to_string(seed);
    std::ifstream fa(base + "_m0.005.json"), fb(base + "_m0.02.json");
    if (!fa || !fb) continue;
    const auto a = nlohmann::json::parse(fa), b = nlohmann::json::parse(fb);
    REQUIRE(a.at("I").get<double>() == 0.32);
    REQUIRE(a.at("cell_mass").get<double>() == 0.005);
    REQUIRE(b.at("cell_mass").get<double>() == 0.02);
    const double d = a.at(key).get<double>() - b.at(key).get<double>();
    sum2 += d * d;
    ++n;
  }
  REQUIRE(n >= 5);
  return std::sqrt(sum2 / n);
}

ShearResult shear_with_mass(double I, double cell_mass) {
  auto e = engine_of(pack(500));
  ShearOptions o;
  o.I = I;
  o.strain = 15;  // at 5 the blocking errors of Phi are optimistic (docs/validation.md, cell law)
  o.cell_mass = cell_mass;
  return procedure_d(*e, o, 5);
}
}  // namespace

TEST_CASE("inertial sigma_22 law at I = 0.32, N = 500: <sigma_22> = P, and mu*, Phi stay put when the barostat mass changes 4x") {
  // kappa2, zeta = 0.98 (the fixture pack); c_W = 0.005 and 0.02 around the default 0.01
  const ShearResult a = shear_with_mass(0.32, 0.005), b = shear_with_mass(0.32, 0.02);
  INFO("light: mu " << a.mu.mean << " +- " << a.mu.err << ", phi " << a.phi.mean << " +- " << a.phi.err << ", sigma22 "
                    << a.sigma22.mean << " +- " << a.sigma22.err);
  INFO("heavy: mu " << b.mu.mean << " +- " << b.mu.err << ", phi " << b.phi.mean << " +- " << b.phi.err << ", sigma22 "
                    << b.sigma22.mean << " +- " << b.sigma22.err);
  for (const ShearResult* s : {&a, &b}) {
    CHECK(s->options.cell_law == CellLaw::Inertial);
    CHECK(s->control_ok);
    // a stationary inertial cell has <V (sigma_22 - P)> = 0: the mean is P within its statistical error
    CHECK(std::abs(s->sigma22.mean - 1.0) < 3 * s->sigma22.err);
  }
  // the light-heavy differences against their spread over independent packs sheared the same way
  // (docs/data/mass_scatter, this pack left out): the runs' blocking errors of Phi are too small here
  // (docs/validation.md, the sigma_22 law, 6)
  const double s_mu = mass_difference_rms("mu", 5), s_phi = mass_difference_rms("phi", 5);
  INFO("differences over the committed packs: rms " << s_mu << " (mu), " << s_phi << " (phi)");
  CHECK(std::abs(a.mu.mean - b.mu.mean) < 3 * s_mu);
  CHECK(std::abs(a.phi.mean - b.phi.mean) < 3 * s_phi);
  // what such a pair can resolve (10 packs: 3 rms = 3 % of mu*, 0.7 % of Phi): an artefact of the
  // barostat of 5 % in mu* or 1 % in Phi would show
  CHECK(3 * s_mu < 0.05 * a.mu.mean);
  CHECK(3 * s_phi < 0.01 * a.phi.mean);
}

TEST_CASE("mu* at I = 3.2e-2 does not depend on the stiffness: kappa1 and kappa2 agree within 3 combined errors (the paper: within 2 %)") {
  // One pack, sheared with kappa2 (its own) and with kappa1 = 3.9e4 (the same grains, the material
  // changed: the steady state forgets the start; dt follows the material). Paper Sec. III.F.1: mu*
  // changes by less than 2 % between the two kappa; the fluctuations and Phi (denser at kappa2) are
  // not compared.
  Configuration c2 = pack(500), c1 = pack(500);
  c1.contact.kappa = 3.9e4;
  c1.has_dynamics = false;  // forces recomputed with the new stiffness
  ShearOptions o;
  o.I = 0.032;
  o.strain = 5;
  auto e2 = engine_of(c2), e1 = engine_of(c1);
  const ShearResult r2 = procedure_d(*e2, o, 5), r1 = procedure_d(*e1, o, 5);
  REQUIRE(r1.control_ok);
  REQUIRE(r2.control_ok);
  const double diff = r1.mu.mean - r2.mu.mean, err = std::hypot(r1.mu.err, r2.mu.err);
  INFO("mu*(kappa1) = " << r1.mu.mean << " +- " << r1.mu.err << ", mu*(kappa2) = " << r2.mu.mean << " +- " << r2.mu.err
                        << ": difference " << diff / r2.mu.mean * 100 << " % (" << diff / err << " combined errors)");
  CHECK(std::abs(diff) < 3 * err);
  CHECK(e1->options().dt < e2->options().dt);  // the stiffer material ran with its own, shorter step
}
