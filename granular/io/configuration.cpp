#include "granular/io/configuration.hpp"

#include <cerrno>
#include <cmath>
#include <limits>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "common/io.hpp"

namespace fl::granular {

namespace {
std::string hex(double x) { return hex_float(x); }
double parse_num(const std::string& tok, const std::string& path, int line) {
  char* end = nullptr;
  const double v = std::strtod(tok.c_str(), &end);
  if (end == tok.c_str() || *end != '\0')
    throw std::runtime_error(path + ":" + std::to_string(line) + ": not a number: '" + tok + "'");
  if (!std::isfinite(v)) throw std::runtime_error(path + ":" + std::to_string(line) + ": non-finite value '" + tok + "'");
  return v;
}

// A whole number (counts, ids, steps, seeds) in [lo, hi]: digits only, no float cast (a count of
// 1e300 is an error naming the line, not undefined behaviour).
long long parse_whole(const std::string& tok, const std::string& path, int line, long long lo, long long hi) {
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(tok.c_str(), &end, 10);
  if (end == tok.c_str() || *end != '\0' || errno == ERANGE || v < lo || v > hi)
    throw std::runtime_error(path + ":" + std::to_string(line) + ": expected a whole number in [" + std::to_string(lo) + ", " +
                             std::to_string(hi) + "], got '" + tok + "'");
  return v;
}
// The format's version from the first line, "# frictionless granular configuration vK": 1 (no ids: the
// grains are in id order) or 2 (an id per grain, optional per-contact memory); any other refused.
constexpr int kConfigurationVersion = 2;
int configuration_version(const std::string& text, const std::string& path) {
  const std::string tag = "# frictionless granular configuration v";
  if (text.rfind(tag, 0) != 0) throw std::runtime_error(path + ": not a frictionless configuration file (bad first line)");
  const char* p = text.c_str() + tag.size();
  char* end = nullptr;
  const long v = std::strtol(p, &end, 10);
  if (end == p) throw std::runtime_error(path + ": not a frictionless configuration file (no version on the first line)");
  if (v < 1 || v > kConfigurationVersion)
    throw std::runtime_error(path + ": configuration format v" + std::to_string(v) + "; this build reads v1 to v" +
                             std::to_string(kConfigurationVersion) + (v > kConfigurationVersion ? " (written by a later version)" : ""));
  return static_cast<int>(v);
}
constexpr long long kMaxGrains = 100000000;  // 1e8: ~80 GB of state; a header above is a corrupt file
constexpr long long kMaxLong = std::numeric_limits<long>::max();
}  // namespace

Configuration snapshot(const Engine& e, unsigned long long seed) {
  Configuration c;
  static_cast<State&>(c) = e.state();
  c.memory = nonzero_pairs(c.memory);  // a zero pair is a new one: a restart needs only the others
  c.contact = e.contact();
  c.seed = seed;
  return c;
}

void impose_solid_fraction(Configuration& c, double phi) {
  if (!(phi > 0) || !(phi < 0.75))
    throw std::invalid_argument("solid fraction " + std::to_string(phi) + " outside (0, 0.75): not a pack of spheres");
  c.cell.L2 = double(c.s.size()) * M_PI / 6.0 / phi / (c.cell.L1 * c.cell.L3);
  c.has_dynamics = false;  // the forces of the old cell do not hold in the new one
}

std::unique_ptr<Engine> continue_engine(const Configuration& c, double dt, int threads, const Backend& backend) {
  check_material(c.contact);
  // a configuration must be a pack of unit spheres: not a dilute gas, not squeezed, no grain
  // inside another (the force law is meant for overlaps of a few 1e-3 a)
  const double phi = double(c.s.size()) * M_PI / 6.0 / (c.cell.L1 * c.cell.L2 * c.cell.L3);
  if (!(phi >= 1e-3) || !(phi <= 0.75)) {
    char b[200];
    std::snprintf(b, sizeof b, "solid fraction %.3g of %zu unit grains in a %.4g x %.4g x %.4g cell: %s", phi, c.s.size(),
                  c.cell.L1, c.cell.L2, c.cell.L3,
                  phi > 0.75 ? "beyond any packing of spheres (a squeezed cell?)" : "below 1e-3, not a pack (a box too large?)");
    throw std::invalid_argument(b);
  }
  EngineOptions eo;
  eo.dt = resolve_dt(dt, c.contact);
  eo.threads = threads;
  eo.backend = backend;
  auto e = std::make_unique<Engine>(Model{c.contact, eo}, c);
  for (const auto& k : e->contacts())
    if (k.overlap > 0.5) {
      char b[200];
      std::snprintf(b, sizeof b, "grains %d and %d overlap by %.3g a (coincident or nested grains: not a pack)", k.i, k.j,
                    k.overlap);
      throw std::invalid_argument(b);
    }
  return e;
}

Configuration load_configuration(const std::string& path, const HertzContact& lammps_material, double lammps_gdot,
                                 int replicate) {
  Configuration c = read_any(path);
  if (!c.has_material) {
    c.contact = lammps_material;
    // LAMMPS velocities are lab velocities: peculiar = v - G x with G the shear rate
    for (std::size_t i = 0; i < c.s.size(); ++i) c.u[i].x -= lammps_gdot * c.cell.to_real(c.s[i]).y;
  }
  if (replicate > 1) {
    std::vector<Vec3> s2, u2;
    const int R = replicate;
    for (int a = 0; a < R; ++a)
      for (int b = 0; b < R; ++b)
        for (int d = 0; d < R; ++d)
          for (std::size_t i = 0; i < c.s.size(); ++i) {
            s2.push_back({(c.s[i].x + a) / R, (c.s[i].y + b) / R, (c.s[i].z + d) / R});
            u2.push_back(c.u[i]);
          }
    c.s = s2;
    c.u = u2;
    c.id.clear();  // copy r of grain i: id r N + i (by order)
    c.memory = ContactMemory{c.memory.width, {}, {}, {}};
    c.cell.L1 *= R; c.cell.L2 *= R; c.cell.L3 *= R; c.cell.tilt *= R;
    c.f.clear(); c.a.clear();
    c.has_dynamics = false;
  }
  return c;
}

void write_configuration(const std::string& path, const Configuration& c) {
  std::ostringstream o;
  o << "# frictionless granular configuration v2 (numbers are C99 hex floats: exact restart)\n";
  o << "N " << c.s.size() << "\n";
  o << "kappa " << hex(c.contact.kappa) << "\nzeta " << hex(c.contact.zeta) << "\n";
  o << "damping_convention " << to_string(c.contact.convention) << "\nclamp " << (c.contact.clamp ? 1 : 0) << "\n";
  o << "seed " << c.seed << "\n";
  o << "cell " << hex(c.cell.L1) << " " << hex(c.cell.L2) << " " << hex(c.cell.L3) << " " << hex(c.cell.tilt) << " "
    << c.cell.flips << "\n";
  o << "time " << hex(c.time) << "\nsteps " << c.steps << "\n";
  o << "strain_rates " << hex(c.erate[0]) << " " << hex(c.erate[1]) << " " << hex(c.erate[2]) << " " << hex(c.gdot) << "\n";
  o << "stress";
  for (int i = 0; i < 3; ++i) for (int j = 0; j < 3; ++j) o << " " << hex(c.stress(i, j));
  o << "\n";
  const CellControl& k = c.control;
  o << "control " << k.stress_axis[0] << k.stress_axis[1] << k.stress_axis[2] << k.stress_shear;
  for (int a = 0; a < 3; ++a) o << " " << hex(k.target_axis[a]) << " " << hex(k.rate_axis[a]);
  o << " " << hex(k.shear_rate) << " " << hex(k.tau) << " " << hex(k.relax_time) << " " << hex(k.max_rate) << "\n";
  o << "cell_law " << to_string(k.law) << " " << hex(k.mass) << " " << hex(k.damping) << "\n";
  o << "shear_law " << to_string(k.shear_law) << " " << hex(k.creep_rate) << " " << hex(k.creep_stress) << "\n";
  o << "cell_accelerations";
  for (double x : c.cell_acc) o << " " << hex(x);
  o << "\n";
  if (!c.id.empty()) check_ids(c.id, c.s.size());
  o << "grains  # id, s1 s2 s3 (scaled positions) u1 u2 u3 (peculiar velocities) f1 f2 f3 (forces) a1 a2 a3 (accelerations), last step\n";
  for (std::size_t i = 0; i < c.s.size(); ++i) {
    const Vec3 f = i < c.f.size() ? c.f[i] : Vec3{0, 0, 0};
    const Vec3 a = i < c.a.size() ? c.a[i] : f;
    o << (c.id.empty() ? GrainId(i) : c.id[i]) << " " << hex(c.s[i].x) << " " << hex(c.s[i].y) << " " << hex(c.s[i].z) << " "
      << hex(c.u[i].x) << " " << hex(c.u[i].y) << " " << hex(c.u[i].z) << " " << hex(f.x) << " " << hex(f.y) << " " << hex(f.z) << " " << hex(a.x) << " "
      << hex(a.y) << " " << hex(a.z) << "\n";
  }
  if (c.memory.width > 0) {
    o << "contacts " << c.memory.width << " " << c.memory.pairs() << "  # per pair: id_lo id_hi, then its values (from lo to hi)\n";
    for (std::size_t p = 0; p < c.memory.pairs(); ++p) {
      o << c.memory.lo[p] << " " << c.memory.hi[p];
      for (int q = 0; q < c.memory.width; ++q) o << " " << hex(c.memory.at(p)[q]);
      o << "\n";
    }
  }
  o << "end\n";
  write_file_atomic(path, o.str());
}

Configuration read_configuration(const std::string& path) {
  std::ifstream fin(path);
  if (!fin) throw std::runtime_error("cannot read configuration '" + path + "'");
  std::stringstream all;
  all << fin.rdbuf();
  std::string text = all.str();
  std::erase(text, '\r');  // a file that went through Windows (CRLF) reads the same
  const int version = configuration_version(text, path);
  if (text.size() < 4 || text.compare(text.size() - 4, 4, "end\n") != 0)
    throw std::runtime_error(path + ": truncated (the file does not end with the 'end' line)");
  std::istringstream f(text);
  Configuration c;
  std::string line;
  int ln = 0;
  long N = -1;
  bool in_grains = false, in_contacts = false, ended = false;
  long long contacts_declared = -1;
  std::map<std::string, bool> seen;
  auto toks = [](const std::string& l) {
    std::istringstream is(l);
    std::vector<std::string> t;
    std::string w;
    while (is >> w) { if (w[0] == '#') break; t.push_back(w); }
    return t;
  };
  while (std::getline(f, line)) {
    ++ln;
    if (ln == 1) continue;  // the version line, read above
    auto t = toks(line);
    if (t.empty()) continue;
    if (in_contacts) {
      if (t[0] == "end") { ended = true; break; }
      if (t.size() != std::size_t(2 + c.memory.width))
        throw std::runtime_error(path + ":" + std::to_string(ln) + ": a contact line needs id_lo id_hi and " +
                                 std::to_string(c.memory.width) + " values");
      const GrainId lo = parse_whole(t[0], path, ln, 0, kMaxLong), hi = parse_whole(t[1], path, ln, 0, kMaxLong);
      if (!(lo < hi)) throw std::runtime_error(path + ":" + std::to_string(ln) + ": a contact's ids must be lo < hi");
      c.memory.lo.push_back(lo);
      c.memory.hi.push_back(hi);
      for (int q = 0; q < c.memory.width; ++q) c.memory.values.push_back(parse_num(t[2 + q], path, ln));
      continue;
    }
    if (in_grains && t[0] == "contacts") {  // v2: the per-contact memory follows the grains
      if (t.size() != 3) throw std::runtime_error(path + ":" + std::to_string(ln) + ": 'contacts' expects a width and a count");
      c.memory.width = static_cast<int>(parse_whole(t[1], path, ln, 1, 64));
      contacts_declared = parse_whole(t[2], path, ln, 0, kMaxLong);
      in_grains = false;
      in_contacts = true;
      continue;
    }
    if (in_grains) {
      if (t[0] == "end") { ended = true; break; }
      const std::size_t cols = version == 1 ? 12 : 13, o = cols - 12;  // v2: the grain's id first
      if (t.size() != cols)
        throw std::runtime_error(path + ":" + std::to_string(ln) + ": expected " + std::to_string(cols) +
                                 (version == 1 ? " numbers per grain" : " numbers per grain (id, then 12)"));
      if (version >= 2) c.id.push_back(parse_whole(t[0], path, ln, 0, kMaxLong));
      c.s.push_back({parse_num(t[o], path, ln), parse_num(t[o + 1], path, ln), parse_num(t[o + 2], path, ln)});
      c.u.push_back({parse_num(t[o + 3], path, ln), parse_num(t[o + 4], path, ln), parse_num(t[o + 5], path, ln)});
      c.f.push_back({parse_num(t[o + 6], path, ln), parse_num(t[o + 7], path, ln), parse_num(t[o + 8], path, ln)});
      c.a.push_back({parse_num(t[o + 9], path, ln), parse_num(t[o + 10], path, ln), parse_num(t[o + 11], path, ln)});
      continue;
    }
    const std::string& k = t[0];
    auto need = [&](std::size_t n) {
      if (t.size() != n + 1) throw std::runtime_error(path + ":" + std::to_string(ln) + ": '" + k + "' expects " + std::to_string(n) + " values");
    };
    seen[k] = true;
    if (k == "N") { need(1); N = parse_whole(t[1], path, ln, 0, kMaxGrains); }
    else if (k == "kappa") { need(1); c.contact.kappa = parse_num(t[1], path, ln); }
    else if (k == "zeta") { need(1); c.contact.zeta = parse_num(t[1], path, ln); }
    else if (k == "damping_convention") { need(1); c.contact.convention = parse_convention(t[1]); }
    else if (k == "clamp") { need(1); c.contact.clamp = t[1] == "1"; }
    else if (k == "seed") { need(1); c.seed = static_cast<unsigned long long>(parse_whole(t[1], path, ln, 0, std::numeric_limits<long long>::max())); }
    else if (k == "cell") {
      need(5);
      c.cell.L1 = parse_num(t[1], path, ln); c.cell.L2 = parse_num(t[2], path, ln); c.cell.L3 = parse_num(t[3], path, ln);
      c.cell.tilt = parse_num(t[4], path, ln); c.cell.flips = parse_whole(t[5], path, ln, -kMaxLong, kMaxLong);
    } else if (k == "time") { need(1); c.time = parse_num(t[1], path, ln); }
    else if (k == "steps") { need(1); c.steps = parse_whole(t[1], path, ln, 0, kMaxLong); }
    else if (k == "strain_rates") {
      need(4);
      for (int a = 0; a < 3; ++a) c.erate[a] = parse_num(t[1 + a], path, ln);
      c.gdot = parse_num(t[4], path, ln);
    } else if (k == "stress") {
      need(9);
      for (int i = 0; i < 9; ++i) c.stress(i / 3, i % 3) = parse_num(t[1 + i], path, ln);
    } else if (k == "control") {
      need(11);
      if (t[1].size() != 4) throw std::runtime_error(path + ":" + std::to_string(ln) + ": bad control flags");
      for (int a = 0; a < 3; ++a) c.control.stress_axis[a] = t[1][a] == '1';
      c.control.stress_shear = t[1][3] == '1';
      for (int a = 0; a < 3; ++a) {
        c.control.target_axis[a] = parse_num(t[2 + 2 * a], path, ln);
        c.control.rate_axis[a] = parse_num(t[3 + 2 * a], path, ln);
      }
      c.control.shear_rate = parse_num(t[8], path, ln);
      c.control.tau = parse_num(t[9], path, ln);
      c.control.relax_time = parse_num(t[10], path, ln);
      c.control.max_rate = parse_num(t[11], path, ln);
    } else if (k == "cell_law") {
      need(3);
      c.control.law = parse_cell_law(t[1]);
      c.control.mass = parse_num(t[2], path, ln);
      c.control.damping = parse_num(t[3], path, ln);
    } else if (k == "shear_law") {
      need(3);
      c.control.shear_law = parse_shear_law(t[1]);
      c.control.creep_rate = parse_num(t[2], path, ln);
      c.control.creep_stress = parse_num(t[3], path, ln);
    } else if (k == "cell_accelerations") {
      need(4);
      for (int a = 0; a < 4; ++a) c.cell_acc[a] = parse_num(t[1 + a], path, ln);
    } else if (k == "grains") { in_grains = true; }
    else throw std::runtime_error(path + ":" + std::to_string(ln) + ": unknown key '" + k + "'");
  }
  if (!ended) throw std::runtime_error(path + ": truncated (no 'end' line)");
  for (const char* k : {"N", "kappa", "zeta", "cell", "grains"})
    if (!seen[k]) throw std::runtime_error(path + ": missing '" + std::string(k) + "'");
  if (N < 2 || static_cast<long>(c.s.size()) != N)
    throw std::runtime_error(path + ": header says N = " + std::to_string(N) + " but " + std::to_string(c.s.size()) + " grains follow");
  if (!(c.cell.L1 > 0 && c.cell.L2 > 0 && c.cell.L3 > 0)) throw std::runtime_error(path + ": non-positive cell length");
  if (in_contacts && static_cast<long long>(c.memory.pairs()) != contacts_declared)
    throw std::runtime_error(path + ": 'contacts' says " + std::to_string(contacts_declared) + " pairs but " +
                             std::to_string(c.memory.pairs()) + " follow");
  if (!c.id.empty()) {
    try {
      check_ids(c.id, c.s.size());
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(path + ": " + e.what());
    }
  }
  c.has_material = true;
  c.has_dynamics = seen["strain_rates"];
  if (!c.has_dynamics) { c.f.clear(); c.a.clear(); }
  return c;
}

namespace {
// LAMMPS counts atoms from 1: the atom id is the grain id + 1 (and is read back as id - 1)
GrainId lammps_id(const Configuration& c, std::size_t i) { return (c.id.empty() ? GrainId(i) : c.id[i]) + 1; }
}  // namespace

void write_lammps_data(const std::string& path, const Configuration& c) {
  std::ostringstream o;
  o.precision(17);
  o << "LAMMPS data file written by frictionless granular (atom_style sphere; reduced units a = m = P = 1)\n\n";
  o << c.s.size() << " atoms\n1 atom types\n\n";
  o << "0 " << c.cell.L1 << " xlo xhi\n0 " << c.cell.L2 << " ylo yhi\n0 " << c.cell.L3 << " zlo zhi\n";
  o << c.cell.tilt << " 0 0 xy xz yz\n\nAtoms # sphere\n\n";
  const double density = 6.0 / M_PI;  // mass 1 for diameter 1
  for (std::size_t i = 0; i < c.s.size(); ++i) {
    const Vec3 s{wrap01(c.s[i].x), wrap01(c.s[i].y), wrap01(c.s[i].z)};
    const Vec3 r = c.cell.to_real(s);
    o << lammps_id(c, i) << " 1 1 " << density << " " << r.x << " " << r.y << " " << r.z << " 0 0 0\n";
  }
  o << "\nVelocities\n\n";
  for (std::size_t i = 0; i < c.s.size(); ++i) {
    // full (lab) velocity = peculiar + affine G x
    const Vec3 s{wrap01(c.s[i].x), wrap01(c.s[i].y), wrap01(c.s[i].z)};
    const Vec3 r = c.cell.to_real(s);
    const Vec3 v{c.u[i].x + c.erate[0] * r.x + c.gdot * r.y, c.u[i].y + c.erate[1] * r.y, c.u[i].z + c.erate[2] * r.z};
    o << lammps_id(c, i) << " " << v.x << " " << v.y << " " << v.z << " 0 0 0\n";
  }
  write_file_atomic(path, o.str());
}

Configuration read_lammps_data(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read LAMMPS data file '" + path + "'");
  Configuration c;
  c.has_material = false;
  std::string line;
  long natoms = -1;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0}, xy = 0;
  int have_box = 0;
  std::getline(f, line);  // title
  std::string section;
  std::map<long, Vec3> pos, vel;
  int ln = 1;
  while (std::getline(f, line)) {
    ++ln;
    auto hashp = line.find('#');
    std::string body = line.substr(0, hashp);
    std::istringstream is(body);
    std::vector<std::string> t;
    for (std::string w; is >> w;) t.push_back(w);
    if (t.empty()) continue;
    if (t[0] == "Atoms") { section = "atoms"; if (line.find("sphere") == std::string::npos && hashp != std::string::npos) throw std::runtime_error(path + ": only atom_style sphere is supported"); continue; }
    if (t[0] == "Velocities") { section = "velocities"; continue; }
    if (std::isalpha(static_cast<unsigned char>(t[0][0]))) { section = "other"; continue; }
    if (section.empty()) {
      if (t.size() >= 2 && t[1] == "atoms") natoms = parse_whole(t[0], path, ln, 0, kMaxGrains);
      else if (t.size() >= 4 && t[2] == "xlo") { lo[0] = parse_num(t[0], path, ln); hi[0] = parse_num(t[1], path, ln); ++have_box; }
      else if (t.size() >= 4 && t[2] == "ylo") { lo[1] = parse_num(t[0], path, ln); hi[1] = parse_num(t[1], path, ln); ++have_box; }
      else if (t.size() >= 4 && t[2] == "zlo") { lo[2] = parse_num(t[0], path, ln); hi[2] = parse_num(t[1], path, ln); ++have_box; }
      else if (t.size() >= 6 && t[3] == "xy") {
        xy = parse_num(t[0], path, ln);
        if (parse_num(t[1], path, ln) != 0 || parse_num(t[2], path, ln) != 0)
          throw std::runtime_error(path + ": xz and yz tilts are not supported (only xy, the Lees-Edwards shear)");
      }
      continue;
    }
    if (section == "atoms") {
      if (t.size() < 7) throw std::runtime_error(path + ":" + std::to_string(ln) + ": atom line needs id type diameter density x y z");
      const long id = parse_whole(t[0], path, ln, 1, kMaxLong);
      if (pos.count(id)) throw std::runtime_error(path + ":" + std::to_string(ln) + ": atom id " + t[0] + " appears twice");
      const double d = parse_num(t[2], path, ln), rho = parse_num(t[3], path, ln);
      if (std::abs(d - 1.0) > 1e-9) throw std::runtime_error(path + ": grain diameters must be 1 (reduced units), got " + t[2]);
      if (std::abs(rho * M_PI / 6.0 - 1.0) > 1e-9) throw std::runtime_error(path + ": grain masses must be 1 (density 6/pi)");
      pos[id] = {parse_num(t[4], path, ln), parse_num(t[5], path, ln), parse_num(t[6], path, ln)};
    } else if (section == "velocities") {
      if (t.size() < 4) throw std::runtime_error(path + ":" + std::to_string(ln) + ": velocity line needs id vx vy vz");
      vel[parse_whole(t[0], path, ln, 1, kMaxLong)] = {parse_num(t[1], path, ln), parse_num(t[2], path, ln), parse_num(t[3], path, ln)};
    }
  }
  if (have_box != 3)
    throw std::runtime_error(path + ": neither a frictionless configuration (its first line would be '# frictionless granular "
                             "configuration v1') nor a LAMMPS data file (box bounds missing)");
  if (natoms < 2 || static_cast<long>(pos.size()) != natoms)
    throw std::runtime_error(path + ": header says " + std::to_string(natoms) + " atoms, found " + std::to_string(pos.size()) +
                             " distinct atom ids");
  for (int a = 0; a < 3; ++a)
    if (!(hi[a] > lo[a]) || !std::isfinite(hi[a] - lo[a]))
      throw std::runtime_error(path + ": box bounds " + std::string(1, "xyz"[a]) + "hi must exceed " + std::string(1, "xyz"[a]) +
                               "lo (got " + std::to_string(lo[a]) + " " + std::to_string(hi[a]) + ")");
  c.cell.L1 = hi[0] - lo[0];
  c.cell.L2 = hi[1] - lo[1];
  c.cell.L3 = hi[2] - lo[2];
  // LAMMPS keeps |xy| <= L1/2 (it flips the box); accept any finite tilt up to 1e6 L1, brought into
  // [-L1/2, L1/2] with the flips counted (one division, not a loop)
  if (!std::isfinite(xy) || std::abs(xy) > 1e6 * c.cell.L1) {
    char b[160];
    std::snprintf(b, sizeof b, ": tilt xy = %.4g is not a sheared box of width %.4g (|xy| <= 1e6 L1)", xy, c.cell.L1);
    throw std::runtime_error(path + b);
  }
  const double nflip = std::round(xy / c.cell.L1);
  c.cell.tilt = xy - nflip * c.cell.L1;
  c.cell.flips = static_cast<long>(nflip);
  for (auto& [id, p] : pos) {
    c.id.push_back(id - 1);  // the grain keeps its atom's identity (written back as the same atom id)
    const Vec3 r{p.x - lo[0], p.y - lo[1], p.z - lo[2]};
    Vec3 s = c.cell.to_scaled(r);
    c.s.push_back({wrap01(s.x), wrap01(s.y), wrap01(s.z)});
    auto it = vel.find(id);
    c.u.push_back(it == vel.end() ? Vec3{0, 0, 0} : it->second);  // lab velocities; made peculiar by the caller
  }
  return c;
}

