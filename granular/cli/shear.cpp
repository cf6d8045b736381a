// granular shear: procedure D (steady simple shear at constant I), resumable from checkpoints.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "common/option_scope.hpp"
#include "granular/protocols/procedure_d.hpp"
#include "report.hpp"
#include "subcommand.hpp"

namespace fl::granular::cli {

void refuse_unused_cell_flags(const CLI::App& app, const ShearOptions& so, bool fixed_volume);  // below

namespace {
struct ShearArgs {
  std::string from, resume, out, series, profile_series;
  ShearOptions so;
  MaterialFlags material;
  double lammps_gdot = 0;
  double set_zeta = -1;
  double phi = 0;
  long threads = 1;
  double dt = 0;
  std::string cell_law = "inertial";
  bool json_out = false, allow_control_failure = false;
};

// A resumed run continues the checkpoint's protocol: a cell law or parameter other than the one the
// run was started with would mix two protocols under one label, so it is refused, naming both values.
void refuse_other_control(const CellControl& k, const ShearOptions& opt) {
  const CellControl o = shear_control(k, opt);  // what this run's options make of the checkpoint's control
  auto refuse = [](const std::string& flag, const std::string& mine, const std::string& theirs) {
    throw std::invalid_argument(flag + " " + mine + " differs from the checkpoint's " + theirs +
                                " (resume with the run's own value; a new protocol starts --from a pack)");
  };
  auto num = [](double x) { char b[32]; std::snprintf(b, sizeof b, "%.6g", x); return std::string(b); };
  if (k.stress_axis[1] != o.stress_axis[1])
    refuse("--fixed-volume", opt.fixed_volume ? "(given)" : "(not given)", k.stress_axis[1] ? "sigma_22 control" : "fixed volume");
  if (k.law != o.law) refuse("--cell-law", to_string(o.law), to_string(k.law));
  if (opt.fixed_volume) return;  // no sigma_22 law: its parameters do not act
  if (k.law == CellLaw::Inertial) {
    if (k.mass != o.mass) refuse("--cell-mass", num(o.mass), num(k.mass));
    if (k.damping != o.damping) refuse("--cell-damping", num(o.damping), num(k.damping));
  } else if (k.relax_time != o.relax_time) {
    refuse("--relax-time", num(o.relax_time), num(k.relax_time));
  }
  if (k.max_rate != o.max_rate) refuse("--max-rate", num(o.max_rate), num(k.max_rate));
}

int run_shear(ShearArgs& a) {  // a.so.cell_law: set from --cell-law as the options were parsed
  if (a.from.empty() == a.resume.empty()) throw std::invalid_argument("give exactly one of --from or --resume");
  // outputs are checked before the run: a bad path fails now, not after hours of shear
  if (!a.out.empty()) check_writable(a.out, "--out");
  if (!a.series.empty()) check_writable(a.series, "--series");
  if (!a.so.checkpoint.empty()) check_writable(a.so.checkpoint, "--checkpoint");
  if (!a.profile_series.empty()) {
    if (a.so.profile_slices <= 0) throw std::invalid_argument("--profile-series needs --profiles N (the slices of each profile)");
    check_writable(a.profile_series, "--profile-series");
  }
  // no output over another, nor over the input (a --resume rewrites its own checkpoint: allowed)
  std::vector<std::pair<std::string, std::string>> outputs{{a.out, "--out"}, {a.series, "--series"},
                                                           {a.profile_series, "--profile-series"}};
  const bool own_checkpoint = !a.resume.empty() && (a.so.checkpoint.empty() || a.so.checkpoint == a.resume);
  if (!a.so.checkpoint.empty() && !own_checkpoint) {
    outputs.push_back({a.so.checkpoint, "--checkpoint"});
    outputs.push_back({a.so.checkpoint + ".samples", "--checkpoint's .samples"});
  }
  check_distinct_files(outputs, {{a.from, "--from"}, {a.resume, "--resume"}, {a.resume.empty() ? "" : a.resume + ".samples",
                                                                                "--resume's .samples"}});
  const std::string path = a.resume.empty() ? a.from : a.resume;
  Configuration c = a.resume.empty() ? load_configuration(path, a.material.contact(), a.lammps_gdot)
                                     : read_configuration(path);
  a.material.refuse_for(c, path, {"--gdot"});
  if (a.set_zeta >= 0) {
    if (!a.resume.empty()) throw std::invalid_argument("--set-zeta applies to --from (a checkpoint keeps its material)");
    c.contact.zeta = a.set_zeta;
    c.has_dynamics = false;  // forces recomputed with the new damping
  }
  if (a.phi != 0) {
    if (!a.so.fixed_volume) throw std::invalid_argument("--phi needs --fixed-volume (the sigma_22 law sets Phi itself)");
    if (!a.resume.empty()) throw std::invalid_argument("--phi applies to --from (a checkpoint keeps its cell)");
    impose_solid_fraction(c, a.phi);
  }
  auto e = continue_engine(c, a.dt, static_cast<int>(a.threads), engine_backend());
  std::vector<Sample> prev;
  long start_step = -1;
  double wall_before = 0;  // NaN after read_samples: a checkpoint of an earlier version, without it
  if (!a.resume.empty()) {
    double ck_I = NAN;
    prev = read_samples(a.resume, start_step, &ck_I, &wall_before);
    if (std::isfinite(ck_I) && ck_I != a.so.I)
      throw std::invalid_argument("--I " + std::to_string(a.so.I) + " differs from the checkpoint's I = " +
                                  std::to_string(ck_I) + " (resume with the run's own --I)");
    if (a.so.checkpoint.empty()) a.so.checkpoint = a.resume;
    refuse_other_control(c.control, a.so);
  }
  const auto print = progress_printer();
  const ShearResult r = procedure_d(*e, a.so, c.seed, prev, start_step,
                                    [&](const ShearProgress& p) { print(progress_line(p)); }, wall_before);
  OutputWrites writes;  // each output where it can be, the result below in any case, then the failures
  if (!a.out.empty()) writes.attempt([&] { write_configuration(a.out, snapshot(*e, c.seed)); });
  if (!a.series.empty()) writes.attempt([&] { write_shear_series(a.series, r); });
  if (!a.profile_series.empty()) writes.attempt([&] { write_profile_series(a.profile_series, r); });
  if (a.json_out) std::cout << json_text(to_json(r));
  else {
    std::printf("procedure D: N = %zu, I = %g, strain %.3g (transient until %.3g)\n", r.N, r.I, r.strain_total,
                r.strain_transient);
    std::printf("  mu* = %.4f +- %.4f (rel. fluct. %.3f, top 1%% %.4f)\n", r.mu.mean, r.mu.err, r.mu.rel_fluct, r.mu.top1);
    std::printf("  Phi = %.5f +- %.5f, z = %.3f, delta_e/(m a^2 gdot^2) = %.4g\n", r.phi.mean, r.phi.err, r.z.mean,
                r.delta_e_norm.mean);
    std::printf("  <sigma_22>/P = %.5f +- %.5f (rel. fluct. %.3f; %s law)\n", r.sigma22.mean, r.sigma22.err,
                r.sigma22.rel_fluct, to_string(r.options.cell_law));
    std::printf("  %.1f s\n", r.wall_s);
  }
  writes.raise();  // an output that failed: named, exit non-zero (the result is on stdout)
  if (!r.control_ok) {
    const double miss = std::abs(r.sigma22.mean - 1.0);
    char why[200];
    if (miss > kControlMiss || r.sigma22.rel_fluct > kControlFluct)
      std::snprintf(why, sizeof why, "misses 1 by %.3g (bound %g) with a relative fluctuation of %.3g (bound %g): "
                    "is dt too large for the contacts?", miss, kControlMiss, r.sigma22.rel_fluct, kControlFluct);
    else
      std::snprintf(why, sizeof why, "misses 1 by more than --control-tol %g plus 3 of its errors", a.so.control_tol);
    std::fprintf(stderr, "granular: %s: the sigma_22 control failed: <sigma_22>/P = %.5f %s (the averages above are "
                 "not at sigma_22 = P)\n", a.allow_control_failure ? "warning" : "error", r.sigma22.mean, why);
    if (!a.allow_control_failure) return 3;
  }
  return 0;
}
}  // namespace

// The sigma_22 law (shared by shear and sweep).
void add_cell_law_flags(CLI::App& app, ShearOptions& so, std::string& law) {
  app.add_option("--cell-law", law, "sigma_22 law: inertial (c_W, zeta_c) | first-order (tau_c)")->capture_default_str();
  app.add_option("--cell-mass", so.cell_mass, "inertial law: c_W in W = c_W N m L^2")->capture_default_str();
  app.add_option("--cell-damping", so.cell_damping, "inertial law: fraction of the critical damping of the breathing mode")
      ->capture_default_str();
  app.add_option("--relax-time", so.relax_time, "first-order law: relaxation time tau_c")->capture_default_str();
  app.add_option("--max-rate", so.max_rate, "largest cell strain rate (at least I)")->capture_default_str();
  app.add_option("--control-tol", so.control_tol, "control_ok when |<sigma_22>/P - 1| <= this + 3 blocking errors of the mean (and <= 0.05, with a relative fluctuation <= 0.5)")->capture_default_str();
}

// The cell-law options a run uses: the inertial law's or the first-order law's, none at fixed volume.
void refuse_unused_cell_flags(const CLI::App& app, const ShearOptions& so, bool fixed_volume) {
  const bool inertial = so.cell_law == CellLaw::Inertial;
  const std::string law = std::string("(the law is '") + to_string(so.cell_law) + "')";
  refuse_unused_options(app, {
      {{"--cell-law", "--cell-mass", "--cell-damping", "--relax-time", "--max-rate", "--control-tol", "--allow-control-failure"},
       !fixed_volume,
       "the sigma_22-controlled cell (this run holds L2 fixed: --fixed-volume)"},
      {{"--cell-mass", "--cell-damping"}, !fixed_volume && inertial, "--cell-law inertial " + law},
      {{"--relax-time"}, !fixed_volume && !inertial, "--cell-law first-order " + law},
  });
}

// The procedure-D options shared by shear and sweep.
void add_shear_observables(CLI::App& app, ShearOptions& so) {
  app.add_option("--profiles", so.profile_slices, "velocity profile v1(x2) with this many slices (0: none)")
      ->capture_default_str();
  app.add_option("--force-distribution", so.force_bins, "p(f) histogram with this many bins on [0, 6] (0: none)")
      ->capture_default_str();
  app.add_flag("--bond-order", so.bond_order, "Q4, Q6 and fcc/hcp-like fractions of the final state (flags 'ordered')");
}

Subcommand shear_command() {
  return {"shear", "procedure D: steady simple shear at constant inertial number I", [](CLI::App& app) -> Action {
            auto a = std::make_shared<ShearArgs>();
            ShearOptions& so = a->so;
            app.add_option("--from", a->from, "procedure-O configuration (ours, or a LAMMPS data file)");
            app.add_option("--resume", a->resume, "continue from this checkpoint (give the --I, --strain and --sample-strain it was started with; a mismatch is an error)");
            add_material_flags(app, a->material);
            app.add_option("--gdot", a->lammps_gdot, "LAMMPS files: shear rate of the streaming velocity in the file")
                ->capture_default_str();
            app.add_option("--set-zeta", a->set_zeta, "shear with this damping zeta instead of the configuration's (the zeta study)")
                ->check(CLI::Range(0.0, 100.0));
            app.add_option("--I", so.I, "inertial number I = gdot sqrt(m/(aP))")->capture_default_str();
            app.add_option("--strain", so.strain, "total shear strain")->capture_default_str();
            app.add_flag("--fixed-volume", so.fixed_volume, "hold L2 fixed (default: sigma_22 = P)");
            app.add_option("--phi", a->phi, "with --fixed-volume: first bring the configuration to this solid fraction (L2 rescaled; 0: as it is)")
                ->capture_default_str();
            app.add_option("--sample-strain", so.sample_strain, "strain between samples (0: 1e-3, at least every 10 steps)")
                ->capture_default_str();
            app.add_option("--dt", a->dt, "time step (0: default of the material)")->capture_default_str();
            add_threads_option(app, a->threads);
            add_cell_law_flags(app, so, a->cell_law);
            app.add_flag("--allow-control-failure", a->allow_control_failure,
                         "exit 0 even when <sigma_22> misses P by more than --control-tol (a warning is printed)");
            add_shear_observables(app, so);
            app.add_option("--profile-series", a->profile_series, "with --profiles: write every sample's profile (CSV)");
            app.add_option("--series", a->series, "write the time series (CSV)");
            app.add_option("--checkpoint", so.checkpoint, "checkpoint file (configuration + samples)");
            app.add_option("--checkpoint-every", so.checkpoint_strain, "strain between checkpoints")->capture_default_str();
            app.add_option("--out", a->out, "write the final configuration");
            app.add_flag("--json", a->json_out, "print the JSON summary on stdout");
            check_when_parsed(app, [a, &app] {
              a->so.cell_law = parse_cell_law(a->cell_law);
              refuse_unused_cell_flags(app, a->so, a->so.fixed_volume);
              check_shear_options(a->so);
            });
            return [a] { return run_shear(*a); };
          }};
}

}  // namespace fl::granular::cli
