// granular fit: the results of many runs (campaign folders, JSON files) merged into points and fitted.
// Procedure D: runs of one material and cell control (N, kappa, zeta, damping convention, cell law and
// its parameters, rate cap, dt, fixed volume) at one I are the packs of a point (pack_mean); each such
// group is fitted by Eq. 6 (mu*) and Eq. 11 (Phi) three ways: free, exponent fixed (--alpha, --nu),
// and chi2 against given curves (--mu-curve, --phi-curve, e.g. the paper's Tables IV and V).
// Procedure S: mu_stat per N over both kappa (Table VI aggregates them), shear-ordered samples left
// out, at the runs' fail strain or a smaller one (--fail-strain: the exact replay the JSON lists), and
// Eq. 14, mu_stat = mu_inf + d N^{-1/2}, on N >= --N-min.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>

#include "common/number_list.hpp"
#include "granular/observe/ensemble.hpp"
#include "granular/protocols/procedure_d.hpp"
#include "report.hpp"
#include "subcommand.hpp"

namespace fl::granular::cli {
namespace {
namespace fs = std::filesystem;

struct FitArgs {
  std::vector<std::string> inputs;
  double I_max = 0.01, alpha = NAN, nu = NAN, fail_strain = NAN;
  long N_min = 500;
  std::string mu_curve, phi_curve;
  bool json_out = false, include_failed_control = false;
};

struct Input {
  std::string path;
  json j;
};

// Every JSON result named, folders expanded (sorted, so the output does not depend on the file system);
// a named file must be a result, a folder's other JSON files (procedure O summaries) are skipped.
std::vector<Input> read_inputs(const std::vector<std::string>& names, int& skipped) {
  std::vector<Input> out;
  auto is_result = [](const json& j) {
    return j.is_object() && ((j.contains("I") && j.contains("mu") && j.contains("seed")) || j.contains("mu_stat"));
  };
  auto read = [](const std::string& p) {
    std::ifstream in(p);
    if (!in) throw std::runtime_error(p + ": cannot be read");
    try {
      return json::parse(in);
    } catch (const std::exception& e) {
      throw std::runtime_error(p + ": not a JSON file (" + std::string(e.what()).substr(0, 200) + ")");
    }
  };
  // one result, or an ensemble's list of them (`granular sweep --json`, several --from of `granular static`)
  // the integer keys the groups are made of: a wrong type named here, not by the JSON library
  auto keep = [&](const std::string& path, json j) {
    for (const char* k : {"N", "seed"})
      if (j.contains(k) && !j[k].is_number_integer())
        throw std::runtime_error(path + ": '" + k + "' must be an integer (got " + j[k].dump().substr(0, 40) + ")");
    out.push_back({path, std::move(j)});
  };
  auto take = [&](const std::string& path, json j) {
    if (is_result(j)) { keep(path, std::move(j)); return true; }
    if (!j.is_object() || !j.contains("runs") || !j["runs"].is_array() || j["runs"].empty()) return false;
    for (std::size_t k = 0; k < j["runs"].size(); ++k)
      if (!is_result(j["runs"][k])) return false;
    for (std::size_t k = 0; k < j["runs"].size(); ++k) keep(path + "#" + std::to_string(k), j["runs"][k]);
    return true;
  };
  for (const auto& n : names) {
    if (fs::is_directory(n)) {
      std::vector<std::string> files;
      for (const auto& e : fs::directory_iterator(n))
        if (e.is_regular_file() && e.path().extension() == ".json") files.push_back(e.path().string());
      std::sort(files.begin(), files.end());
      for (const auto& f : files)
        if (!take(f, read(f))) ++skipped;
    } else {
      if (!fs::exists(n)) throw std::runtime_error(n + ": no such file or folder");
      if (!take(n, read(n)))
        throw std::runtime_error(n + ": not a procedure-D or procedure-S result (no I/mu/seed or mu_stat keys, nor a 'runs' list of them)");
    }
  }
  return out;
}

double num(const json& j, const char* k) {
  if (!j.contains(k) || !j[k].is_number()) return NAN;
  return j[k].get<double>();
}

std::array<double, 3> parse_curve(const std::string& text, const std::string& flag) {
  NumberListRules rules;
  rules.positive = false;
  const auto v = parse_number_list(text, flag, rules);
  if (v.size() != 3) throw std::invalid_argument(flag + ": give three numbers 'y0,c,exponent' (got '" + text + "')");
  return {v[0], v[1], v[2]};
}

// The key that makes runs packs of one group: every setting that changes the material or the protocol.
// The rate cap applied is max(--max-rate, I): the default's (max(1e-3, I)) reads "default".
std::string group_key(const json& j) {
  const double cap = num(j, "max_rate"), I = num(j, "I");
  char cap_text[40] = "default";
  if (std::abs(cap - std::max(ShearOptions{}.max_rate, I)) > 1e-9 * cap) std::snprintf(cap_text, sizeof cap_text, "%.6g", cap);
  // a parameter the run's law does not have (the inertial law's tau_c) reads "-", never "nan"
  auto text = [&](const char* k) {
    char t[40] = "-";
    if (const double v = num(j, k); std::isfinite(v)) std::snprintf(t, sizeof t, "%.6g", v);
    return std::string(t);
  };
  char b[400];
  std::snprintf(b, sizeof b, "N=%ld kappa=%s zeta=%s damping=%s cell_law=%s mass=%s cell_damping=%s tau_c=%s max_rate=%s dt=%s fixed=%d",
                j.value("N", 0L), text("kappa").c_str(), text("zeta").c_str(), j.value("damping_convention", std::string("?")).c_str(),
                j.value("cell_law", std::string("?")).c_str(), text("cell_mass").c_str(), text("cell_damping").c_str(),
                text("relax_time").c_str(), cap_text, text("dt").c_str(), j.value("fixed_volume", false) ? 1 : 0);
  return b;
}

json fit_json(const CurveFit& f, const char* const names[3]) {
  if (!f.ok) return {{"note", f.why}};
  json j{{"points", f.points}, {"I_max", f.I_max}, {"exponent_fixed", f.exponent_fixed}};
  json corr = json::array();
  for (int i = 0; i < 3; ++i) {
    j[names[i]] = f.params[i];
    j[std::string(names[i]) + "_err"] = f.errors[i];
    corr.push_back({f.correlation[i][0], f.correlation[i][1], f.correlation[i][2]});
  }
  if (!f.exponent_fixed) j["correlation"] = corr;
  j["chi2"] = f.chi2;
  j["dof"] = f.dof;
  return j;
}

json chi2_json(const CurveChi2& c, const std::array<double, 3>& curve, const char* const names[3]) {
  json j{{"points", c.points}, {"chi2", c.chi2}, {"max_abs_z", c.max_abs_z}, {"I_worst", c.I_worst}};
  json p;
  for (int i = 0; i < 3; ++i) p[names[i]] = curve[i];
  j["curve"] = p;
  return j;
}

json shear_groups(const std::vector<Input>& in, const FitArgs& a, int& left_out) {
  std::map<std::string, std::vector<const Input*>> groups;
  for (const auto& r : in) {
    if (!r.j.contains("I")) continue;
    if (!a.include_failed_control && r.j.contains("control_ok") && !r.j["control_ok"].get<bool>()) {
      std::fprintf(stderr, "granular fit: %s left out: its sigma_22 control failed (--include-failed-control keeps it)\n",
                   r.path.c_str());
      ++left_out;
      continue;
    }
    groups[group_key(r.j)].push_back(&r);
  }
  static const char* const mu_names[3] = {"mu0", "c", "alpha"};
  static const char* const phi_names[3] = {"phi0", "e", "nu"};
  json out = json::array();
  for (const auto& [key, runs] : groups) {
    std::map<double, std::vector<const Input*>> by_I;
    for (const auto* r : runs) by_I[num(r->j, "I")].push_back(r);
    json g;
    const json& j0 = runs.front()->j;
    g["group"] = key;
    for (const char* k : {"N", "kappa", "zeta", "damping_convention", "cell_law", "cell_mass", "cell_damping", "relax_time", "dt", "fixed_volume"})
      if (j0.contains(k)) g[k] = j0[k];
    // the packs of each I, then the group's scatter ratio from the points with >= 2 packs, then the points
    struct Packs {
      double I;
      std::vector<double> mu, mu_e, phi, phi_e;
      json files = json::array(), seeds = json::array();
      double mu_chi2 = 0, phi_chi2 = 0;
    };
    std::vector<Packs> by_point;
    ScatterRatio mu_scatter, phi_scatter;
    for (const auto& [I, rs] : by_I) {
      Packs pk{I, {}, {}, {}, {}, json::array(), json::array(), 0, 0};
      std::set<long> seeds;
      for (const auto* r : rs) {
        const long s = r->j.value("seed", -1L);
        if (!seeds.insert(s).second)
          throw std::runtime_error(r->path + ": seed " + std::to_string(s) + " at I = " + std::to_string(I) +
                                   " appears twice in one group (the same pack twice is not two packs)");
        for (const std::string k : {"mu", "phi"}) {  // a point weighs its packs by these: none missing, infinite or zero
          const std::string ek = k + "_err";
          const double v = num(r->j, k.c_str()), e = num(r->j, ek.c_str());
          if (std::isfinite(v) && e > 0 && std::isfinite(e)) continue;
          auto text = [&](const std::string& field) { return r->j.contains(field) ? r->j[field].dump() : std::string("none"); };
          throw std::runtime_error(r->path + ": '" + k + "' and a positive, finite blocking error '" + ek +
                                   "' are needed to merge it into a point (got " + text(k) + " ± " + text(ek) + ")");
        }
        pk.mu.push_back(num(r->j, "mu"));
        pk.mu_e.push_back(num(r->j, "mu_err"));
        pk.phi.push_back(num(r->j, "phi"));
        pk.phi_e.push_back(num(r->j, "phi_err"));
        pk.files.push_back(r->path);
        pk.seeds.push_back(s);
      }
      pk.mu_chi2 = mu_scatter.add(pk.mu, pk.mu_e);  // this point's share of the group's chi2 (which point dominates it)
      pk.phi_chi2 = phi_scatter.add(pk.phi, pk.phi_e);
      by_point.push_back(std::move(pk));
    }
    auto scatter_json = [](const ScatterRatio& r) {
      return json{{"chi2", r.chi2}, {"dof", r.dof}, {"ratio", number_or_null(r.ratio())}, {"factor", r.factor()}};
    };
    g["blocking_scatter"] = {{"mu", scatter_json(mu_scatter)}, {"phi", scatter_json(phi_scatter)}};
    json pts = json::array();
    std::vector<ShearPoint> fit_pts;
    for (const auto& pk : by_point) {
      const PackMean m = pack_mean(pk.mu, pk.mu_e, mu_scatter.factor()), p = pack_mean(pk.phi, pk.phi_e, phi_scatter.factor());
      pts.push_back({{"I", pk.I}, {"packs", m.packs}, {"seeds", pk.seeds},
                     {"mu", m.mean}, {"mu_err", m.err}, {"mu_err_blocking", m.err_blocking}, {"mu_err_between", number_or_null(m.err_between)},
                     {"phi", p.mean}, {"phi_err", p.err}, {"phi_err_blocking", p.err_blocking}, {"phi_err_between", number_or_null(p.err_between)},
                     {"mu_scatter_chi2", pk.mu_chi2}, {"phi_scatter_chi2", pk.phi_chi2}, {"files", pk.files}});
      fit_pts.push_back({pk.I, m.mean, m.err, p.mean, p.err});
    }
    g["points"] = pts;
    json e8{{"free", fit_json(fit_eq6(fit_pts, a.I_max), mu_names)}};
    json e11{{"free", fit_json(fit_eq11(fit_pts, a.I_max), phi_names)}};
    if (std::isfinite(a.alpha)) e8["exponent_fixed"] = fit_json(fit_eq6(fit_pts, a.I_max, a.alpha), mu_names);
    if (std::isfinite(a.nu)) e11["exponent_fixed"] = fit_json(fit_eq11(fit_pts, a.I_max, a.nu), phi_names);
    if (!a.mu_curve.empty()) {
      const auto c = parse_curve(a.mu_curve, "--mu-curve");
      e8["against_curve"] = chi2_json(chi2_eq6(fit_pts, a.I_max, c[0], c[1], c[2]), c, mu_names);
    }
    if (!a.phi_curve.empty()) {
      const auto c = parse_curve(a.phi_curve, "--phi-curve");
      e11["against_curve"] = chi2_json(chi2_eq11(fit_pts, a.I_max, c[0], c[1], c[2]), c, phi_names);
    }
    g["eq6"] = e8;
    g["eq11"] = e11;
    out.push_back(g);
  }
  return out;
}

// mu_stat of one run at the fail strain asked for: its own, or an exact replay at a smaller one
double mu_stat_at(const Input& r, double g) {
  if (!std::isfinite(g)) return num(r.j, "mu_stat");
  const double own = num(r.j, "fail_strain");
  if (g > own * (1 + 1e-12))
    throw std::runtime_error(r.path + ": ran at fail strain " + std::to_string(own) + ", so it cannot tell mu_stat at --fail-strain " +
                             std::to_string(g) + " (only at smaller ones)");
  if (std::abs(g - own) <= 1e-12 * own) return num(r.j, "mu_stat");
  for (const auto& c : r.j.value("mu_stat_by_fail_strain", json::array()))
    if (std::abs(c["fail_strain"].get<double>() - g) <= 1e-12 * g) {
      if (!c["mu_stat"].is_number())
        throw std::runtime_error(r.path + ": no tau was equilibrated at fail strain " + std::to_string(g));
      return c["mu_stat"].get<double>();
    }
  throw std::runtime_error(r.path + ": --fail-strain " + std::to_string(g) + " is not among the fail strains it lists (mu_stat_by_fail_strain)");
}

// The protocol of a procedure-S run: runs that share it (over both kappa, as Table VI) form one group.
std::string static_key(const json& j, double fail_strain) {
  char b[400];
  std::snprintf(b, sizeof b, "method=%s shear_law=%s I_S=%.6g dtau_S=%.6g cell_law=%s max_rate=%.6g tau_step=%.6g budget=%.6g fail_strain=%.6g zeta=%.6g",
                j.value("method", std::string("dynamics")).c_str(), j.value("shear_law", std::string("?")).c_str(), num(j, "creep_rate"),
                num(j, "creep_stress"), j.value("cell_law", std::string("?")).c_str(), num(j, "max_rate"), num(j, "tau_step"),
                num(j, "step_budget"), std::isfinite(fail_strain) ? fail_strain : num(j, "fail_strain"), num(j, "zeta"));
  return b;
}

json static_groups(const std::vector<Input>& in, const FitArgs& a) {
  std::map<std::string, std::vector<const Input*>> groups;
  for (const auto& r : in)
    if (r.j.contains("mu_stat")) groups[static_key(r.j, a.fail_strain)].push_back(&r);
  json out = json::array();
  for (const auto& [key, runs] : groups) {
    std::vector<StaticSample> samples;
    std::set<std::string> packs;
    int ordered = 0;
    for (const auto* r : runs) {
      // a pack is its seed and its isotropic state: the same seed prepared by another engine version
      // is another pack (its rounding differs), the same pack twice has the same phi_iso to the bit
      char id[120];
      std::snprintf(id, sizeof id, "N=%ld kappa=%.6g seed=%ld phi_iso=%.17g", r->j.value("N", 0L), num(r->j, "kappa"),
                    r->j.value("seed", -1L), num(r->j, "phi_iso"));
      if (!packs.insert(id).second)
        throw std::runtime_error(r->path + ": the pack " + id + " appears twice in one procedure-S group (" + key + ")");
      StaticSample s;
      s.N = r->j.value("N", 0L);
      s.mu_stat = mu_stat_at(*r, a.fail_strain);
      s.phi_at_tau_max = num(r->j, "phi_at_tau_max");
      s.ordered = r->j.value("ordered", false);
      s.resolution = std::isfinite(num(r->j, "tau_step")) ? num(r->j, "tau_step") : 0.0;
      ordered += s.ordered;
      samples.push_back(s);
    }
    std::vector<SizeRow> fit_rows;
    json by_N = json::array();
    for (const auto& row : static_by_size(samples, true)) {
      by_N.push_back(to_json(row));
      if (row.N >= a.N_min) fit_rows.push_back(row);
    }
    out.push_back({{"group", key}, {"runs", runs.size()}, {"shear_ordered_left_out", ordered}, {"N_min", a.N_min},
                   {"by_N", by_N}, {"eq14", to_json(fit_eq14(fit_rows))}});
  }
  return out;
}

void print_text(const json& out) {
  for (const auto& g : out["shear"]) {
    std::printf("%s\n%10s %5s %10s %10s %10s %10s\n", g["group"].get<std::string>().c_str(), "I", "packs", "mu*", "err", "Phi", "err");
    for (const auto& p : g["points"])
      std::printf("%10.3g %5d %10.4f %10.4f %10.5f %10.5f\n", p["I"].get<double>(), p["packs"].get<int>(), p["mu"].get<double>(),
                  p["mu_err"].get<double>(), p["phi"].get<double>(), p["phi_err"].get<double>());
    std::printf("Eq. 6: %s\nEq. 11: %s\n\n", g["eq6"].dump().c_str(), g["eq11"].dump().c_str());
  }
  for (const auto& g : out["static"]) {
    std::printf("procedure S: %s\n%8s %8s %10s %10s\n", g["group"].get<std::string>().c_str(), "N", "samples", "mu_stat", "sem");
    for (const auto& r : g["by_N"])
      std::printf("%8ld %8ld %10.4f %10s\n", r["N"].get<long>(), r["samples"].get<long>(), r["mu_stat_mean"].get<double>(),
                  r["mu_stat_sem"].is_number() ? std::to_string(r["mu_stat_sem"].get<double>()).c_str() : "-");
    std::printf("Eq. 14 (N >= %ld): %s\n\n", g["N_min"].get<long>(), g["eq14"].dump().c_str());
  }
}

int run_fit(const FitArgs& a) {
  if (!(a.I_max > 0)) throw std::invalid_argument("--I-max must be > 0");
  if (std::isfinite(a.fail_strain) && !(a.fail_strain > 0)) throw std::invalid_argument("--fail-strain must be > 0");
  if (!a.mu_curve.empty()) parse_curve(a.mu_curve, "--mu-curve");  // bad curves fail before any reading
  if (!a.phi_curve.empty()) parse_curve(a.phi_curve, "--phi-curve");
  int skipped = 0, left_out = 0;
  const auto in = read_inputs(a.inputs, skipped);
  if (in.empty()) throw std::runtime_error("no procedure-D or procedure-S result among the inputs");
  json out;
  out["shear"] = shear_groups(in, a, left_out);
  out["static"] = static_groups(in, a);
  out["left_out_failed_control"] = left_out;
  out["skipped_non_results"] = skipped;
  if (a.json_out) std::cout << json_text(out);
  else print_text(out);
  return 0;
}
}  // namespace

Subcommand fit_command() {
  return {"fit", "merge run results (files, campaign folders) into points with pack errors; fit Eqs. 6, 11, 14",
          [](CLI::App& app) -> Action {
            auto a = std::make_shared<FitArgs>();
            app.add_option("inputs", a->inputs, "result JSON files or folders of them (granular shear/static --json, campaign outputs)")
                ->required();
            app.add_option("--I-max", a->I_max, "fit Eqs. 6 and 11 on the points with I <= this (the paper: 0.01)")->capture_default_str();
            app.add_option("--alpha", a->alpha, "also fit Eq. 6 with alpha fixed at this value (Table IV: 0.38 kappa1, 0.39 kappa2)");
            app.add_option("--nu", a->nu, "also fit Eq. 11 with nu fixed at this value (Table V: 0.39 kappa1, 0.42 kappa2)");
            app.add_option("--mu-curve", a->mu_curve, "chi2 of the mu* points against mu0,c,alpha (e.g. Table IV: 0.101,0.40,0.38)");
            app.add_option("--phi-curve", a->phi_curve, "chi2 of the Phi points against phi0,e,nu (e.g. Table V: 0.6398,0.1786,0.39)");
            app.add_option("--fail-strain", a->fail_strain, "procedure S: mu_stat at this fail strain (<= the runs'; default: each run's own)");
            app.add_option("--N-min", a->N_min, "procedure S: fit Eq. 14 on the sizes N >= this (the paper leaves out the smallest)")
                ->capture_default_str();
            app.add_flag("--include-failed-control", a->include_failed_control,
                         "keep procedure-D runs whose sigma_22 control failed (control_ok false); left out by default");
            app.add_flag("--json", a->json_out, "JSON on stdout");
            return [a] { return run_fit(*a); };
          }};
}

}  // namespace fl::granular::cli
