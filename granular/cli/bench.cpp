// granular bench: particle-steps per second of the shear step on a dense packing (not a test:
// docs/performance numbers come from here, interleaved with the peer's runs).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sys/resource.h>

#include "common/io.hpp"
#include "common/provenance.hpp"
#include "common/statistics.hpp"
#include "granular/simd/simd_target.hpp"
#include "subcommand.hpp"

namespace fl::granular::cli {

namespace {
long max_rss_kB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;  // kB on Linux
}

struct BenchArgs {
  std::string file;
  double I = 0.03, dt = 1e-3, skin = 0.1;
  long steps = 5000, threads = 1, replicate = 1;
  std::string kernel = "auto";
  bool fixed_volume = false, averages = false, json_out = false;
  MaterialFlags material;
};

int run_bench(const BenchArgs& a) {
  if (a.steps < 1) throw std::invalid_argument("--steps must be >= 1");
  if (a.replicate < 1 || a.replicate > 16) throw std::invalid_argument("--replicate must be in [1, 16]");
  Configuration c = load_configuration(a.file, a.material.contact(), a.I, static_cast<int>(a.replicate));
  a.material.refuse_for(c, a.file);
  CellControl ctl;
  ctl.shear_rate = a.I;
  ctl.stress_axis[1] = !a.fixed_volume;
  EngineOptions eo;
  eo.dt = resolve_dt(a.dt, c.contact);
  eo.threads = static_cast<int>(a.threads);
  eo.skin = a.skin;
  eo.backend = engine_backend();
  if (a.kernel != "auto") {  // --kernel auto: the program's default (FRICTIONLESS_KERNEL, or the CPU's)
    try {
      eo.backend.kernel = pair_kernel_named(a.kernel, eo.backend.simd);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("--kernel: ") + e.what());
    }
  }
  // the provenance names the loop this run used (main recorded the program's default)
  set_provenance_field("engine", {{"kernel", to_string(eo.backend.kernel)}, {"simd_target", to_string(eo.backend.simd)},
                                  {"roots", to_string(eo.backend.roots)}});
  c.control = ctl;
  Engine e(Model{c.contact, eo}, c);
  e.set_control(ctl);  // shear at --I whatever the file's own control (a held shear takes its rate now)
  e.run(std::min<long>(200, a.steps));  // warm-up
  const long b0 = e.neighbor_builds();
  std::vector<double> mus, phis;
  const auto t0 = std::chrono::steady_clock::now();
  if (a.averages) {
    mus.reserve(a.steps / 10 + 1);
    for (long k = 0; k < a.steps; k += 10) {
      e.run(10);
      mus.push_back(std::abs(e.stress()(0, 1)) / e.stress()(1, 1));
      phis.push_back(e.solid_fraction());
    }
  } else {
    e.run(a.steps);
  }
  const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // a timing of a blown-up run is no timing: the same check as the procedures' step driver
  if (const std::string b = e.blowup(); !e.finite() || !b.empty())
    throw std::runtime_error("bench: the run blew up (" + (b.empty() ? std::string("a non-finite velocity, force or stress") : b) +
                             ") at --dt " + std::to_string(eo.dt) + "; the material's default dt is " +
                             std::to_string(resolve_dt(0, c.contact)) + ": no timing of it is reported");
  const double pps = double(e.size()) * a.steps / w;
  json j{{"N", e.size()}, {"steps", a.steps}, {"threads", a.threads}, {"kernel", to_string(eo.backend.kernel)}, {"simd_target", to_string(eo.backend.simd)},
         {"roots", to_string(eo.backend.roots)}, {"dt", eo.dt}, {"I", a.I},
         {"sigma22_control", !a.fixed_volume}, {"wall_s", w}, {"particle_steps_per_s", pps},
         {"ns_per_particle_step", 1e9 / pps}, {"neighbor_builds", e.neighbor_builds() - b0},
         {"pairs_in_list", e.neighbor_pairs()}, {"mu", std::abs(e.stress()(0, 1)) / e.stress()(1, 1)},
         {"phi", e.solid_fraction()}, {"gamma", e.cell().gamma()}, {"kappa", c.contact.kappa},
         {"max_rss_kB", max_rss_kB()}};
  if (a.averages && mus.size() >= 2) {
    const auto bm = blocking_error(mus), bp = blocking_error(phis);
    j["mu_mean"] = bm.mean; j["mu_err"] = bm.error; j["phi_mean"] = bp.mean; j["phi_err"] = bp.error;
    j["strain"] = a.I * eo.dt * a.steps;
  }
  if (a.json_out) std::cout << json_text(j);
  else
    std::printf("N = %zu, %ld steps, %ld thread(s): %.3g particle-steps/s (%.1f ns per particle-step), %ld list builds\n",
                e.size(), a.steps, a.threads, pps, 1e9 / pps, long(e.neighbor_builds() - b0));
  return 0;
}
}  // namespace

Subcommand bench_command() {
  return {"bench", "particle-steps per second of the shear step on a dense packing", [](CLI::App& app) -> Action {
            auto a = std::make_shared<BenchArgs>();
            app.add_option("--from", a->file, "configuration (ours or LAMMPS data)")->required();
            app.add_option("--I", a->I, "inertial number = shear rate")->capture_default_str();
            app.add_option("--dt", a->dt, "time step (0: the material's default, 1/40 of the contact period)")
                ->capture_default_str();
            app.add_option("--steps", a->steps, "steps to time")->capture_default_str();
            add_threads_option(app, a->threads);
            app.add_option("--skin", a->skin, "Verlet skin")->capture_default_str();
            app.add_option("--kernel", a->kernel, "force loop: auto (simd on AVX-512, else scalar), simd (vectorised), simd-rsqrt (simd with reciprocal square roots by vrsqrt14pd + Newton steps; AVX-512) or scalar (the reference)")
                ->capture_default_str();
            app.add_option("--replicate", a->replicate, "replicate the configuration R x R x R times")->capture_default_str();
            add_material_flags(app, a->material, "tangent");  // the peer deck's default variant A
            app.add_flag("--fixed-volume", a->fixed_volume, "hold L2 fixed (default: sigma_22 = P controlled, as the peer deck)");
            app.add_flag("--json", a->json_out, "print JSON");
            app.add_flag("--averages", a->averages,
                         "also time-average mu and phi every 10 steps (blocking errors); for the dt study");
            return [a] { return run_bench(*a); };
          }};
}

}  // namespace fl::granular::cli