Configuration read_any(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read '" + path + "'");
  std::string first;
  std::getline(f, first);
  if (first.rfind("# frictionless granular configuration", 0) == 0) return read_configuration(path);
  return read_lammps_data(path);
}

void append_xyz_frame(const std::string& path, const Engine& e, bool truncate) {
  std::ostringstream o;
  o.precision(10);
  const auto& c = e.cell();
  o << e.size() << "\n";
  o << "Lattice=\"" << c.L1 << " 0 0 " << c.tilt << " " << c.L2 << " 0 0 0 " << c.L3
    << "\" Properties=id:I:1:species:S:1:pos:R:3:radius:R:1:velo:R:3 Time=" << e.time() << " pbc=\"T T T\"\n";
  for (std::size_t i = 0; i < e.size(); ++i) {
    const Vec3& s0 = e.scaled()[i];
    const Vec3 r = c.to_real({wrap01(s0.x), wrap01(s0.y), wrap01(s0.z)});
    const Vec3& u = e.velocities()[i];
    o << e.ids()[i] + 1 << " B " << r.x << " " << r.y << " " << r.z << " 0.5 " << u.x << " " << u.y << " " << u.z << "\n";
  }
  if (truncate) return write_file_atomic(path, o.str());  // a new trajectory: the output layer's atomic write
  std::ofstream f(path, std::ios::app);
  if (!f) throw std::runtime_error("cannot write '" + path + "': " + std::strerror(errno));
  f << o.str();
  f.flush();
  if (!f) throw std::runtime_error("error writing '" + path + "' (appending a frame)");
}

}  // namespace fl::granular
