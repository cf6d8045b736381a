// granular collide: the two-grain head-on collision (restitution coefficient e_N, duration).
#include <cstdio>
#include <iostream>
#include <memory>

#include "common/io.hpp"
#include "subcommand.hpp"

namespace fl::granular::cli {

namespace {
struct CollideArgs {
  double zeta = 0.98, kappa = 8.4e3, v0 = 1.0;
  std::string convention = "secant";
  bool json_out = false;
};

int run_collide(const CollideArgs& a) {
  HertzContact c;
  c.kappa = a.kappa;
  c.zeta = a.zeta;
  c.convention = parse_convention(a.convention);
  const CollisionResult r = collide(c, a.v0);
  json j{{"zeta", c.zeta},           {"kappa", c.kappa},   {"damping_convention", a.convention},
         {"v0", a.v0},               {"e_N", r.e_N},       {"sticks", r.sticks},
         {"duration", r.duration},   {"duration_linear_periods", r.duration_linear},
         {"peak_overlap", r.peak_overlap}, {"peak_force", r.peak_force}};
  if (a.json_out) std::cout << json_text(j);
  else {
    std::printf("collision: zeta = %g (%s), kappa = %g, v0 = %g\n", c.zeta, a.convention.c_str(), c.kappa, a.v0);
    std::printf("  e_N = %.6g%s\n", r.e_N, r.sticks ? "  (the pair sticks: the overlap decays to zero without separating)" : "");
    std::printf("  duration = %.5g sqrt(m/(aP)) = %.4g linearised periods, peak overlap = %.4g a\n", r.duration,
                r.duration_linear, r.peak_overlap);
  }
  return 0;
}
}  // namespace

Subcommand collide_command() {
  return {"collide", "two-grain head-on collision: restitution coefficient e_N and contact duration",
          [](CLI::App& app) -> Action {
            auto a = std::make_shared<CollideArgs>();
            app.add_option("--zeta", a->zeta, "damping coefficient")->capture_default_str();
            app.add_option("--kappa", a->kappa, "stiffness number")->capture_default_str();
            app.add_option("--damping-convention", a->convention, "tangent | secant")->capture_default_str();
            app.add_option("--v0", a->v0, "impact velocity [sqrt(aP/m)]")->capture_default_str();
            app.add_flag("--json", a->json_out, "print JSON");
            return [a] { return run_collide(*a); };
          }};
}

}  // namespace fl::granular::cli
