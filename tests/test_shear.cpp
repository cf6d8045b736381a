// Procedure D (paper Sec. II.B.2): steady shear of a small pack, checkpoints, fixed-volume variant.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "granular/configuration.hpp"
#include "granular/procedure_d.hpp"
#include "granular/procedure_o.hpp"
#include "fixture_packs.hpp"

using namespace fl::granular;

namespace {
const Configuration& pack(std::size_t N) { return testing::fixture_pack(N, 5); }
const Configuration& pack256() { return pack(256); }
std::unique_ptr<Engine> engine_of(const Configuration& c) { return continue_engine(c); }
}  // namespace

TEST_CASE("procedure D at I = 0.1, N = 500: steady state, sigma_22 = P, physical mu and Phi") {
  auto e = engine_of(pack(500));
  ShearOptions o;
  o.I = 0.1;
  o.strain = 5;
  ShearSummary s = procedure_d(*e, o, 5);
  const auto& j = s.j;
  INFO(j.dump(1));
  CHECK(j["strain_transient"].get<double>() < 3.0);
  CHECK(std::abs(j["sigma22"].get<double>() - 1.0) < 1e-2);
  CHECK(j["mu"].get<double>() > 0.15);
  CHECK(j["mu"].get<double>() < 0.40);
  CHECK(j["phi"].get<double>() > 0.59);
  CHECK(j["phi"].get<double>() < 0.64);
  CHECK(j["z"].get<double>() > 2.0);
  CHECK(j["z"].get<double>() < 6.0);  // below the isostatic value in flow (Sec. IV.A)
  CHECK(j["F12"].get<double>() < 0);  // contacts gather along the compression direction (Sec. IV.C)
  CHECK(j["mu_top1"].get<double>() > j["mu"].get<double>());
}

TEST_CASE("a sheared run resumed from a checkpoint equals the uninterrupted one") {
  const auto dir = std::filesystem::temp_directory_path();
  ShearOptions o;
  o.I = 0.1;
  o.strain = 0.6;
  auto a = engine_of(pack256());
  ShearSummary A = procedure_d(*a, o, 5);
  // interrupted at strain 0.3 (checkpoint), then resumed to 0.6
  const std::string ck = (dir / "fl_shear.ck").string();
  ShearOptions o1 = o;
  o1.strain = 0.3;
  o1.checkpoint = ck;
  auto b = engine_of(pack256());
  procedure_d(*b, o1, 5);
  Configuration c = read_configuration(ck);
  long start = -1;
  auto prev = read_samples(ck, start);
  auto cb = engine_of(c);
  ShearSummary B = procedure_d(*cb, o, 5, prev, start);
  CHECK(A.samples.size() == B.samples.size());
  CHECK(A.j["mu"].get<double>() == B.j["mu"].get<double>());
  CHECK(A.j["phi"].get<double>() == B.j["phi"].get<double>());
  CHECK(A.samples.back().s12 == B.samples.back().s12);
  std::filesystem::remove(ck);
  std::filesystem::remove(ck + ".samples");
}

TEST_CASE("fixed-volume and sigma_22-controlled shear agree at the same Phi") {
  ShearOptions o;
  o.I = 0.1;
  o.strain = 5;
  auto a = engine_of(pack(500));
  ShearSummary A = procedure_d(*a, o, 5);
  // the fixed-volume run starts from the controlled run's end, with the mean steady Phi imposed
  Configuration c = snapshot(*a, 5);
  const double phi = A.j["phi"].get<double>();
  c.cell.L2 = c.s.size() * M_PI / 6.0 / phi / (c.cell.L1 * c.cell.L3);
  auto b = engine_of(c);
  ShearOptions of = o;
  of.fixed_volume = true;
  ShearSummary B = procedure_d(*b, of, 5);
  const double dmu = std::abs(A.j["mu"].get<double>() - B.j["mu"].get<double>());
  const double err = std::hypot(A.j["mu_err"].get<double>(), B.j["mu_err"].get<double>());
  INFO("mu controlled " << A.j["mu"] << " +- " << A.j["mu_err"] << ", fixed volume " << B.j["mu"] << " +- " << B.j["mu_err"]);
  CHECK(B.j["phi"].get<double>() == Approx(phi).margin(1e-9));
  CHECK(dmu < 3 * err);
  CHECK(std::abs(B.j["sigma22"].get<double>() - 1.0) < 0.2);  // the pressure comes out near P
}

namespace {
ShearSummary shear_with_mass(double I, double cell_mass) {
  auto e = engine_of(pack(500));
  ShearOptions o;
  o.I = I;
  o.strain = 15;  // at 5 the blocking errors of Phi are optimistic (docs/validation.md, cell law)
  o.cell_mass = cell_mass;
  return procedure_d(*e, o, 5);
}
double num(const ShearSummary& s, const char* k) { return s.j[k].get<double>(); }
}  // namespace

TEST_CASE("inertial sigma_22 law at I = 0.32, N = 500: <sigma_22> = P, and mu*, Phi stay put when the barostat mass changes 4x") {
  // kappa2, zeta = 0.98 (the fixture pack); c_W = 0.005 and 0.02 around the default 0.01
  const ShearSummary a = shear_with_mass(0.32, 0.005), b = shear_with_mass(0.32, 0.02);
  INFO("light: " << a.j.dump() << "\nheavy: " << b.j.dump());
  for (const ShearSummary* s : {&a, &b}) {
    CHECK(s->j["cell_law"] == "inertial");
    CHECK(s->j["control_ok"].get<bool>());
    // a stationary inertial cell has <V (sigma_22 - P)> = 0: the mean is P within its statistical error
    CHECK(std::abs(num(*s, "sigma22_mean") - 1.0) < 3 * num(*s, "sigma22_mean_err"));
  }
  CHECK(std::abs(num(a, "mu") - num(b, "mu")) < 3 * std::hypot(num(a, "mu_err"), num(b, "mu_err")));
  CHECK(std::abs(num(a, "phi") - num(b, "phi")) < 3 * std::hypot(num(a, "phi_err"), num(b, "phi_err")));
}
