#include <Eigen/Sparse>
#include "profile.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace fl::slider {

namespace {
constexpr double kTwoPi = 2.0 * M_PI;

// Refine a maximum of f on [a, b] by golden-section search.
template <class F>
double golden_max(F f, double a, double b, double* fmax) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = f(c), fd = f(d);
  for (int i = 0; i < 200 && (b - a) > 1e-15 * (1 + std::abs(a)); ++i) {
    if (fc > fd) { b = d; d = c; fd = fc; c = b - g * (b - a); fc = f(c); }
    else { a = c; c = d; fc = fd; d = a + g * (b - a); fd = f(d); }
  }
  const double x = 0.5 * (a + b);
  if (fmax) *fmax = f(x);
  return x;
}

// Smooth profiles: one facet; the subclass supplies h, h', h'' on the whole line.
class SmoothProfile : public Profile {
public:
  double max_slope(double* x_at) const override {
    // coarse scan, then golden-section refinement around the best sample
    const int n = 4096;
    int best = 0;
    double bv = -1e300;
    for (int i = 0; i < n; ++i) {
      const double v = dh(0, lambda_ * i / n);
      if (v > bv) { bv = v; best = i; }
    }
    double m;
    const double x = golden_max([&](double xx) { return dh(0, xx); }, lambda_ * (best - 1) / n,
                                lambda_ * (best + 1) / n, &m);
    if (x_at) *x_at = std::fmod(x + lambda_, lambda_);
    return m;
  }
  double lowest_point() const override {
    const int n = 4096;
    int best = 0;
    double bv = 1e300;
    for (int i = 0; i < n; ++i) {
      const double v = h(0, lambda_ * i / n);
      if (v < bv) { bv = v; best = i; }
    }
    const double x = golden_max([&](double xx) { return -h(0, xx); }, lambda_ * (best - 1) / n,
                                lambda_ * (best + 1) / n, nullptr);
    return std::fmod(x + lambda_, lambda_);
  }
};

class SineProfile final : public SmoothProfile {
public:
  SineProfile(double H, double L) { H_ = H; lambda_ = L; }
  std::string name() const override { return "sine"; }
  double h(long, double x) const override { return 0.5 * H_ * std::sin(kTwoPi * x / lambda_); }
  double dh(long, double x) const override { return 0.5 * H_ * kTwoPi / lambda_ * std::cos(kTwoPi * x / lambda_); }
  double d2h(long, double x) const override {
    const double k = kTwoPi / lambda_;
    return -0.5 * H_ * k * k * std::sin(k * x);
  }
  double max_slope(double* x_at) const override {  // analytic: pi H / lambda at x = 0
    if (x_at) *x_at = 0.0;
    return M_PI * H_ / lambda_;
  }
  double lowest_point() const override { return 0.75 * lambda_; }
};

class FourierProfile final : public SmoothProfile {
public:
  FourierProfile(double H, double L, std::vector<Harmonic> hs) : hs_(std::move(hs)) {
    lambda_ = L;
    H_ = 1.0;
    scale_ = 1.0;
    // normalise to peak-to-peak H: find max and min of the raw sum
    double hmax = -1e300, hmin = 1e300;
    const int n = 8192;
    for (int i = 0; i < n; ++i) {
      const double v = raw(0, lambda_ * i / n);
      hmax = std::max(hmax, v); hmin = std::min(hmin, v);
    }
    double m;
    int imax = 0, imin = 0;
    for (int i = 0; i < n; ++i) {
      const double v = raw(0, lambda_ * i / n);
      if (v == hmax) imax = i;
      if (v == hmin) imin = i;
    }
    golden_max([&](double x) { return raw(0, x); }, lambda_ * (imax - 1) / n, lambda_ * (imax + 1) / n, &m);
    hmax = m;
    golden_max([&](double x) { return -raw(0, x); }, lambda_ * (imin - 1) / n, lambda_ * (imin + 1) / n, &m);
    hmin = -m;
    if (!(hmax - hmin > 0)) throw std::invalid_argument("fourier profile: the harmonics sum to a flat profile");
    scale_ = H / (hmax - hmin);
    H_ = H;
  }
  std::string name() const override { return "fourier"; }
  double h(long, double x) const override { return scale_ * raw(0, x); }
  double dh(long, double x) const override { return scale_ * raw(1, x); }
  double d2h(long, double x) const override { return scale_ * raw(2, x); }

private:
  double raw(int deriv, double x) const {
    double s = 0;
    for (const auto& hm : hs_) {
      const double k = kTwoPi * hm.n / lambda_, a = k * x + hm.phase;
      if (deriv == 0) s += hm.amplitude * std::sin(a);
      else if (deriv == 1) s += hm.amplitude * k * std::cos(a);
      else s -= hm.amplitude * k * k * std::sin(a);
    }
    return s;
  }
  std::vector<Harmonic> hs_;
  double scale_;
};

