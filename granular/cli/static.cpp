// granular static: procedure S (stepwise shear stress, mu_stat = tau_max / P); several packs in
// parallel with the per-size table and the fit of Eq. 14.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include "common/option_scope.hpp"
#include "common/parallel_jobs.hpp"
#include "granular/observe/ensemble.hpp"
#include "granular/protocols/procedure_s.hpp"
#include "report.hpp"
#include "subcommand.hpp"

namespace fl::granular::cli {

namespace {
struct StaticArgs {
  std::vector<std::string> from;
  std::string table, out, out_dir, resume;
  StaticOptions so;
  MaterialFlags material;
  long threads = 1, jobs = 0;
  double dt = 0, budget = 0;
  std::string cell_law = "first-order", shear_law = "creep", method = "dynamics";
  bool json_out = false;
};

// by_N and the Eq. 14 fit of an ensemble (with or without the shear-ordered samples)
json size_table(const std::vector<StaticResult>& res, bool skip_ordered, json& fit) {
  std::vector<StaticSample> runs;
  for (const auto& r : res)
    runs.push_back({static_cast<long>(r.N), r.mu_stat, r.records.back().phi, r.ordered(), r.options.tau_step});
  const std::vector<SizeRow> rows = static_by_size(runs, skip_ordered);
  json t = json::array();
  for (const auto& row : rows) t.push_back(to_json(row));
  fit = to_json(fit_eq14(rows));
  return t;
}

// The method and laws from their names, and the options this run uses: FIRE relaxes with an
// undamped inertial cell and the cell shear law.
void parse_static_choices(const CLI::App& app, StaticArgs& a) {
  a.so.cell_law = parse_cell_law(a.cell_law);
  a.so.shear_law = parse_shear_law(a.shear_law);
  a.so.method = parse_static_method(a.method);
  const bool dynamics = a.so.method == StaticMethod::Dynamics;
  const CellLaw cell_law = a.so.cell_law;
  const ShearLaw shear_law = a.so.shear_law;
  const std::string laws = std::string("(the cell law is '") + to_string(cell_law) + "', the shear law '" + a.shear_law + "')";
  refuse_unused_options(app, {
      {{"--shear-law", "--creep-rate", "--creep-stress", "--cell-law", "--cell-damping", "--relax-time", "--checkpoint-steps"},
       dynamics, "--method dynamics (FIRE relaxes with an undamped inertial cell and the cell shear law)"},
      {{"--creep-rate", "--creep-stress"}, dynamics && shear_law == ShearLaw::Creep, "--shear-law creep " + laws},
      {{"--relax-time"}, cell_law == CellLaw::FirstOrder, "--cell-law first-order " + laws},
      {{"--cell-mass", "--cell-damping"}, !dynamics || cell_law == CellLaw::Inertial, "--cell-law inertial or --method fire " + laws},
  });
}

int run_static(StaticArgs& a) {
  if (!a.resume.empty()) {
    if (!a.from.empty()) throw std::invalid_argument("--resume continues a checkpoint: give no --from");
    if (a.so.checkpoint.empty()) a.so.checkpoint = a.resume;  // keep checkpointing into the same file
    a.from = {a.resume};
  }
  if (a.from.empty()) throw std::invalid_argument("--from (a procedure-O configuration) or --resume (a checkpoint) is required");
  if (a.from.size() != 1) {
    if (!a.out.empty()) throw std::invalid_argument("--out needs exactly one run (one --from, or --resume)");
    if (!a.so.checkpoint.empty()) throw std::invalid_argument("--checkpoint needs exactly one run (one --from, or --resume)");
  }
  if (!a.out.empty()) check_writable(a.out, "--out");
  if (!a.table.empty()) check_writable(a.table, "--table");
  if (!a.out_dir.empty()) check_writable(a.out_dir + "/x.tau_max.cfg", "--out-dir");
  if (!(a.budget >= 1 && a.budget <= 1e15) || a.budget != std::floor(a.budget))
    throw std::invalid_argument("--budget must be a whole number of steps >= 1");
  a.so.step_budget = static_cast<long>(a.budget);
  check_static_options(a.so);  // its method and laws: set from their names as the options were parsed
  if (!a.so.checkpoint.empty()) check_writable(a.so.checkpoint, "--checkpoint");
  {  // no output over another, nor over an input (a --resume rewrites its own checkpoint: allowed)
    std::vector<std::pair<std::string, std::string>> outputs{{a.out, "--out"}, {a.table, "--table"}};
    const bool own = !a.resume.empty() && a.so.checkpoint == a.resume;
    if (!a.so.checkpoint.empty() && !own)
      for (const char* ext : {"", ".static", ".at_max"})
        outputs.push_back({a.so.checkpoint + ext, std::string("--checkpoint") + (*ext ? "'s " : "") + ext});
    std::vector<std::pair<std::string, std::string>> inputs;
    for (const auto& f : a.from) inputs.push_back({f, "--from"});
    if (!own && !a.resume.empty()) inputs.push_back({a.resume, "--resume"});
    if (!a.out_dir.empty())
      for (const auto& f : a.from) {
        std::string name = f.substr(f.find_last_of('/') + 1);
        if (name.size() > 4 && name.substr(name.size() - 4) == ".cfg") name.resize(name.size() - 4);
        outputs.push_back({a.out_dir + "/" + name + ".tau_max.cfg", "--out-dir's " + name + ".tau_max.cfg"});
      }
    check_distinct_files(outputs, inputs);
  }
  std::vector<Configuration> cfgs;
  for (const auto& f : a.from) {
    cfgs.push_back(load_configuration(f, a.material.contact()));
    a.material.refuse_for(cfgs.back(), f);
  }
  std::vector<StaticResult> res(cfgs.size());
  parallel_jobs(
      cfgs.size(), a.jobs,
      [&](std::size_t i) {
        auto e = continue_engine(cfgs[i], a.dt, static_cast<int>(a.threads), engine_backend());
        // a resumed run: its records, checked against these options and the engine's own dt
        std::optional<StaticCheckpoint> ck;
        if (!a.resume.empty()) ck = read_static_checkpoint(a.resume, a.so, cfgs[i].steps, e->options().dt);
        const auto print = progress_printer();
        res[i] = procedure_s(*e, a.so, cfgs[i].seed, [&](const StaticProgress& p) { print(progress_line(p)); },
                             ck ? &*ck : nullptr);
      },
      [&](std::size_t i) { return a.from[i]; });
  OutputWrites writes;  // each output where it can be, the JSON below in any case, then the failures
  if (!a.table.empty())
    writes.attempt([&] {
      CsvWriter w(a.table, static_table_columns());
      for (std::size_t i = 0; i < res.size(); ++i) {
        for (const auto& r : res[i].records) w.row(static_table_row(cfgs[i].seed, cfgs[i].s.size(), r));
        if (res[i].failed) w.row(static_table_row(cfgs[i].seed, cfgs[i].s.size(), res[i].failed_record));
      }
      w.close();
    });
  if (!a.out.empty()) writes.attempt([&] { write_configuration(a.out, res[0].at_max); });
  if (!a.out_dir.empty())
    for (std::size_t i = 0; i < res.size(); ++i) {
      std::string name = a.from[i].substr(a.from[i].find_last_of('/') + 1);
      if (name.size() > 4 && name.substr(name.size() - 4) == ".cfg") name.resize(name.size() - 4);
      writes.attempt([&] { write_configuration(a.out_dir + "/" + name + ".tau_max.cfg", res[i].at_max); });
    }
  json out;
  if (res.size() == 1) out = to_json(res[0]);
  else {
    out["runs"] = json::array();
    for (auto& r : res) out["runs"].push_back(to_json(r));
    // per size: mean, standard deviation (Table VI's Delta mu_stat) and standard error; with
    // --bond-order, shear-ordered samples (Appendix: a crystal, another material state) are left
    // out of by_N and of the fit, and listed in by_N_all with them
    json fit;
    out["by_N"] = size_table(res, a.so.bond_order, fit);
    out["fit"] = fit;
    if (a.so.bond_order) {
      json fit_all;
      out["by_N_all"] = size_table(res, false, fit_all);
      out["fit_all"] = fit_all;
      long n_ordered = 0;
      for (auto& r : res) n_ordered += r.ordered() ? 1 : 0;
      out["ordered_samples_left_out"] = n_ordered;
    }
  }
  if (a.json_out) std::cout << json_text(out);
  else {
    std::printf("procedure S: %zu run(s), delta tau = %g P, a tau fails after a strain of %g or %ld steps\n",
                res.size(), a.so.tau_step, a.so.fail_strain, a.so.step_budget);
    std::printf("%6s %8s %8s %9s %9s %9s %7s %8s %8s\n", "N", "seed", "mu_stat", "phi_iso", "phi_max", "gamma_max",
                "z_max", "steps", "wall_s");
    for (auto& r : res) {
      const TauRecord& m = r.records.back();
      std::printf("%6zu %8llu %8.4f %9.5f %9.5f %9.5f %7.3f %8ld %8.1f%s\n", r.N, r.seed, r.mu_stat, r.phi_iso, m.phi,
                  m.gamma, m.z, r.steps, r.wall_s, r.failed ? "" : "  (tau limit reached: lower bound)");
    }
    if (out.contains("by_N")) std::cout << "by N: " << out["by_N"].dump() << "\nfit (Eq. 14): " << out["fit"].dump() << "\n";
  }
  writes.raise();  // an output that failed: named, exit non-zero (the result is on stdout)
  return 0;
}
}  // namespace

Subcommand static_command() {
  return {"static", "procedure S: stepwise shear stress tau at sigma_aa = P, mu_stat = tau_max / P",
          [](CLI::App& app) -> Action {
            auto a = std::make_shared<StaticArgs>();
            StaticOptions& so = a->so;
            a->budget = double(so.step_budget);  // a double so that 5e7 is accepted
            app.add_option("--from", a->from,
                           "procedure-O configuration(s) (ours, or LAMMPS data); several: run in parallel, fit mu_stat(N), Eq. 14");
            app.add_option("--checkpoint", so.checkpoint,
                           "after every equilibrated tau write FILE (the state) and FILE.static (records, options); "
                           "inside a tau too, every --checkpoint-steps steps and at SIGINT/SIGTERM (with FILE.at_max)");
            app.add_option("--checkpoint-steps", so.checkpoint_steps,
                           "with --checkpoint: steps between checkpoints inside a tau (a multiple of --check-interval; "
                           "0: after each equilibrated tau only; method dynamics only)")
                ->capture_default_str();
            app.add_option("--resume", a->resume,
                           "continue the staircase of this checkpoint (with the options it was started with: a "
                           "mismatch is an error); it keeps checkpointing into the same file");
            add_material_flags(app, a->material);
            app.add_option("--method", a->method,
                           "relaxation at each tau: dynamics (damped MD with the cell and shear laws) | fire (FIRE "
                           "minimisation of the enthalpy at fixed stress over grains and an undamped inertial cell)")
                ->capture_default_str();
            app.add_option("--tau-step", so.tau_step, "shear stress increment delta tau [P]")->capture_default_str();
            app.add_option("--tau-limit", so.tau_limit, "stop once this tau [P] is in equilibrium (mu_stat is then a lower bound)")
                ->capture_default_str();
            app.add_option("--budget", a->budget, "steps allowed at each tau before it counts as failed (paper: 5e7)")
                ->capture_default_str();
            app.add_option("--fail-strain", so.fail_strain,
                           "a tau fails once the shear strain accumulated at it exceeds this (the pack flows)")
                ->capture_default_str();
            app.add_option("--shear-law", a->shear_law,
                           "law of the shear: creep (gdot = I_S (sigma12 + tau) / dtau_S, kappa-free) | cell (the --cell-law)")
                ->capture_default_str();
            app.add_option("--creep-rate", so.creep_rate, "creep law: I_S, the shear rate [sqrt(aP/m)] at a stress error dtau_S")
                ->capture_default_str();
            app.add_option("--creep-stress", so.creep_stress, "creep law: dtau_S [P]")->capture_default_str();
            app.add_option("--check-interval", so.check_interval, "steps between equilibrium tests")->capture_default_str();
            app.add_option("--force-tol", so.tol.force, "equilibrium: max net force on a grain [P a^2]")->capture_default_str();
            app.add_option("--stress-tol", so.tol.stress, "equilibrium: stress error (relative on sigma_aa, |sigma12 + tau|/P)")
                ->capture_default_str();
            app.add_option("--kinetic-tol", so.tol.kinetic, "equilibrium: kinetic energy per grain [P a^3]")->capture_default_str();
            app.add_option("--relax-time", so.relax_time, "cell control relaxation time tau_c [sqrt(m/(aP))]")->capture_default_str();
            app.add_option("--max-rate", so.max_rate, "largest cell strain rate [sqrt(aP/m)]")->capture_default_str();
            app.add_option("--cell-law", a->cell_law, "cell law of the axes and the shear: first-order (tau_c) | inertial (c_W, zeta_c)")
                ->capture_default_str();
            app.add_option("--cell-mass", so.cell_mass, "inertial law: c_W in W = c_W N m L^2")->capture_default_str();
            app.add_option("--cell-damping", so.cell_damping, "inertial law: fraction of the critical damping")->capture_default_str();
            app.add_option("--dt", a->dt, "time step (0: default of the material)")->capture_default_str();
            add_threads_option(app, a->threads, "; several runs at once: --jobs");
            app.add_option("--jobs", a->jobs, "runs in parallel (0: all cores)")->capture_default_str();
            app.add_option("--table", a->table, "write the per-tau table of every run (CSV, column 'sample' = seed)");
            app.add_option("--force-distribution", so.force_bins, "p(f) at tau_max with this many bins on [0, 6) (0: none)")
                ->capture_default_str();
            app.add_flag("--bond-order", so.bond_order, "Q4, Q6, fcc/hcp-like fractions at tau = 0 and tau_max ('ordered' flag)");
            app.add_option("--out", a->out, "write the equilibrium state at tau_max (one --from only)");
            app.add_option("--out-dir", a->out_dir, "write each run's state at tau_max to DIR/<name of --from>.tau_max.cfg");
            app.add_flag("--json", a->json_out, "print the JSON summary on stdout");
            check_when_parsed(app, [a, &app] { parse_static_choices(app, *a); });
            return [a] { return run_static(*a); };
          }};
}

}  // namespace fl::granular::cli
