// granular sweep: procedure D over a list of I (parallel runs), with the fits of Eqs. 6 and 11.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "common/interrupt.hpp"
#include "common/number_list.hpp"
#include "common/parallel_jobs.hpp"
#include "granular/observe/ensemble.hpp"
#include "granular/protocols/procedure_d.hpp"
#include "report.hpp"
#include "subcommand.hpp"

namespace fl::granular::cli {

void add_shear_observables(CLI::App& app, ShearOptions& so);  // shear.cpp
void add_cell_law_flags(CLI::App& app, ShearOptions& so, std::string& law);
void refuse_unused_cell_flags(const CLI::App& app, const ShearOptions& so, bool fixed_volume);

namespace {
struct SweepArgs {
  std::string from, list, out, strain = "5", series_dir;
  long jobs = 0;
  std::string cell_law = "inertial";
  bool fixed = false, json_out = false, allow_control_failure = false;
  ShearOptions so;
  MaterialFlags material;
};

int run_sweep(const SweepArgs& a) {
  const std::vector<double> Is = parse_number_list(a.list, "--I");
  if (!a.out.empty()) check_writable(a.out, "--out");
  if (!a.series_dir.empty()) check_writable(a.series_dir + "/D_I.csv", "--series-dir");
  const ShearOptions base = a.so;  // its cell_law set from --cell-law as the options were parsed
  std::vector<double> strains = parse_number_list(a.strain, "--strain");
  if (strains.size() == 1) strains.assign(Is.size(), strains[0]);
  if (strains.size() != Is.size()) throw std::invalid_argument("--strain: give one value or one per --I value");
  const Configuration c = load_configuration(a.from, a.material.contact());
  a.material.refuse_for(c, a.from);
  std::vector<json> res(Is.size());
  std::vector<char> done(Is.size(), 0);
  auto num = [](const json& j, const char* k) { return j[k].is_number() ? j[k].get<double>() : NAN; };
  auto write_table = [&] {  // the finished points (all of them, unless a signal stopped the sweep)
    const std::vector<std::string> keys{"N", "kappa", "zeta", "sigma22_mean", "sigma22_rel_fluct",
                                        "mu", "mu_err", "mu_rel_fluct", "mu_rel_fluct_err", "mu_top1", "mu_top1_err", "mu_top1_excursions",
                                        "phi", "phi_err", "phi_rel_fluct", "phi_rel_fluct_err", "phi_top1", "phi_top1_err", "phi_top1_excursions",
                                        "z", "z_err", "delta_e_norm", "delta_e_norm_err", "F12", "F11_F22", "F33", "rattler_fraction",
                                        "strain_transient", "strain_total", "steps", "wall_s"};
    std::vector<Column> cols{{"I", "1"}};
    for (const auto& k : keys) cols.push_back({k, k == "wall_s" ? "s" : "1"});
    CsvWriter w(a.out, cols);
    for (std::size_t i = 0; i < Is.size(); ++i) {
      if (!done[i]) continue;
      std::vector<double> row{Is[i]};
      for (const auto& k : keys) row.push_back(num(res[i], k.c_str()));
      w.row(row);
    }
    w.close();
  };
  try {
  parallel_jobs(
      Is.size(), a.jobs,
      [&](std::size_t i) {
        auto e = continue_engine(c, 0, 1, engine_backend());
        ShearOptions o = base;
        o.I = Is[i];
        o.strain = strains[i];
        o.fixed_volume = a.fixed;
        char tag[48];
        std::snprintf(tag, sizeof tag, "[sweep I = %g] ", Is[i]);
        const auto print = progress_printer(tag);
        const ShearResult r = procedure_d(*e, o, c.seed, {}, -1, [&](const ShearProgress& p) { print(progress_line(p)); });
        if (!a.series_dir.empty()) {
          std::ostringstream name, pn;
          name << a.series_dir << "/D_I" << Is[i] << ".csv";
          write_shear_series(name.str(), r);
          if (o.profile_slices > 0) {
            pn << a.series_dir << "/profiles_I" << Is[i] << ".csv";
            write_profile_series(pn.str(), r);
          }
        }
        res[i] = to_json(r);
        done[i] = 1;
        progress_printer()("[sweep] I = " + std::to_string(Is[i]) + " done");
      },
      [&](std::size_t i) { return "I = " + std::to_string(Is[i]); });
  } catch (const Interrupted& ex) {
    // nothing computed is lost: the points that finished go into the table before the exit
    const long n = std::count(done.begin(), done.end(), 1);
    if (n > 0 && !a.out.empty()) write_table();
    throw Interrupted(ex.signal, std::string(ex.what()) + "; " + std::to_string(n) + " of " + std::to_string(Is.size()) +
                                     " point(s) had finished" + (n > 0 && !a.out.empty() ? " and are in " + a.out : ""));
  }
  std::vector<ShearPoint> pts;
  for (std::size_t i = 0; i < Is.size(); ++i)
    pts.push_back({Is[i], num(res[i], "mu"), num(res[i], "mu_err"), num(res[i], "phi"), num(res[i], "phi_err")});
  const json fits = to_json(fit_sweep(pts));
  if (!a.out.empty()) write_table();
  const json out{{"runs", res}, {"fits", fits}};
  if (a.json_out) std::cout << json_text(out);
  else {
    std::printf("%10s %10s %10s %10s %10s %8s\n", "I", "mu*", "err", "Phi", "err", "z");
    for (std::size_t i = 0; i < Is.size(); ++i)
      std::printf("%10.3g %10.4f %10.4f %10.5f %10.5f %8.3f\n", Is[i], num(res[i], "mu"), num(res[i], "mu_err"),
                  num(res[i], "phi"), num(res[i], "phi_err"), num(res[i], "z"));
    std::cout << "fits (I <= 0.01): " << fits.dump() << "\n";
  }
  int failed = 0;
  for (std::size_t i = 0; i < Is.size(); ++i)
    if (!res[i]["control_ok"].get<bool>()) {
      ++failed;
      std::fprintf(stderr, "granular: %s: I = %g: the sigma_22 control failed (<sigma_22>/P = %.5f)\n",
                   a.allow_control_failure ? "warning" : "error", Is[i], num(res[i], "sigma22_mean"));
    }
  return failed && !a.allow_control_failure ? 3 : 0;
}
}  // namespace

Subcommand sweep_command() {
  return {"sweep", "procedure D over a list of I (parallel runs) with the fits of Eqs. 6 and 11 (mu*(I), Phi(I))",
          [](CLI::App& app) -> Action {
            auto a = std::make_shared<SweepArgs>();
            app.add_option("--from", a->from, "procedure-O configuration (ours, or a LAMMPS data file)")->required();
            add_material_flags(app, a->material);
            app.add_option("--I", a->list, "inertial numbers: 'a,b,c' or 'log:FROM:TO:COUNT'")->required();
            app.add_option("--strain", a->strain, "total strain of each run: one value, or one per I (comma-separated)")
                ->capture_default_str();
            add_shear_observables(app, a->so);
            add_cell_law_flags(app, a->so, a->cell_law);
            app.add_flag("--allow-control-failure", a->allow_control_failure,
                         "exit 0 even when a run's <sigma_22> misses P by more than --control-tol");
            app.add_option("--series-dir", a->series_dir, "write each run's time series to DIR/D_I<I>.csv");
            app.add_option("--jobs", a->jobs, "parallel runs (0: all cores)")->capture_default_str();
            app.add_flag("--fixed-volume", a->fixed, "hold L2 fixed");
            app.add_option("--out", a->out, "write the table (CSV)");
            app.add_flag("--json", a->json_out, "print JSON");
            check_when_parsed(app, [a, &app] {
              a->so.cell_law = parse_cell_law(a->cell_law);
              refuse_unused_cell_flags(app, a->so, a->fixed);
            });
            return [a] { return run_sweep(*a); };
          }};
}

}  // namespace fl::granular::cli