// Periodic cubic spline through (x_i, h_i), i = 0..n with h_n = h_0 (C2, periodic).
class TableProfile final : public SmoothProfile {
public:
  TableProfile(std::vector<double> x, std::vector<double> y) {
    const std::size_t n = x.size() - 1;  // intervals
    lambda_ = x[n] - x[0];
    x0_ = x[0];
    for (auto& xi : x) xi -= x0_;
    // mean height (of the spline, by Simpson on the data as a good approximation) removed below
    xs_ = x; ys_ = y;
    // periodic spline second derivatives M_i: a cyclic tridiagonal, symmetric positive definite
    // system, solved sparse (Eigen's LDLT: O(n), where a dense solve was O(n^3) - 18 s at 4001 points)
    std::vector<double> hgt(n);
    for (std::size_t i = 0; i < n; ++i) hgt[i] = x[i + 1] - x[i];
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(3 * n);
    Eigen::VectorXd b(n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t im = (i + n - 1) % n;
      const double hm = hgt[im], hp = hgt[i];
      const int r = static_cast<int>(i);
      t.emplace_back(r, static_cast<int>(im), hm / 6);
      t.emplace_back(r, r, (hm + hp) / 3);
      t.emplace_back(r, static_cast<int>((i + 1) % n), hp / 6);
      b[r] = (y[i + 1] - y[i]) / hp - (y[i] - y[im]) / hm;
    }
    Eigen::SparseMatrix<double> A(static_cast<int>(n), static_cast<int>(n));
    A.setFromTriplets(t.begin(), t.end());  // duplicates (n <= 2) are summed
    const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
    if (ldlt.info() != Eigen::Success) throw std::invalid_argument("table profile: the spline system is singular");
    const Eigen::VectorXd m = ldlt.solve(b);
    M_.assign(n + 1, 0.0);
    for (std::size_t i = 0; i < n; ++i) M_[i] = m[static_cast<int>(i)];
    M_[n] = M_[0];
    // mean (exact integral of the spline) and peak-to-peak
    double integral = 0;
    for (std::size_t i = 0; i < n; ++i)
      integral += 0.5 * hgt[i] * (ys_[i] + ys_[i + 1]) - hgt[i] * hgt[i] * hgt[i] / 24.0 * (M_[i] + M_[i + 1]);
    mean_ = integral / lambda_;
    double hmax = -1e300, hmin = 1e300;
    for (int i = 0; i < 20000; ++i) {
      const double v = eval(0, lambda_ * i / 20000.0);
      hmax = std::max(hmax, v); hmin = std::min(hmin, v);
    }
    H_ = hmax - hmin;
    if (!(H_ > 0)) throw std::invalid_argument("table profile: flat profile");
    xscale_ = 1; yscale_ = 1;
  }
  void rescale(double H, double L) {
    yscale_ = H / H_;
    xscale_ = L / lambda_;
    H_ = H;
    lambda_ = L;
  }
  std::string name() const override { return "table"; }
  double h(long, double x) const override { return yscale_ * (eval(0, x / xscale_) - mean_); }
  double dh(long, double x) const override { return yscale_ / xscale_ * eval(1, x / xscale_); }
  double d2h(long, double x) const override { return yscale_ / (xscale_ * xscale_) * eval(2, x / xscale_); }

private:
  double eval(int deriv, double x) const {
    const double L = xs_.back();
    double u = std::fmod(x, L);
    if (u < 0) u += L;
    std::size_t i = std::upper_bound(xs_.begin(), xs_.end(), u) - xs_.begin();
    i = std::clamp<std::size_t>(i, 1, xs_.size() - 1) - 1;
    const double hh = xs_[i + 1] - xs_[i], a = (xs_[i + 1] - u) / hh, b = (u - xs_[i]) / hh;
    const double Mi = M_[i], Mj = M_[i + 1];
    if (deriv == 0)
      return a * ys_[i] + b * ys_[i + 1] + ((a * a * a - a) * Mi + (b * b * b - b) * Mj) * hh * hh / 6.0;
    if (deriv == 1)
      return (ys_[i + 1] - ys_[i]) / hh - (3 * a * a - 1) / 6.0 * hh * Mi + (3 * b * b - 1) / 6.0 * hh * Mj;
    return a * Mi + b * Mj;
  }
  std::vector<double> xs_, ys_, M_;
  double x0_ = 0, mean_ = 0, xscale_ = 1, yscale_ = 1;
};

