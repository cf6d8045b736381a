#include "granular/workflow/campaign.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include <toml.hpp>

#include "common/io.hpp"

namespace fl::granular {

namespace {
std::string num(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

double as_number(const toml::value& v, const std::string& key) {
  if (v.is_integer()) return double(v.as_integer());
  if (v.is_floating()) return v.as_floating();
  throw std::invalid_argument("campaign key '" + key + "' must be a number");
}

std::vector<double> numbers(const toml::value& v, const std::string& key) {
  if (!v.is_array()) return {as_number(v, key)};
  std::vector<double> out;
  for (const auto& x : v.as_array()) out.push_back(as_number(x, key));
  if (out.empty()) throw std::invalid_argument("campaign key '" + key + "' is an empty list");
  return out;
}
}  // namespace

std::string CampaignRun::pack() const {
  std::string p = "O_N" + std::to_string(N) + "_k" + num(kappa) + "_s" + std::to_string(seed);
  if (zeta != 0.98) p += "_z" + num(zeta);
  return p;
}

std::string CampaignRun::name() const {
  if (procedure == 'O') return pack();
  std::string n = std::string(1, procedure) + pack().substr(1);
  if (procedure == 'D') n += "_I" + num(I);
  if (!tag.empty()) n += "_" + tag;
  return n;
}

Campaign read_campaign(const std::string& path) {
  toml::value root;
  try {
    std::istringstream in(read_toml_text(path));
    root = toml::parse(in, path);
  } catch (const std::exception& e) {
    throw std::invalid_argument("cannot parse campaign plan " + path + ": " + short_message(e.what()));
  }
  Campaign c;
  if (!root.is_table()) throw std::invalid_argument(path + ": not a TOML table");
  for (const auto& [key, v] : root.as_table()) {
    if (key == "campaign") {
      if (!v.is_table()) throw std::invalid_argument(path + ": [campaign] must be a table");
      for (const auto& [k, x] : v.as_table()) {
        if (k == "out") c.out = x.as_string();
        else if (k == "jobs") c.jobs = static_cast<long>(as_number(x, "campaign.jobs"));
        else if (k == "threads") c.threads = static_cast<int>(as_number(x, "campaign.threads"));
        else throw std::invalid_argument(path + ": unknown key 'campaign." + k + "'");
      }
    } else if (key == "run") {
      if (!v.is_array()) throw std::invalid_argument(path + ": 'run' must be an array of tables ([[run]])");
      std::size_t idx = 0;
      for (const auto& t : v.as_array()) {
        ++idx;
        const std::string where = path + ": run " + std::to_string(idx);
        if (!t.is_table()) throw std::invalid_argument(where + " is not a table");
        CampaignRun base;
        std::vector<double> seeds{1}, Is{0};
        bool has_N = false, has_proc = false, has_I = false, has_strain = false;
        for (const auto& [k, x] : t.as_table()) {
          const std::string full = "run." + k;
          if (k == "procedure") {
            const std::string p = x.as_string();
            if (p != "O" && p != "D" && p != "S") throw std::invalid_argument(where + ": procedure must be O, D or S, got '" + p + "'");
            base.procedure = p[0];
            has_proc = true;
          } else if (k == "N") { base.N = static_cast<std::size_t>(as_number(x, full)); has_N = true; }
          else if (k == "kappa") base.kappa = as_number(x, full);
          else if (k == "zeta") base.zeta = as_number(x, full);
          else if (k == "seeds") seeds = numbers(x, full);
          else if (k == "I") { Is = numbers(x, full); has_I = true; }
          else if (k == "strain") { base.strain = as_number(x, full); has_strain = true; }
          else if (k == "checkpoint_every") base.checkpoint_every = as_number(x, full);
          else if (k == "fail_strain") base.fail_strain = as_number(x, full);
          else if (k == "series") {
            if (!x.is_boolean()) throw std::invalid_argument(where + ": series must be true or false");
            base.series = x.as_boolean();
          } else if (k == "tag") {
            if (!x.is_string()) throw std::invalid_argument(where + ": tag must be a string");
            base.tag = x.as_string();
            const bool ok = !base.tag.empty() && std::all_of(base.tag.begin(), base.tag.end(), [](unsigned char ch) {
              return std::isalnum(ch) || ch == '.' || ch == '-' || ch == '+' || ch == '_';
            });
            if (!ok) throw std::invalid_argument(where + ": tag '" + base.tag + "' must be letters, digits and . - + _ (it becomes part of file names)");
          } else if (k == "options") {
            if (!x.is_array()) throw std::invalid_argument(where + ": options must be a list of strings");
            for (const auto& o : x.as_array()) base.options.push_back(o.as_string());
          } else throw std::invalid_argument(where + ": unknown key '" + k + "'");
        }
        if (!has_proc) throw std::invalid_argument(where + ": needs 'procedure'");
        if (base.procedure == 'O' && !base.tag.empty()) throw std::invalid_argument(where + ": 'tag' belongs to procedures D and S (a pack has no variants)");
        if (!has_N || base.N < 2) throw std::invalid_argument(where + ": needs 'N' >= 2");
        if (!(base.kappa > 0) || !(base.zeta >= 0)) throw std::invalid_argument(where + ": kappa must be > 0, zeta >= 0");
        if (base.procedure == 'D') {
          if (!has_I || !has_strain) throw std::invalid_argument(where + ": procedure D needs 'I' and 'strain'");
          if (!(base.strain > 0)) throw std::invalid_argument(where + ": strain must be > 0");
          for (double I : Is)
            if (!(I > 0 && I <= 1)) throw std::invalid_argument(where + ": I must be in (0, 1]");
        } else if (has_I) {
          throw std::invalid_argument(where + ": 'I' belongs to procedure D only");
        }
        for (double s : seeds) {
          if (!(s >= 1) || s != std::floor(s)) throw std::invalid_argument(where + ": seeds must be integers >= 1");
          for (double I : Is) {
            CampaignRun r = base;
            r.seed = static_cast<unsigned long long>(s);
            r.I = base.procedure == 'D' ? I : 0;
            c.runs.push_back(r);
          }
        }
      }
    } else {
      throw std::invalid_argument(path + ": unknown section '" + key + "'");
    }
  }
  if (c.runs.empty()) throw std::invalid_argument(path + ": no [[run]]");
  if (c.jobs < 1) throw std::invalid_argument(path + ": campaign.jobs must be >= 1");
  if (c.threads < 1) throw std::invalid_argument(path + ": campaign.threads must be >= 1");
  std::set<std::string> names;
  for (const auto& r : c.runs)
    if (!names.insert(r.name()).second) throw std::invalid_argument(path + ": run " + r.name() + " is listed twice (a variant with other options needs its own 'tag')");
  return c;
}

CostTable read_cost_table(const std::string& path, const char* required_by) {
  CostTable t;
  std::ifstream in(path);
  if (!in && required_by) throw std::invalid_argument(std::string(required_by) + ": cannot read '" + path + "'");
  std::string line;
  while (std::getline(in, line)) {
    if (const auto at = line.find("cores: "); line.rfind("# granular cost table", 0) == 0 && at != std::string::npos) {
      const auto end = line.find(',', at);
      t.machine = line.substr(at + 7, end == std::string::npos ? std::string::npos : end - (at + 7));
      continue;
    }
    if (line.empty() || line[0] == '#' || line[0] == 'I') continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream s(line);
    CostTable::Row r{};
    double builds = 0, hours = 0;
    if (s >> r.I >> r.N >> r.kappa >> r.threads >> r.dt >> r.ns_per_particle_step >> builds >> r.wall_per_strain >> hours)
      t.rows.push_back(r);
  }
  return t;
}

std::string this_cpu() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos) {
      std::string m = line.substr(line.find(':') + 1);
      m.erase(0, m.find_first_not_of(" \t"));
      return m;
    }
  return "";
}

