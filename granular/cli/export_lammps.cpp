// granular export-lammps: a configuration as a LAMMPS data file and an input deck with the same
// contact law and time step (granular/io/lammps_deck.hpp), to run the state in LAMMPS side by side.
#include <cmath>
#include <filesystem>
#include <iostream>

#include "common/io.hpp"
#include "common/option_scope.hpp"
#include "granular/io/lammps_deck.hpp"
#include "subcommand.hpp"

namespace fl::granular::cli {

namespace {
struct ExportArgs {
  std::string from, out_dir;
  MaterialFlags material;
  LammpsDeckOptions deck;
  bool no_velocities = false, fixed_volume = false;
  long replicate = 1;
  double lammps_gdot = 0;
};

void refuse_unused_export_options(const CLI::App& app, const ExportArgs& a) {
  const bool shear = a.deck.shear_I > 0;
  refuse_unused_options(app, {
      {{"--steps", "--thermo-every"}, !shear, "the fixed-box deck (with --shear-I the strain sets the steps)"},
      {{"--sample-strain"}, shear, "--shear-I"},
      {{"--relax-time", "--max-rate"}, shear && !a.fixed_volume, "the sheared deck's sigma_yy control (--shear-I without --fixed-volume)"},
  });
}

int run_export(ExportArgs& a) {
  if (a.deck.steps < 0) throw std::invalid_argument("--steps must be >= 0");
  if (!(a.deck.skin > 0) || !(a.deck.skin <= 10)) throw std::invalid_argument("--skin must be in (0, 10]");
  if (a.deck.thermo_every < 1) throw std::invalid_argument("--thermo-every must be >= 1");
  if (!(a.deck.shear_I >= 0) || !(a.deck.shear_I <= 1)) throw std::invalid_argument("--shear-I must be in [0, 1] (0: no shear)");
  if (a.deck.shear_I > 0 && !(a.deck.strain > 0 && a.deck.strain <= 1e6)) throw std::invalid_argument("--strain must be in (0, 1e6] with --shear-I");
  if (a.deck.shear_I == 0 && (a.deck.strain != 0 || a.fixed_volume)) throw std::invalid_argument("--strain and --fixed-volume need --shear-I");
  if (!(a.deck.relax_time > 0)) throw std::invalid_argument("--relax-time must be > 0");
  if (!(a.deck.max_rate > 0)) throw std::invalid_argument("--max-rate must be > 0");
  a.deck.control_sigma22 = !a.fixed_volume;
  // an empty name would put the files at "/state.data": the filesystem root
  if (a.out_dir.empty()) throw std::invalid_argument("--out-dir is empty: name the directory for state.data and in.granular");
  const std::string data = a.out_dir + "/state.data", deck = a.out_dir + "/in.granular";
  check_writable(data, "--out-dir");
  check_distinct_files({{data, "--out-dir's state.data"}, {deck, "--out-dir's in.granular"}}, {{a.from, "--from"}});
  if (a.replicate < 1 || a.replicate > 16) throw std::invalid_argument("--replicate must be in [1, 16]");
  if (!std::isfinite(a.lammps_gdot)) throw std::invalid_argument("--gdot must be a finite number");
  Configuration c = load_configuration(a.from, a.material.contact(), a.lammps_gdot, static_cast<int>(a.replicate));
  a.material.refuse_for(c, a.from, {"--gdot"});
  if (a.no_velocities)
    for (auto& u : c.u) u = {0, 0, 0};
  a.deck.data_file = "state.data";
  const std::string text = lammps_input_deck(c, a.deck);  // checks the material before any file is written
  write_lammps_data(data, c);
  write_file_atomic(deck, text);
  std::cerr << "wrote " << data << " and " << deck << " (run: cd " << a.out_dir << " && lmp -in in.granular)\n";
  return 0;
}
}  // namespace

Subcommand export_lammps_command() {
  return {"export-lammps", "a configuration as a LAMMPS data file + input deck with the same contact law and dt",
          [](CLI::App& app) -> Action {
            auto a = std::make_shared<ExportArgs>();
            app.add_option("--from", a->from, "configuration (ours, or a LAMMPS data file)")->required();
            app.add_option("--out-dir", a->out_dir, "directory for state.data and in.granular")->required();
            add_material_flags(app, a->material);
            app.add_option("--dt", a->deck.dt, "time step of the deck (0: the material's default)")->capture_default_str();
            app.add_option("--skin", a->deck.skin, "neighbor skin [a]")->capture_default_str();
            app.add_option("--steps", a->deck.steps, "steps of fix nve (0: run 0, the state's forces and pressure)")->capture_default_str();
            app.add_option("--thermo-every", a->deck.thermo_every, "steps between thermo lines")->capture_default_str();
            // a sheared LAMMPS state's velocities carry the streaming profile: without --gdot the sheared deck's
            // ramp would be added on top of it
            app.add_option("--gdot", a->lammps_gdot, "LAMMPS files: shear rate of the streaming velocity in the file (removed on reading)")
                ->capture_default_str();
            app.add_flag("--no-velocities", a->no_velocities, "write the grains at rest (a state to compare forces and stress on)");
            app.add_option("--replicate", a->replicate,
                           "tile the configuration R x R x R times: a start for N beyond one machine's procedure O (the "
                           "tiled pack is in equilibrium at the same stress; under shear its copies decorrelate)")
                ->capture_default_str();
            app.add_option("--shear-I", a->deck.shear_I,
                           "procedure D in LAMMPS: shear at this inertial number (Lees-Edwards, sigma_yy held at P; 0: fixed box)")
                ->capture_default_str();
            app.add_option("--strain", a->deck.strain, "with --shear-I: the total strain");
            app.add_option("--sample-strain", a->deck.sample_strain, "with --shear-I: strain between samples of series.dat")
                ->capture_default_str();
            app.add_option("--relax-time", a->deck.relax_time, "with --shear-I: tau_c of the sigma_yy rate law")->capture_default_str();
            app.add_option("--max-rate", a->deck.max_rate, "with --shear-I: cap of |d ln L2/dt| (at least I)")->capture_default_str();
            app.add_flag("--fixed-volume", a->fixed_volume, "with --shear-I: keep L2 fixed (no sigma_yy control)");
            check_when_parsed(app, [a, &app] { refuse_unused_export_options(app, *a); });
            return [a] { return run_export(*a); };
          }};
}

}  // namespace fl::granular::cli