// Sawtooth: facet k = [k lambda, (k+1) lambda): h = -H/2 + H (x - k lambda)/lambda, then a drop.
class SawtoothProfile final : public Profile {
public:
  SawtoothProfile(double H, double L) { H_ = H; lambda_ = L; }
  std::string name() const override { return "sawtooth"; }
  long facet_of(double x) const override { return static_cast<long>(std::floor(x / lambda_)); }
  double facet_begin(long k) const override { return k * lambda_; }
  double facet_end(long k) const override { return (k + 1) * lambda_; }
  Corner corner_after(long) const override { return Corner::Drop; }
  double h(long k, double x) const override { return -0.5 * H_ + H_ * (x - k * lambda_) / lambda_; }
  double dh(long, double) const override { return H_ / lambda_; }
  double d2h(long, double) const override { return 0.0; }
  double max_slope(double* x_at) const override { if (x_at) *x_at = 0.5 * lambda_; return H_ / lambda_; }
  double lowest_point() const override { return 0.0; }
};

// Triangle with rise fraction r: facet 2j rises from -H/2 at j lambda to H/2 at (j + r) lambda,
// facet 2j+1 descends to -H/2 at (j + 1) lambda.
class TriangleProfile final : public Profile {
public:
  TriangleProfile(double H, double L, double r) : r_(r) { H_ = H; lambda_ = L; }
  std::string name() const override { return "triangle"; }
  long facet_of(double x) const override {
    const double j = std::floor(x / lambda_);
    const double u = x - j * lambda_;
    return 2 * static_cast<long>(j) + (u >= r_ * lambda_ ? 1 : 0);
  }
  double facet_begin(long k) const override {
    const long j = floor_div(k);
    return (k - 2 * j == 0) ? j * lambda_ : (j + r_) * lambda_;
  }
  double facet_end(long k) const override { return facet_begin(k + 1); }
  Corner corner_after(long k) const override { return (k - 2 * floor_div(k) == 0) ? Corner::Convex : Corner::Concave; }
  double h(long k, double x) const override { return -0.5 * H_ + dh(k, x) * (x - facet_begin(k)) + (rising(k) ? 0 : H_); }
  double dh(long k, double) const override { return rising(k) ? H_ / (r_ * lambda_) : -H_ / ((1 - r_) * lambda_); }
  double d2h(long, double) const override { return 0.0; }
  double max_slope(double* x_at) const override { if (x_at) *x_at = 0.5 * r_ * lambda_; return H_ / (r_ * lambda_); }
  double lowest_point() const override { return 0.0; }

private:
  static long floor_div(long k) { return k >= 0 ? k / 2 : -((1 - k) / 2); }
  bool rising(long k) const { return k - 2 * floor_div(k) == 0; }
  double r_;
};

}  // namespace

double Profile::max_slope(double* x_at) const {
  if (x_at) *x_at = 0;
  return 0;
}
double Profile::lowest_point() const { return 0; }

const std::vector<std::string>& profile_names() {
  static const std::vector<std::string> n{"sine", "sawtooth", "triangle", "fourier", "table"};
  return n;
}

std::vector<Harmonic> parse_harmonics(const std::string& text) {
  std::vector<Harmonic> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    Harmonic hm{0, 0, 0};
    char c1 = 0, c2 = 0;
    std::stringstream is(item);
    if (!(is >> hm.n >> c1 >> hm.amplitude) || c1 != ':')
      throw std::invalid_argument("--harmonics: expected n:amplitude[:phase], got '" + item + "'");
    if (is >> c2) {
      if (c2 != ':' || !(is >> hm.phase)) throw std::invalid_argument("--harmonics: bad phase in '" + item + "'");
    }
    std::string rest;
    if (is >> rest) throw std::invalid_argument("--harmonics: trailing text in '" + item + "'");
    if (hm.n < 1) throw std::invalid_argument("--harmonics: harmonic number must be >= 1 in '" + item + "'");
    if (!std::isfinite(hm.amplitude) || !std::isfinite(hm.phase))
      throw std::invalid_argument("--harmonics: non-finite value in '" + item + "'");
    out.push_back(hm);
  }
  if (out.empty()) throw std::invalid_argument("--harmonics: no harmonics given");
  return out;
}

