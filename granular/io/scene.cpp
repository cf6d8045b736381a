#include "granular/io/scene.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <toml.hpp>

#include "common/io.hpp"

namespace fl::granular {

std::vector<SceneKey> scene_keys(Scene& s) {
  const double inf = 1e300;
  return {
      {"", "procedure", "what to run", &s.procedure, -inf, inf, {"prepare"}},
      {"material", "kappa", "stiffness number (E~/P)^(2/3)", &s.kappa, 1.0, 1e12},
      {"material", "zeta", "viscous damping coefficient (Eq. 2)", &s.zeta, 0.0, 1e3},
      {"material", "restitution", "normal restitution e_N in (0,1); sets zeta (-1: use zeta)", &s.restitution, -1.0, 0.999999},
      {"material", "damping_convention", "K in Eq. 2: tangent dF/dh, or secant F/h (reproduces the paper's e_N)",
       &s.damping_convention, -inf, inf, {"tangent", "secant"}},
      {"material", "clamp", "clamp the total normal force at >= 0", &s.clamp},
      {"physical", "young", "Young modulus E [Pa]; with pressure, sets kappa = (E/(1-nu^2)/P)^(2/3) (0: use kappa)", &s.young, 0.0, 1e15},
      {"physical", "poisson", "Poisson ratio nu", &s.poisson, 0.0, 0.5},
      {"physical", "pressure", "confining pressure P [Pa]", &s.pressure, 0.0, 1e15},
      {"physical", "diameter", "grain diameter a [m] (for the time unit only)", &s.diameter, 0.0, 1e3},
      {"physical", "density", "grain material density [kg/m^3] (for the time unit only)", &s.density, 0.0, 1e6},
      {"system", "N", "number of grains", &s.N, 2, 1e8},
      {"system", "seed", "random seed of the initial gas", &s.seed, 0, 9.2e18},
      {"system", "phi0", "solid fraction of the initial random gas", &s.phi0, 1e-3, 0.35},
      {"cell", "relax_time", "cell control relaxation time tau_c [sqrt(m/(aP))]", &s.relax_time, 1e-6, 1e6},
      {"cell", "max_rate", "largest cell strain rate [sqrt(aP/m)]", &s.max_rate, 1e-9, 1.0},
      {"cell", "cell_law", "cell law: first-order (tau_c) | inertial (mass c_W, damping zeta_c)", &s.cell_law, 0, 0, {"first-order", "inertial"}},
      {"cell", "cell_mass", "inertial law: c_W in W = c_W N m L^2", &s.cell_mass, 1e-6, 1e6},
      {"cell", "cell_damping", "inertial law: fraction of the critical damping of the breathing mode", &s.cell_damping, 0.0, 100.0},
      {"integration", "dt", "time step [sqrt(m/(aP))]; 0: contact period at 10 P a^2 / 40", &s.dt, 0.0, 1.0},
      {"integration", "skin", "Verlet-list skin [a]", &s.skin, 0.01, 2.0},
      {"integration", "threads", "OpenMP threads", &s.threads, 1, 256},
      {"stop", "max_steps", "give up after this many steps", &s.max_steps, 1, 1e15},
      {"stop", "check_interval", "steps between equilibrium checks", &s.check_interval, 1, 1e9},
      {"stop", "force_tol", "equilibrium: largest net force on a grain [P a^2]", &s.force_tol, 0.0, inf},
      {"stop", "stress_tol", "equilibrium: relative error of each sigma_aa", &s.stress_tol, 0.0, inf},
      {"stop", "kinetic_tol", "equilibrium: kinetic energy per grain [P a^3]", &s.kinetic_tol, 0.0, inf},
      {"output", "out", "configuration file to write (our exact format)", &s.out},
      {"output", "lammps", "also write a LAMMPS data file", &s.lammps},
      {"output", "xyz", "also write an extended-XYZ frame (OVITO)", &s.xyz},
      {"output", "summary", "also write the JSON summary to this file", &s.summary},
      {"observe", "series", "CSV time series of the run (empty: none)", &s.series},
      {"observe", "series_interval", "steps between time-series samples", &s.series_interval, 1, 1e12},
      {"observe", "series_contacts", "include z and rattler fraction in the series", &s.series_contacts},
  };
}

void validate_scene(Scene& s) {
  for (auto& k : scene_keys(s)) {
    const std::string name = (k.section.empty() ? "" : k.section + ".") + k.name;
    std::visit([&](auto* p) {
      using T = std::remove_pointer_t<decltype(p)>;
      if constexpr (std::is_same_v<T, double> || std::is_same_v<T, long>) {
        const double v = static_cast<double>(*p);
        if (!std::isfinite(v) || v < k.min || v > k.max) {
          std::ostringstream m;
          m << "scene key '" << name << "' = " << *p << " is out of range [" << k.min << ", " << k.max << "]";
          throw std::invalid_argument(m.str());
        }
      } else if constexpr (std::is_same_v<T, std::string>) {
        if (!k.choices.empty()) {
          bool ok = false;
          for (auto& c : k.choices) ok |= (c == *p);
          if (!ok) throw std::invalid_argument("scene key '" + name + "' = '" + *p + "' is not one of the allowed values");
        }
      }
    }, k.ptr);
  }
  if (s.young > 0) {
    if (!(s.pressure > 0)) throw std::invalid_argument("scene key 'physical.young' needs 'physical.pressure' > 0");
    s.kappa = std::pow(s.young / (1 - s.poisson * s.poisson) / s.pressure, 2.0 / 3.0);
  }
  if (s.restitution != -1 && !(s.restitution > 0 && s.restitution < 1))
    throw std::invalid_argument("scene key 'material.restitution' must be in (0, 1) (or -1 to use zeta)");
}

void load_scene(const std::string& path, Scene& s) {
  toml::value root;
  try {
    std::istringstream in(read_toml_text(path));
    root = toml::parse(in, path);
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("cannot parse scene: ") + short_message(e.what()));
  }
  auto keys = scene_keys(s);
  auto find_key = [&](const std::string& sec, const std::string& name) -> SceneKey* {
    for (auto& k : keys) if (k.section == sec && k.name == name) return &k;
    return nullptr;
  };
  auto assign = [&](SceneKey& k, const toml::value& v, const std::string& full) {
    std::visit([&](auto* p) {
      using T = std::remove_pointer_t<decltype(p)>;
      try {
        if constexpr (std::is_same_v<T, double>) *p = v.is_integer() ? double(v.as_integer()) : v.as_floating();
        else if constexpr (std::is_same_v<T, long>) *p = static_cast<long>(v.as_integer());
        else if constexpr (std::is_same_v<T, bool>) *p = v.as_boolean();
        else *p = v.as_string();
      } catch (const std::exception&) {
        throw std::invalid_argument("scene key '" + full + "' has the wrong type");
      }
    }, k.ptr);
  };
  for (const auto& [name, v] : root.as_table()) {
    if (v.is_table()) {
      for (const auto& [sub, vv] : v.as_table()) {
        SceneKey* k = find_key(name, sub);
        if (!k) throw std::invalid_argument("unknown scene key '" + name + "." + sub + "'");
        assign(*k, vv, name + "." + sub);
      }
    } else {
      SceneKey* k = find_key("", name);
      if (!k) throw std::invalid_argument("unknown scene key '" + name + "'");
      assign(*k, v, name);
    }
  }
  validate_scene(s);
}

std::string scene_toml(Scene& s) {
  std::ostringstream o;
  o.precision(12);
  std::string sec = "\x01";
  for (auto& k : scene_keys(s)) {
    if (k.section != sec) {
      sec = k.section;
      if (!sec.empty()) o << "\n[" << sec << "]\n";
    }
    o << k.name << " = ";
    std::visit([&](auto* p) {
      using T = std::remove_pointer_t<decltype(p)>;
      if constexpr (std::is_same_v<T, std::string>) o << '"' << *p << '"';
      else if constexpr (std::is_same_v<T, bool>) o << (*p ? "true" : "false");
      else if constexpr (std::is_same_v<T, double>) {
        std::ostringstream t; t.precision(12); t << *p;
        std::string x = t.str();
        if (x.find_first_of(".eE") == std::string::npos && x.find("inf") == std::string::npos) x += ".0";
        o << x;
      } else o << *p;
    }, k.ptr);
    o << "   # " << k.help << "\n";
  }
  return o.str();
}

}  // namespace fl::granular
