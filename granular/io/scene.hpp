#pragma once
// A scene: everything a run needs, from a TOML file (`granular run scene.toml`) or the equivalent
// command-line flags (`granular prepare --N 256 ...`). One registry of keys serves the TOML
// parser, the flags and `--print-scene`, so the three can never disagree. Unknown keys and
// out-of-range values are errors that name the key.
#include <string>
#include <variant>
#include <vector>

namespace fl::granular {

struct Scene {
  std::string procedure = "prepare";
  // [material]
  double kappa = 8.4e3, zeta = 0.98, restitution = -1;  // restitution in (0,1) overrides zeta
  std::string damping_convention = "secant";
  bool clamp = false;
  // [physical] (optional: sets kappa from material constants; a and density give the time unit)
  double young = 0, poisson = 0.3, pressure = 0, diameter = 0, density = 0;
  // [system]
  long N = 256;
  long seed = 1;
  double phi0 = 0.3;
  // [cell]
  double relax_time = 0.1, max_rate = 1e-3;
  std::string cell_law = "inertial";
  double cell_mass = 0.01, cell_damping = 0.05;
  // [integration]
  double dt = 0;  // 0: 1/40 of the contact period at 10 P a^2
  double skin = 0.1;
  long threads = 1;
  // [stop]
  long max_steps = 20000000, check_interval = 100;
  double force_tol = 1e-4, stress_tol = 1e-4, kinetic_tol = 1e-8;
  // [output]
  std::string out, lammps, xyz, summary;
  // [observe]
  std::string series;          // CSV time series file ("" = none: nothing is sampled)
  long series_interval = 1000; // steps
  bool series_contacts = false;  // also z and rattlers in the series (costs a contact analysis)
};

struct SceneKey {
  std::string section, name, help;
  std::variant<double*, long*, std::string*, bool*> ptr;
  double min = -1e300, max = 1e300;  // numeric range (inclusive)
  std::vector<std::string> choices;  // strings: allowed values (empty: any)
};

std::vector<SceneKey> scene_keys(Scene& s);
void load_scene(const std::string& path, Scene& s);  // throws std::invalid_argument naming the key
std::string scene_toml(Scene& s);                      // the full resolved scene
void validate_scene(Scene& s);                         // range checks (also for flags)

}  // namespace fl::granular