CostTable choose_cost_table(const std::vector<std::string>& paths, const std::string& cpu, std::string& chosen,
                            const char* required_by) {
  CostTable first, mine;
  std::string first_path, mine_path;
  for (const auto& p : paths) {  // every path read, so that each required one is checked
    CostTable t = read_cost_table(p, required_by);
    if (t.rows.empty()) continue;
    if (!cpu.empty() && t.machine == cpu && mine.rows.empty()) {
      mine = std::move(t);
      mine_path = p;
    } else if (first.rows.empty()) {
      first = std::move(t);
      first_path = p;
    }
  }
  if (!mine.rows.empty()) {
    chosen = mine_path;
    return mine;
  }
  chosen = first_path;
  return first;
}

double CostTable::seconds(const CampaignRun& run, int threads, double dt) const {
  if (rows.empty()) return NAN;
  // nearest row: threads exact if present, then kappa, N and I on log scales
  const CostTable::Row* best = nullptr;
  double bd = 1e300;
  for (const auto& r : rows) {
    const double d = (r.threads == threads ? 0 : 100) + 10 * std::abs(std::log(r.kappa / run.kappa)) +
                     std::abs(std::log(double(r.N) / double(run.N))) +
                     (run.procedure == 'D' ? 0.1 * std::abs(std::log(r.I / run.I)) : 0.0);
    if (d < bd) { bd = d; best = &r; }
  }
  const double per_step = best->ns_per_particle_step * 1e-9 * double(run.N);
  if (!(dt > 0)) dt = best->dt * std::sqrt(best->kappa / run.kappa);  // the material's default, scaled to kappa
  if (run.procedure == 'D') return per_step * run.strain / (run.I * dt);
  if (run.procedure == 'O') return per_step * 1.5e6;
  return per_step * 1e7;
}

std::vector<std::size_t> runs_of_rank(const Campaign& c, int rank, int size) {
  std::map<std::string, std::size_t> group;  // pack -> group index in order of first appearance
  std::vector<std::size_t> mine;
  for (std::size_t i = 0; i < c.runs.size(); ++i) {
    const auto it = group.emplace(c.runs[i].pack(), group.size()).first;
    if (static_cast<int>(it->second % std::size_t(size)) == rank) mine.push_back(i);
  }
  return mine;
}

}  // namespace fl::granular
