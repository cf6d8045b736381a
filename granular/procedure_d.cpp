#include "procedure_d.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "analysis.hpp"
#include "common/statistics.hpp"
#include "common/step_driver.hpp"
#include "configuration.hpp"

namespace fl::granular {

namespace {

// The fields of a Sample in checkpoint order (named, not the struct read as an array).
constexpr double Sample::*kSampleFields[] = {
    &Sample::strain, &Sample::t,   &Sample::s11, &Sample::s22, &Sample::s33,     &Sample::s12,
    &Sample::s13,    &Sample::s23, &Sample::phi, &Sample::z,   &Sample::de,      &Sample::F12,
    &Sample::F11_F22, &Sample::F33, &Sample::F13, &Sample::F23, &Sample::rattlers, &Sample::p0};

Sample take_sample(const Engine& e, double strain, int profile_slices, std::vector<double>* profile, int force_bins,
                   std::vector<double>* hist) {
  Sample q{};
  q.strain = strain;
  q.t = e.time();
  const auto cs = e.contacts();  // one walk of the list for the stress, z, rattlers, fabric and p(f)
  const PackingStats ps = analyze(e, cs);
  // the stress of the step (as the sigma_22 control saw it), or recomputed when no control needs it
  const Mat3 st = e.stress_every_step() ? e.stress() : ps.sigma;
  q.s11 = st(0, 0); q.s22 = st(1, 1); q.s33 = st(2, 2); q.s12 = st(0, 1); q.s13 = st(0, 2); q.s23 = st(1, 2);
  q.phi = e.solid_fraction();
  q.de = e.kinetic_energy() / e.size();
  q.z = ps.z;
  q.rattlers = ps.rattler_fraction;
  q.p0 = ps.no_contact_fraction;
  // fabric F = <n (x) n> over force-carrying contacts (paper Eq. 17)
  const Fabric fb = fabric(cs);
  const Mat3& F = fb.F;
  q.F12 = F(0, 1); q.F11_F22 = F(0, 0) - F(1, 1); q.F33 = F(2, 2) - 1.0 / 3.0; q.F13 = F(0, 2); q.F23 = F(1, 2);
  if (profile_slices > 0 && profile) {
    // v1(x2) in slices; a grain overlapping a slice boundary counts in each slice it overlaps (paper)
    const auto& cell = e.cell();
    std::vector<double> sum(profile_slices, 0.0), cnt(profile_slices, 0.0);
    const double w = cell.L2 / profile_slices;
    for (std::size_t i = 0; i < e.size(); ++i) {
      const Vec3& s0 = e.scaled()[i];
      const double y = cell.L2 * (s0.y - std::floor(s0.y));
      const double v1 = e.velocities()[i].x + e.shear_rate() * y;  // lab velocity, affine origin at x2 = 0
      const int k0 = int(std::floor((y - 0.5) / w)), k1 = int(std::floor((y + 0.5) / w));
      for (int k = k0; k <= k1; ++k) {
        const int kk = ((k % profile_slices) + profile_slices) % profile_slices;
        // periodic images: the image's velocity differs by gdot L2
        const double shift = k < 0 ? -1.0 : (k >= profile_slices ? 1.0 : 0.0);
        sum[kk] += v1 - shift * e.shear_rate() * cell.L2;
        cnt[kk] += 1;
      }
    }
    profile->resize(profile_slices);
    for (int k = 0; k < profile_slices; ++k) (*profile)[k] = cnt[k] > 0 ? sum[k] / cnt[k] : 0.0;
  }
  if (force_bins > 0 && hist) *hist = force_distribution(cs, force_bins);
  return q;
}

json stats_of(const std::vector<double>& x) {
  json j;
  if (x.size() < 2) return j;
  BlockingResult b = blocking_error(x);
  RunningStats r;
  for (double v : x) r.add(v);
  j["mean"] = b.mean;
  j["err"] = b.error;
  j["plateau"] = b.plateau;
  j["rel_fluct"] = b.mean != 0 ? r.stddev() / std::abs(b.mean) : 0.0;
  j["top1"] = top_fraction_mean(x, 0.01);
  return j;
}

}  // namespace

void write_checkpoint(const std::string& path, const Engine& e, unsigned long long seed,
                      const std::vector<Sample>& samples, long start_step) {
  write_configuration(path, snapshot(e, seed));
  std::ostringstream o;
  o << "# frictionless shear samples v1\nstart_step " << start_step << "\n";
  char b[40];
  for (const auto& s : samples) {
    for (auto f : kSampleFields) {
      std::snprintf(b, sizeof b, "%a", s.*f);
      o << (f == kSampleFields[0] ? "" : " ") << b;
    }
    o << "\n";
  }
  write_file_atomic(path + ".samples", o.str());
}

std::vector<Sample> read_samples(const std::string& path, long& start_step) {
  std::ifstream f(path + ".samples");
  if (!f) throw std::runtime_error("cannot read '" + path + ".samples' (the checkpoint's samples)");
  std::string line, key;
  std::getline(f, line);
  if (line.rfind("# frictionless shear samples v1", 0) != 0) throw std::runtime_error(path + ".samples: bad header");
  f >> key >> start_step;
  if (key != "start_step") throw std::runtime_error(path + ".samples: missing start_step");
  std::vector<Sample> out;
  while (std::getline(f, line)) {
    if (line.empty()) continue;
    std::istringstream is(line);
    Sample s{};
    for (auto f : kSampleFields) {
      std::string t;
      if (!(is >> t)) throw std::runtime_error(path + ".samples: short line");
      s.*f = std::strtod(t.c_str(), nullptr);
    }
    out.push_back(s);
  }
  return out;
}

ShearSummary procedure_d(Engine& e, const ShearOptions& o, unsigned long long seed, std::vector<Sample> samples,
                         long start_step, const std::function<void(const std::string&)>& progress) {
  if (!(o.I > 0) || !std::isfinite(o.I)) throw std::invalid_argument("--I must be > 0");
  if (!(o.strain > 0) || !std::isfinite(o.strain)) throw std::invalid_argument("--strain must be > 0");
  auto t0 = std::chrono::steady_clock::now();
  CellControl c = e.control();
  for (int a = 0; a < 3; ++a) { c.stress_axis[a] = false; c.rate_axis[a] = 0; c.target_axis[a] = 1.0; }
  c.stress_axis[1] = !o.fixed_volume;  // sigma_22 = P through L2
  c.stress_shear = false;
  c.shear_rate = o.I;                  // gdot = I sqrt(aP/m)
  c.relax_time = o.relax_time;
  c.law = o.cell_law;
  c.mass = o.cell_mass;
  c.damping = o.cell_damping;
  // the cell must be able to dilate as fast as the shear demands (transient dilatancy ~ gdot)
  c.max_rate = std::max(o.max_rate, o.I);
  e.set_control(c);
  const double dt = e.options().dt;
  const long step0 = start_step >= 0 ? start_step : e.steps();
  const long total = std::max<long>(1, std::lround(o.strain / (o.I * dt)));
  const double ss = o.sample_strain > 0 ? o.sample_strain : 1e-3;
  const long every = std::max<long>(10, std::lround(ss / (o.I * dt)));
  const long ck_every =
      o.checkpoint_strain > 0 ? every * std::max<long>(1, std::lround(o.checkpoint_strain / (o.I * dt) / every)) : 0;
  // profiles and p(f) of the samples taken in this invocation (a resumed run starts them anew):
  // profiles[i] belongs to samples[first_own + i]
  std::vector<std::vector<double>> profiles, hists;
  std::vector<double> profile_strain, profile_L2;
  const std::size_t first_own = samples.size();
  auto sample = [&](long step) {
    const long k = step - step0;
    if (static_cast<long>(samples.size()) != k / every) return;  // a resumed run has this one already
    std::vector<double> prof, hist;
    samples.push_back(take_sample(e, k * o.I * dt, o.profile_slices, &prof, o.force_bins, &hist));
    if (o.profile_slices > 0) {
      profiles.push_back(prof);
      profile_strain.push_back(k * o.I * dt);
      profile_L2.push_back(e.cell().L2);
    }
    if (o.force_bins > 0) hists.push_back(hist);
  };
  std::vector<StepObserver> obs{{every, true, sample}};
  if (ck_every > 0 && !o.checkpoint.empty())
    obs.push_back({ck_every, false, [&](long step) {
                     if (step - step0 < total) write_checkpoint(o.checkpoint, e, seed, samples, step0);
                   }});
  StepRules rules;
  rules.origin = step0;
  rules.max_steps = total - (e.steps() - step0);
  if (progress)
    rules.progress = [&] {
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double frac = double(e.steps() - step0) / total;
      const Sample& q = samples.back();
      char b[200];
      std::snprintf(b, sizeof b, "[shear] strain %.4g / %.4g  mu = %.4f  phi = %.5f  z = %.3f  ETA %.0f s", frac * o.strain,
                    o.strain, std::abs(q.s12) / q.s22, q.phi, q.z, el / std::max(frac, 1e-9) * (1 - frac));
      progress(b);
    };
  if (rules.max_steps > 0) {
    const DriveResult dr = drive(e, rules, obs);
    if (dr.reason == StopReason::Failure)
      throw std::runtime_error("procedure D: " + dr.message + ", strain " + std::to_string((e.steps() - step0) * o.I * dt));
  } else if ((e.steps() - step0) % every == 0) {
    sample(e.steps());  // a checkpoint of a finished run: its last sample, if not taken yet
  }
  if (!o.checkpoint.empty()) write_checkpoint(o.checkpoint, e, seed, samples, step0);
  // ---- steady state and averages
  std::vector<double> mu, phi, z, de;
  for (const auto& q : samples) {
    mu.push_back(std::abs(q.s12) / q.s22);
    phi.push_back(q.phi);
    z.push_back(q.z);
    de.push_back(q.de);
  }
  std::size_t d = 0;
  for (auto* x : {&mu, &phi, &z, &de}) d = std::max(d, transient_end(*x));
  auto tail = [&](const std::vector<double>& x) { return std::vector<double>(x.begin() + d, x.end()); };
  auto tailf = [&](auto get) {
    std::vector<double> v;
    for (std::size_t i = d; i < samples.size(); ++i) v.push_back(get(samples[i]));
    return v;
  };
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? 0.0 : s / v.size();
  };
  ShearSummary out;
  json& j = out.j;
  j["N"] = e.size();
  j["I"] = o.I;
  j["kappa"] = e.contact().kappa;
  j["zeta"] = e.contact().zeta;
  j["damping_convention"] = to_string(e.contact().convention);
  j["seed"] = seed;
  j["fixed_volume"] = o.fixed_volume;
  j["strain_total"] = samples.back().strain;
  j["strain_transient"] = samples[d].strain;
  j["samples_steady"] = samples.size() - d;
  const json smu = stats_of(tail(mu)), sphi = stats_of(tail(phi)), sz = stats_of(tail(z)), sde = stats_of(tail(de));
  auto g = [](const json& s, const char* k) { return s.contains(k) ? s[k] : json(nullptr); };
  j["mu"] = g(smu, "mean");
  j["mu_err"] = g(smu, "err");
  j["mu_rel_fluct"] = g(smu, "rel_fluct");
  j["mu_top1"] = g(smu, "top1");
  j["phi"] = g(sphi, "mean");
  j["phi_err"] = g(sphi, "err");
  j["phi_rel_fluct"] = g(sphi, "rel_fluct");
  j["phi_top1"] = g(sphi, "top1");
  j["z"] = g(sz, "mean");
  j["z_err"] = g(sz, "err");
  j["blocking_plateau"] = smu.contains("plateau") && sphi.contains("plateau") && smu["plateau"].get<bool>() &&
                          sphi["plateau"].get<bool>();
  j["delta_e_norm"] = sde.contains("mean") ? json(sde["mean"].get<double>() / (o.I * o.I)) : json(nullptr);
  j["delta_e_norm_err"] = sde.contains("err") ? json(sde["err"].get<double>() / (o.I * o.I)) : json(nullptr);
  j["sigma22"] = mean(tailf([](const Sample& q) { return q.s22; }));
  {
    // the control's own verdict: <sigma_22>/P against P, and the fluctuation the cell let through
    const json s22 = stats_of(tailf([](const Sample& q) { return q.s22; }));
    j["cell_law"] = to_string(o.cell_law);
    if (o.cell_law == CellLaw::Inertial) { j["cell_mass"] = o.cell_mass; j["cell_damping"] = o.cell_damping; }
    else j["relax_time"] = o.relax_time;
    j["max_rate"] = std::max(o.max_rate, o.I);
    j["sigma22_mean"] = g(s22, "mean");
    j["sigma22_mean_err"] = g(s22, "err");
    j["sigma22_rel_fluct"] = g(s22, "rel_fluct");
    // |sigma_12| and its relative fluctuation (the kappa-independence check of Sec. III.F.1)
    const json s12 = stats_of(tailf([](const Sample& q) { return std::abs(q.s12); }));
    j["sigma12_abs_mean"] = g(s12, "mean");
    j["sigma12_abs_rel_fluct"] = g(s12, "rel_fluct");
    // a miss beyond the tolerance and beyond 3 blocking errors of the mean (a short run's
    // statistical scatter is not a control failure)
    const double m22 = s22.contains("mean") ? s22["mean"].get<double>() : NAN;
    const double e22 = s22.contains("err") ? s22["err"].get<double>() : 0.0;
    j["control_tol"] = o.control_tol;
    j["control_ok"] = o.fixed_volume || std::abs(m22 - 1.0) <= o.control_tol + 3 * e22;
  }
  j["sigma11_rel"] = mean(tailf([](const Sample& q) { return q.s11; })) - 1.0;
  j["sigma33_rel"] = mean(tailf([](const Sample& q) { return q.s33; })) - 1.0;
  j["F12"] = mean(tailf([](const Sample& q) { return q.F12; }));
  j["F11_F22"] = mean(tailf([](const Sample& q) { return q.F11_F22; }));
  j["F33"] = mean(tailf([](const Sample& q) { return q.F33; }));
  j["F13"] = mean(tailf([](const Sample& q) { return q.F13; }));
  j["F23"] = mean(tailf([](const Sample& q) { return q.F23; }));
  // p0 of Sec. IV.A: grains carrying no force; the recursive (< 4 contacts) definition of procedure O
  // removes nearly every grain of a flowing state, and is reported separately
  j["rattler_fraction"] = mean(tailf([](const Sample& q) { return q.p0; }));
  j["rattler_fraction_recursive"] = mean(tailf([](const Sample& q) { return q.rattlers; }));
  const std::size_t own0 = d > first_own ? d - first_own : 0;  // first own sample of the steady state
  if (o.profile_slices > 0 && profiles.size() > own0) {
    std::vector<double> avg(o.profile_slices, 0.0);
    for (std::size_t i = own0; i < profiles.size(); ++i)
      for (int k = 0; k < o.profile_slices; ++k) avg[k] += profiles[i][k] / (profiles.size() - own0);
    j["velocity_profile_v1"] = avg;
  }
  if (o.profile_slices > 0 && !o.profile_series.empty()) {
    // instantaneous profiles (Figs. 3-4): slice k spans x2 in [k, k+1) L2 / K
    std::vector<Column> cols{{"strain", "1"}, {"L2", "a"}};
    for (int k = 0; k < o.profile_slices; ++k) cols.push_back({"v1_" + std::to_string(k), "sqrt(aP/m)"});
    CsvWriter w(o.profile_series, cols);
    for (std::size_t i = 0; i < profiles.size(); ++i) {
      std::vector<double> row{profile_strain[i], profile_L2[i]};
      row.insert(row.end(), profiles[i].begin(), profiles[i].end());
      w.row(row);
    }
  }
  if (o.force_bins > 0 && hists.size() > own0) {
    std::vector<double> avg(o.force_bins, 0.0);
    for (std::size_t i = own0; i < hists.size(); ++i)
      for (int k = 0; k < o.force_bins; ++k) avg[k] += hists[i][k] / (hists.size() - own0);
    j["pf_bin_width"] = 6.0 / o.force_bins;
    j["pf"] = avg;
  }
  if (o.bond_order) j.update(bond_order_summary(bond_order(e)));
  j["dt"] = dt;
  j["steps"] = e.steps() - step0;
  j["threads"] = e.options().threads;
  j["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!o.series.empty()) {
    CsvWriter w(o.series, {{"strain", "1"}, {"t", "sqrt(m/(aP))"}, {"sigma11", "P"}, {"sigma22", "P"}, {"sigma33", "P"},
                           {"sigma12", "P"}, {"sigma13", "P"}, {"sigma23", "P"}, {"mu", "1"}, {"phi", "1"}, {"z", "1"},
                           {"delta_e_c", "P a^3"}, {"F12", "1"}, {"F11_F22", "1"}, {"F33", "1"}, {"p0", "1"}, {"rattler_fraction_recursive", "1"}});
    for (const auto& q : samples)
      w.row({q.strain, q.t, q.s11, q.s22, q.s33, q.s12, q.s13, q.s23, std::abs(q.s12) / q.s22, q.phi, q.z, q.de, q.F12,
             q.F11_F22, q.F33, q.p0, q.rattlers});
  }
  out.samples = std::move(samples);
  return out;
}

}  // namespace fl::granular