std::unique_ptr<Profile> make_profile(const ProfileSpec& s) {
  if (s.kind != "table") {
    if (!(s.H > 0) || !std::isfinite(s.H)) throw std::invalid_argument("--H must be a positive number");
    if (!(s.lambda > 0) || !std::isfinite(s.lambda)) throw std::invalid_argument("--lambda must be a positive number");
  }
  if (s.kind == "sine") return std::make_unique<SineProfile>(s.H, s.lambda);
  if (s.kind == "sawtooth") return std::make_unique<SawtoothProfile>(s.H, s.lambda);
  if (s.kind == "triangle") {
    if (!(s.rise_fraction > 0 && s.rise_fraction < 1))
      throw std::invalid_argument("--rise-fraction must be in (0, 1)");
    return std::make_unique<TriangleProfile>(s.H, s.lambda, s.rise_fraction);
  }
  if (s.kind == "fourier") {
    if (s.harmonics.empty()) throw std::invalid_argument("fourier profile needs --harmonics n:amp[:phase],...");
    return std::make_unique<FourierProfile>(s.H, s.lambda, s.harmonics);
  }
  if (s.kind == "table") {
    if (s.table_file.empty()) throw std::invalid_argument("table profile needs --table FILE");
    std::ifstream f(s.table_file);
    if (!f) throw std::invalid_argument("cannot read table '" + s.table_file + "'");
    std::vector<double> x, y;
    std::string line;
    int lineno = 0;
    while (std::getline(f, line)) {
      ++lineno;
      auto p = line.find_first_not_of(" \t\r");
      if (p == std::string::npos || line[p] == '#') continue;
      std::replace(line.begin(), line.end(), ',', ' ');
      std::stringstream ls(line);
      double a, b;
      if (!(ls >> a >> b)) {
        if (x.empty() && lineno == 1) continue;  // header line
        throw std::invalid_argument("table '" + s.table_file + "' line " + std::to_string(lineno) + ": expected two numbers x,h, got '" + line + "'");
      }
      if (!std::isfinite(a) || !std::isfinite(b))
        throw std::invalid_argument("table '" + s.table_file + "' line " + std::to_string(lineno) + ": non-finite value");
      if (!x.empty() && !(a > x.back()))
        throw std::invalid_argument("table '" + s.table_file + "' line " + std::to_string(lineno) + ": x must increase");
      x.push_back(a); y.push_back(b);
    }
    if (x.size() < 4) throw std::invalid_argument("table '" + s.table_file + "': need at least 4 points (one period, last h = first h)");
    double hr = *std::max_element(y.begin(), y.end()) - *std::min_element(y.begin(), y.end());
    if (std::abs(y.back() - y.front()) > 1e-9 * std::max(1.0, hr))
      throw std::invalid_argument("table '" + s.table_file + "' is not periodic: h at the last x (" + std::to_string(y.back()) +
                                  ") differs from h at the first x (" + std::to_string(y.front()) + ")");
    y.back() = y.front();
    // a spline through points far closer than the period (or a period beyond 1e100) has slopes
    // that overflow: refused, with the line (found by fuzzing, tests/fuzz)
    const double period = x.back() - x.front();
    if (!(period < 1e100)) throw std::invalid_argument("table '" + s.table_file + "': its period x_last - x_first is not below 1e100");
    for (std::size_t i = 1; i < x.size(); ++i)
      if (!(x[i] - x[i - 1] >= 1e-9 * period))
        throw std::invalid_argument("table '" + s.table_file + "': point " + std::to_string(i + 1) +
                                    " lies within 1e-9 of the period of the one before (the spline's slopes are meaningless)");
    auto t = std::make_unique<TableProfile>(x, y);
    if (s.rescale_table) t->rescale(s.H, s.lambda);
    if (!std::isfinite(t->max_slope(nullptr)) || !std::isfinite(t->H()))
      throw std::invalid_argument("table '" + s.table_file + "': the spline's heights or slopes are not finite (values too large?)");
    return t;
  }
  std::string list;
  for (auto& n : profile_names()) list += (list.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown profile '" + s.kind + "' (choose one of: " + list + ")");
}

}  // namespace fl::slider
