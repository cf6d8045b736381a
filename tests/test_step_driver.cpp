// The integration layer's step driver and number lists (common/step_driver.hpp, number_list.hpp).
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "common/number_list.hpp"
#include "common/step_driver.hpp"
#include "common/velocity_verlet.hpp"

using namespace fl;

namespace {
// x' = v, v' = -x through the shared velocity-Verlet stages; blows up on request.
struct Oscillator {
  double x = 1, v = 0, a = -1, vp = 0, h = 0;
  long n = 0, blow_at = -1;
  void kick_drift(double dt) { v += 0.5 * dt * a; vp = v + 0.5 * dt * a; x += dt * v; }
  void forces() { a = -x; }
  void kick(double dt) { v += 0.5 * dt * a; }
  void run(long k) {
    for (long i = 0; i < k; ++i, ++n) {
      velocity_verlet_step(*this, 0.01);
      if (n == blow_at) x = std::numeric_limits<double>::quiet_NaN();
    }
  }
  long steps() const { return n; }
  bool finite() const { return std::isfinite(x) && std::isfinite(v); }
};
}  // namespace

TEST_CASE("step driver: observers sample at multiples of their interval from the origin") {
  Oscillator s;
  s.n = 7;  // a resumed run: the origin (3) lies before the start
  std::vector<long> seen;
  std::vector<StepObserver> obs{{5, true, [&](long k) { seen.push_back(k); }}};
  StepRules r;
  r.origin = 3;
  r.max_steps = 20;
  const DriveResult d = drive(s, r, obs);
  CHECK(d.reason == StopReason::MaxSteps);
  CHECK(d.steps == 20);
  CHECK(s.steps() == 27);
  CHECK(seen == std::vector<long>{8, 13, 18, 23});
}

TEST_CASE("step driver: the predicate is checked every K steps and stops the run") {
  Oscillator s;
  long checks = 0;
  StepRules r;
  r.until_every = 40;
  r.until = [&] { ++checks; return s.steps() >= 200; };
  const DriveResult d = drive(s, r);
  CHECK(d.reason == StopReason::Predicate);
  CHECK(s.steps() == 200);
  CHECK(checks == 5);
}

TEST_CASE("step driver: a state that stops being finite ends the run within finite_every steps") {
  Oscillator s;
  s.blow_at = 130;
  StepRules r;
  r.max_steps = 100000;
  r.finite_every = 50;
  const DriveResult d = drive(s, r);
  CHECK(d.reason == StopReason::Failure);
  CHECK(s.steps() == 150);
  CHECK_THAT(d.message, Catch::Contains("non-finite") && Catch::Contains("step 150"));
}

TEST_CASE("step driver: a drive without a stopping rule is refused") {
  Oscillator s;
  CHECK_THROWS_AS(drive(s, StepRules{}), std::invalid_argument);
}

TEST_CASE("the shared velocity-Verlet stages are second order on the harmonic oscillator") {
  auto error_at = [](double dt) {
    Oscillator s;
    const long n = std::lround(10.0 / dt);
    for (long k = 0; k < n; ++k) velocity_verlet_step(s, dt);
    return std::abs(s.x - std::cos(10.0));
  };
  const double p = std::log2(error_at(0.02) / error_at(0.01));
  CHECK(p == Approx(2.0).margin(0.05));
}

TEST_CASE("number lists: comma lists and log ranges, strict about every item") {
  CHECK(parse_number_list("0.1,0.03,1e-2", "--I") == std::vector<double>{0.1, 0.03, 0.01});
  const auto v = parse_number_list("log:1e-3:1e-1:3", "--I");
  REQUIRE(v.size() == 3);
  CHECK(v[1] == Approx(1e-2).epsilon(1e-12));
  CHECK(parse_number_list("log:0.5:8:1", "--I") == std::vector<double>{0.5});
  CHECK_THROWS_WITH(parse_number_list("1e-2x", "--I"), Catch::Contains("--I") && Catch::Contains("1e-2x"));
  CHECK_THROWS_WITH(parse_number_list("0.1,,0.2", "--I"), Catch::Contains("''"));
  CHECK_THROWS_WITH(parse_number_list("0.1,", "--I"), Catch::Contains("''"));
  CHECK_THROWS_WITH(parse_number_list("nan", "--I"), Catch::Contains("finite"));
  CHECK_THROWS_WITH(parse_number_list("-1", "--I"), Catch::Contains("> 0"));
  CHECK_THROWS_WITH(parse_number_list("log:1e-3:1e-2:1e9", "--sweep-I"), Catch::Contains("COUNT"));
  CHECK_THROWS_WITH(parse_number_list("log:1e-3:1e-2:2.5", "--sweep-I"), Catch::Contains("whole number"));
  CHECK_THROWS_WITH(parse_number_list("log:0:1:3", "--sweep-I"), Catch::Contains("FROM > 0"));
  CHECK_THROWS_WITH(parse_number_list("", "--I"), Catch::Contains("empty"));
}
