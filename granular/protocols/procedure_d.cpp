#include "granular/protocols/procedure_d.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "granular/observe/analysis.hpp"
#include "common/statistics.hpp"
#include "common/step_driver.hpp"
#include "granular/io/configuration.hpp"

namespace fl::granular {

namespace {

// the `fields` line's names of a format version: "strain t sigma11 ..." (v2) or "strain t s11 ..." (v1)
std::string sample_names(int version) {
  std::string n;
  for (const auto& f : kSampleFields) {
    if (!n.empty()) n += ' ';
    n += version == 1 ? f.v1 : f.name;
  }
  return n;
}
constexpr int kSamplesVersion = 2;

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
  // fabric F = <n (x) n> over force-carrying contacts (paper Eq. 20)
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

SeriesStats series_stats(const std::vector<double>& x) {
  SeriesStats st;
  if (x.size() < 2) return st;
  const BlockingResult b = blocking_error(x);
  const FluctuationResult f = fluctuation_error(x);
  st.mean = b.mean;
  st.err = b.error;
  st.plateau = b.plateau;
  st.rel_fluct = b.mean != 0 ? f.sd / std::abs(b.mean) : 0.0;
  st.rel_fluct_err = b.mean != 0 ? f.error / std::abs(b.mean) : NAN;
  const TopFractionResult t = top_fraction_error(x, 0.01, &b);
  st.top1 = t.mean;
  // below one independent excursion the error can be 4x low: none rather than a wrong one (docs/granular.md)
  st.top1_err = t.excursions >= 1.0 ? t.error : NAN;
  st.top1_excursions = t.excursions;
  return st;
}

}  // namespace

void write_checkpoint(const std::string& path, const Engine& e, unsigned long long seed,
                      const std::vector<Sample>& samples, long start_step, double I, double wall_s) {
  write_configuration(path, snapshot(e, seed));
  std::ostringstream o;
  char b[40];
  std::snprintf(b, sizeof b, "%a", I);
  o << "# frictionless shear samples v" << kSamplesVersion << "\nstart_step " << start_step << "\ninertial_number " << b << "\n";
  std::snprintf(b, sizeof b, "%a", wall_s);
  o << "wall_seconds " << b << "\n";
  o << "fields " << sample_names(kSamplesVersion) << "\n";
  for (const auto& s : samples) {
    for (const auto& field : kSampleFields) {
      std::snprintf(b, sizeof b, "%a", s.*field.member);
      o << (&field == kSampleFields ? "" : " ") << b;
    }
    o << "\n";
  }
  write_file_atomic(path + ".samples", o.str());
}

std::vector<Sample> read_samples(const std::string& path, long& start_step, double* I, double* wall_s) {
  std::ifstream f(path + ".samples");
  if (!f) throw std::runtime_error("cannot read '" + path + ".samples' (the checkpoint's samples)");
  std::string line, key;
  std::getline(f, line);
  // the format's version: v1 (the older field names) or v2; another is refused naming both
  const std::string tag = "# frictionless shear samples v";
  if (line.rfind(tag, 0) != 0) throw std::runtime_error(path + ".samples: bad header");
  const int version = std::atoi(line.c_str() + tag.size());
  if (version < 1 || version > kSamplesVersion)
    throw std::runtime_error(path + ".samples: samples format v" + std::to_string(version) + "; this build reads v1 to v" +
                             std::to_string(kSamplesVersion));
  f >> key >> start_step;
  if (!f || key != "start_step" || start_step < 0) throw std::runtime_error(path + ".samples: missing or bad start_step");
  std::vector<Sample> out;
  if (I) *I = NAN;
  if (wall_s) *wall_s = NAN;
  const std::string names = sample_names(version);
  // a keyed line (each absent in older files): the I the run was sheared at, its wall time so far
  auto keyed = [&](const std::string& name, double* value, bool zero_allowed) {
    if (line.rfind(name + " ", 0) != 0) return false;
    const double v = std::strtod(line.c_str() + name.size() + 1, nullptr);
    if (!std::isfinite(v) || !(zero_allowed ? v >= 0 : v > 0)) throw std::runtime_error(path + ".samples: bad " + name);
    if (value) *value = v;
    return true;
  };
  while (std::getline(f, line)) {
    if (line.empty() || keyed("inertial_number", I, false) || keyed("wall_seconds", wall_s, true)) continue;
    if (line.rfind("fields ", 0) == 0) {  // absent in older files, which have this order
      if (line.substr(7) != names)
        throw std::runtime_error(path + ".samples: its fields '" + line.substr(7) + "' are not format v" +
                                 std::to_string(version) + "'s '" + names + "'");
      continue;
    }
    std::istringstream is(line);
    Sample s{};
    for (const auto& field : kSampleFields) {
      std::string t;
      if (!(is >> t)) throw std::runtime_error(path + ".samples: short line");
      char* end = nullptr;
      s.*field.member = std::strtod(t.c_str(), &end);
      if (end == t.c_str() || *end != '\0' || !std::isfinite(s.*field.member))
        throw std::runtime_error(path + ".samples: not a finite number: '" + t + "'");
    }
    out.push_back(s);
  }
  return out;
}

CellControl shear_control(CellControl c, const ShearOptions& o) {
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
  return c;
}

void check_shear_options(const ShearOptions& o) {
  // the paper's range is I = 1e-5 ... 0.56; beyond 1 the grains no longer form a dense flow
  if (!(o.I > 0) || !(o.I <= 1)) throw std::invalid_argument("--I must be in (0, 1] (the paper: 1e-5 ... 0.56)");
  if (!(o.strain > 0) || !std::isfinite(o.strain)) throw std::invalid_argument("--strain must be > 0");
  if (!(o.sample_strain >= 0) || !std::isfinite(o.sample_strain)) throw std::invalid_argument("--sample-strain must be >= 0");
  if (!(o.relax_time > 0) || !std::isfinite(o.relax_time)) throw std::invalid_argument("--relax-time must be > 0");
  if (!(o.max_rate > 0) || !std::isfinite(o.max_rate)) throw std::invalid_argument("--max-rate must be > 0");
  if (!(o.control_tol > 0)) throw std::invalid_argument("--control-tol must be > 0");
  if (!(o.checkpoint_strain >= 0) || !std::isfinite(o.checkpoint_strain))
    throw std::invalid_argument("--checkpoint-every must be >= 0");
  if (o.profile_slices < 0 || o.profile_slices > 100000) throw std::invalid_argument("--profiles must be in [0, 1e5]");
  if (o.force_bins < 0 || o.force_bins > 100000) throw std::invalid_argument("--force-distribution must be in [0, 1e5]");
  // averages with error bars need a steady state of many samples (the exact count, with dt, below)
  const double ss = o.sample_strain > 0 ? o.sample_strain : 1e-3;
  if (o.strain / ss < 20)
    throw std::invalid_argument("--strain " + std::to_string(o.strain) + " gives fewer than 20 samples at --sample-strain " +
                                std::to_string(ss) + ": at least 20 are needed (raise --strain or lower --sample-strain)");
}

ShearResult procedure_d(Engine& e, const ShearOptions& o, unsigned long long seed, std::vector<Sample> samples,
                        long start_step, const std::function<void(const ShearProgress&)>& progress, double wall_before) {
  check_shear_options(o);
  auto t0 = std::chrono::steady_clock::now();
  // the run's cost over every invocation: earlier ones (from the checkpoint) plus this one; NaN:
  // a checkpoint that did not keep it (the result then says wall_s_whole_run = false)
  const bool wall_known = wall_before >= 0 && std::isfinite(wall_before);
  if (!wall_known) wall_before = 0;
  auto wall_so_far = [&] { return wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  e.set_control(shear_control(e.control(), o));
  const double dt = e.options().dt;
  const long step0 = start_step >= 0 ? start_step : e.steps();
  if (step0 > e.steps()) throw std::runtime_error("checkpoint: the shear's start_step lies after the configuration's step count");
  // a run must be countable and its samples must fit in memory (18 doubles each)
  const double steps_wanted = o.strain / (o.I * dt);
  if (!(steps_wanted <= 1e13)) {
    char b[240];
    std::snprintf(b, sizeof b, "--strain %.3g at --I %.3g needs %.3g steps of dt = %.3g: more than 1e13 (years of computing); "
                  "check --I and --strain", o.strain, o.I, steps_wanted, dt);
    throw std::invalid_argument(b);
  }
  const long total = std::max<long>(1, std::lround(steps_wanted));
  const double ss = o.sample_strain > 0 ? o.sample_strain : 1e-3;
  if (o.strain / ss > 1e7)
    throw std::invalid_argument("--strain / --sample-strain gives more than 1e7 samples (1.4 GB): raise --sample-strain");
  const long every = std::max<long>(10, std::lround(ss / (o.I * dt)));
  // averages with error bars need a steady state of many samples: refuse a run too short for any
  if (total / every < 20)
    throw std::invalid_argument("--strain " + std::to_string(o.strain) + " gives " + std::to_string(total / every) +
                                " samples at --sample-strain " + std::to_string(ss) +
                                ": at least 20 are needed (raise --strain or lower --sample-strain)");
  if (!samples.empty() && static_cast<long>(samples.size()) != (e.steps() - step0) / every + 1)
    throw std::runtime_error("checkpoint: its " + std::to_string(samples.size()) + " samples do not match " +
                             std::to_string(e.steps() - step0) + " steps at this --I and --sample-strain " +
                             "(resume with the options the run was started with; with those, the configuration and its "
                             ".samples come from different checkpoints: a write interrupted between the two files)");
  const long ck_every =
      o.checkpoint_strain > 0 ? every * std::max<long>(1, std::lround(o.checkpoint_strain / (o.I * dt) / every)) : 0;
  // profiles and p(f) of the samples taken in this invocation (a resumed run starts them anew):
  // profiles[i] belongs to samples[first_own + i]
  std::vector<ProfileSample> profiles;
  std::vector<std::vector<double>> hists;
  const std::size_t first_own = samples.size();
  auto sample = [&](long step) {
    const long k = step - step0;
    if (static_cast<long>(samples.size()) != k / every) return;  // a resumed run has this one already
    std::vector<double> prof, hist;
    samples.push_back(take_sample(e, k * o.I * dt, o.profile_slices, &prof, o.force_bins, &hist));
    if (o.profile_slices > 0) profiles.push_back({k * o.I * dt, e.cell().L2, prof});
    if (o.force_bins > 0) hists.push_back(hist);
  };
  std::vector<StepObserver> obs{{every, true, sample}};
  if (ck_every > 0 && !o.checkpoint.empty())
    obs.push_back({ck_every, false, [&](long step) {
                     if (step - step0 < total) write_checkpoint(o.checkpoint, e, seed, samples, step0, o.I, wall_so_far());
                   }});
  StepRules rules;
  rules.origin = step0;
  rules.max_steps = total - (e.steps() - step0);
  const long entry_steps = e.steps();  // a resumed run: the ETA from this invocation's own pace
  if (progress)
    rules.progress = [&] {
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double frac = double(e.steps() - step0) / total;
      const double here = double(std::max(1L, e.steps() - entry_steps)), left = double(total - (e.steps() - step0));
      const Sample& q = samples.back();
      progress({frac * o.strain, o.strain, std::abs(q.s12) / q.s22, q.phi, q.z, el / here * left});
    };
  if (rules.max_steps > 0) {
    const DriveResult dr = drive(e, rules, obs);
    if (dr.reason == StopReason::Failure)
      throw std::runtime_error("procedure D: " + dr.message + ", strain " + std::to_string((e.steps() - step0) * o.I * dt));
    if (dr.reason == StopReason::Interrupted) {
      char b[120];
      std::snprintf(b, sizeof b, "procedure D stopped at strain %.4g of %.4g; ", (e.steps() - step0) * o.I * dt, o.strain);
      if (o.checkpoint.empty())
        throw Interrupted(interrupt_signal(), b + std::string("no checkpoint was asked for, so this run is lost (granular shear --checkpoint FILE keeps one)"));
      write_checkpoint(o.checkpoint, e, seed, samples, step0, o.I, wall_so_far());  // the state between two steps: exact
      throw Interrupted(interrupt_signal(), b + ("checkpoint '" + o.checkpoint + "' written: continue with --resume " +
                                                 o.checkpoint + " and the same --I, --strain and --sample-strain"));
    }
  } else if ((e.steps() - step0) % every == 0) {
    sample(e.steps());  // a checkpoint of a finished run: its last sample, if not taken yet
  }
  if (!o.checkpoint.empty()) write_checkpoint(o.checkpoint, e, seed, samples, step0, o.I, wall_so_far());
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
  ShearResult r;
  r.N = e.size();
  r.I = o.I;
  r.contact = e.contact();
  r.seed = seed;
  r.options = o;
  r.options.max_rate = std::max(o.max_rate, o.I);  // as applied
  r.strain_total = samples.back().strain;
  r.strain_transient = samples[d].strain;
  r.samples_steady = samples.size() - d;
  r.mu = series_stats(tail(mu));
  r.phi = series_stats(tail(phi));
  r.z = series_stats(tail(z));
  r.delta_e_norm = series_stats(tail(de));
  r.delta_e_norm.mean /= o.I * o.I;
  r.delta_e_norm.err /= o.I * o.I;
  r.blocking_plateau = r.mu.plateau && r.phi.plateau;
  // the control's own verdict: <sigma_22>/P against P, and the fluctuation the cell let through
  r.sigma22 = series_stats(tailf([](const Sample& q) { return q.s22; }));
  // |sigma_12| and its relative fluctuation (the kappa-independence check of Sec. III.F.1)
  r.sigma12_abs = series_stats(tailf([](const Sample& q) { return std::abs(q.s12); }));
  // a miss beyond the tolerance and beyond 3 blocking errors of the mean (a short run's
  // statistical scatter is not a control failure) - and, since large errors would let any mean
  // pass, within absolute bounds on the miss and on the fluctuation (kControlMiss, kControlFluct:
  // over the 160 validated sigma_22-controlled runs of docs/data the largest are 0.035 and 0.26; an
  // N = 64 pack at twice the default dt misses by 0.155 with 0.66: docs/reliability.md)
  const double e22 = std::isfinite(r.sigma22.err) ? r.sigma22.err : 0.0;
  const double miss = std::abs(r.sigma22.mean - 1.0);
  r.control_ok = o.fixed_volume || (miss <= o.control_tol + 3 * e22 && miss <= kControlMiss &&
                                    !(r.sigma22.rel_fluct > kControlFluct));
  r.sigma11_rel = mean(tailf([](const Sample& q) { return q.s11; })) - 1.0;
  r.sigma33_rel = mean(tailf([](const Sample& q) { return q.s33; })) - 1.0;
  r.F12 = mean(tailf([](const Sample& q) { return q.F12; }));
  r.F11_F22 = mean(tailf([](const Sample& q) { return q.F11_F22; }));
  r.F33 = mean(tailf([](const Sample& q) { return q.F33; }));
  r.F13 = mean(tailf([](const Sample& q) { return q.F13; }));
  r.F23 = mean(tailf([](const Sample& q) { return q.F23; }));
  // p0 of Sec. IV.A: grains carrying no force; the recursive (< 4 contacts) definition of procedure O
  // removes nearly every grain of a flowing state, and is reported separately
  r.rattler_fraction = mean(tailf([](const Sample& q) { return q.p0; }));
  r.rattler_fraction_recursive = mean(tailf([](const Sample& q) { return q.rattlers; }));
  const std::size_t own0 = d > first_own ? d - first_own : 0;  // first own sample of the steady state
  if (o.profile_slices > 0 && profiles.size() > own0) {
    r.velocity_profile.assign(o.profile_slices, 0.0);
    for (std::size_t i = own0; i < profiles.size(); ++i)
      for (int k = 0; k < o.profile_slices; ++k) r.velocity_profile[k] += profiles[i].v1[k] / (profiles.size() - own0);
  }
  if (o.force_bins > 0 && hists.size() > own0) {
    r.pf.assign(o.force_bins, 0.0);
    for (std::size_t i = own0; i < hists.size(); ++i)
      for (int k = 0; k < o.force_bins; ++k) r.pf[k] += hists[i][k] / (hists.size() - own0);
  }
  if (o.bond_order) { r.has_bond_order = true; r.bond = bond_order(e); }
  r.dt = dt;
  r.skin = e.options().skin;
  r.steps_per_sample = every;
  r.steps = e.steps() - step0;
  r.threads = e.options().threads;
  r.wall_s = wall_so_far();
  r.wall_s_whole_run = wall_known;
  r.samples = std::move(samples);
  r.profiles = std::move(profiles);
  return r;
}

}  // namespace fl::granular
