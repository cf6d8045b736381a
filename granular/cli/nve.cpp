// granular nve: the energy of an undamped pack (zeta = 0) in a fixed cell over time — the check of
// the integrator's energy conservation (velocity Verlet: a bounded error ~ dt^2, no drift), with
// random velocities added so that contacts open and close (Tutorial 5; docs/granular.md, Time step).
#include <cmath>
#include <iostream>
#include <random>

#include "granular/io/configuration.hpp"
#include "report.hpp"
#include "subcommand.hpp"

namespace fl::granular::cli {

namespace {
struct NveArgs {
  std::string from;
  MaterialFlags material;
  double dt = 0, v_rms = 0.03, zeta = 0;
  long steps = 100000, seed = 1, samples = 100;
  bool json_out = false;
};

int run_nve(const NveArgs& a) {
  if (a.steps < 1 || a.steps > 1000000000) throw std::invalid_argument("--steps must be in [1, 1e9]");
  if (a.samples < 2 || a.samples > a.steps) throw std::invalid_argument("--samples must be in [2, --steps]");
  if (!(a.v_rms >= 0) || !(a.v_rms <= 10)) throw std::invalid_argument("--v-rms must be in [0, 10] sqrt(aP/m)");
  Configuration c = load_configuration(a.from, a.material.contact());
  a.material.refuse_for(c, a.from);
  c.contact.zeta = a.zeta;  // undamped unless asked: the energy is then a constant of the motion
  std::mt19937_64 rng(static_cast<unsigned long long>(a.seed));
  std::normal_distribution<double> g(0.0, a.v_rms / std::sqrt(3.0));
  for (auto& u : c.u) u = {g(rng), g(rng), g(rng)};
  c.has_dynamics = false;  // the file's forces belong to its own velocities and damping: recomputed
  c.gdot = 0;
  c.steps = 0;  // a new run with its own clock: the step count schedules the grains' spatial sorts,
  c.time = 0;   // hence the rounding of the sums (the same pack at another step count: other bits)
  for (double& r : c.erate) r = 0;
  auto ep = continue_engine(c, a.dt, 1, engine_backend());  // the pack checks (solid fraction, nested grains) of every subcommand
  Engine& e = *ep;
  e.set_control(CellControl{});  // fixed cell: no strain rates, no stress control
  const double dt = e.options().dt;
  auto energy = [&] { return e.kinetic_energy() + e.potential_energy(); };
  const double E0 = energy();
  if (!(E0 > 0)) throw std::invalid_argument("the pack has no energy to conserve (give --v-rms > 0)");
  double max_err = 0, max_first = 0, final_err = 0;
  const long chunk = a.steps / a.samples;
  for (long k = 1; k <= a.samples; ++k) {
    e.run(k < a.samples ? chunk : a.steps - chunk * (a.samples - 1));
    if (const std::string why = e.blowup(); !why.empty())
      throw std::runtime_error("blow-up at step " + std::to_string(e.steps()) + ": " + why);
    final_err = (energy() - E0) / E0;
    max_err = std::max(max_err, std::abs(final_err));
    if (2 * k <= a.samples) max_first = max_err;
  }
  json j{{"N", e.size()}, {"kappa", c.contact.kappa}, {"zeta", c.contact.zeta}, {"dt", dt},
         {"dt_over_default", dt / default_dt(c.contact)}, {"steps", a.steps}, {"v_rms", a.v_rms},
         {"energy_initial", E0}, {"max_relative_energy_error", max_err},
         {"max_relative_energy_error_first_half", max_first}, {"relative_energy_change_final", final_err}};
  if (a.json_out) std::cout << json_text(j);
  else
    std::printf("N = %zu, zeta = %g, dt = %.4g (%.3g x default), %ld steps: max |E - E0|/E0 = %.3e (first half %.3e), "
                "final %+.3e\n", e.size(), c.contact.zeta, dt, dt / default_dt(c.contact), a.steps, max_err,
                max_first, final_err);
  return 0;
}
}  // namespace

Subcommand nve_command() {
  return {"nve", "energy conservation of an undamped pack in a fixed cell (velocity Verlet's error against dt)",
          [](CLI::App& app) -> Action {
            auto a = std::make_shared<NveArgs>();
            app.add_option("--from", a->from, "configuration (ours, or a LAMMPS data file)")->required();
            add_material_flags(app, a->material);
            app.add_option("--set-zeta", a->zeta, "damping of the run (0: undamped, the energy is conserved)")->capture_default_str();
            app.add_option("--v-rms", a->v_rms, "rms of the random velocities given to the grains [sqrt(aP/m)]")->capture_default_str();
            app.add_option("--seed", a->seed, "seed of the random velocities")->capture_default_str();
            app.add_option("--dt", a->dt, "time step (0: the material's default)")->capture_default_str();
            app.add_option("--steps", a->steps, "steps to run")->capture_default_str();
            app.add_option("--samples", a->samples, "energy samples over the run")->capture_default_str();
            app.add_flag("--json", a->json_out, "print JSON");
            return [a] { return run_nve(*a); };
          }};
}

}  // namespace fl::granular::cli
