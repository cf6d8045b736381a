#pragma once
// Periodic surface profiles y = h(x) of the slider toy model (paper Sec. III.E, Fig. 11;
// docs/slider.md, Methods). Peak-to-peak height H, wavelength lambda, mean height 0.
//
// A profile is a sequence of *facets*: smooth pieces joined at corners. Smooth profiles (sine,
// fourier, table) have a single facet covering the whole line. Piecewise-linear ones (sawtooth,
// triangle) have one or two facets per period; facet k is evaluated by its own formula extended
// beyond its ends, so that the equations of motion stay smooth inside a mode and corners are
// events (located by the integrator), never discontinuities inside a step.
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace fl::slider {

enum class Corner {
  None,     // smooth join (or no corner)
  Convex,   // crest: the object flies off when it passes it
  Concave,  // valley: plastic impact onto the next facet
  Drop      // vertical drop: flies off forwards; a frictionless wall when met backwards
};

struct Harmonic { int n; double amplitude; double phase; };  // amplitude * sin(2 pi n x / lambda + phase)

class Profile {
public:
  virtual ~Profile() = default;
  virtual std::string name() const = 0;
  double H() const { return H_; }
  double lambda() const { return lambda_; }

  // Facet index containing x (for x exactly on a corner, the facet that starts there).
  virtual long facet_of(double x) const { (void)x; return 0; }
  // Ends of facet k (+-infinity for a single-facet profile).
  virtual double facet_begin(long k) const { (void)k; return -std::numeric_limits<double>::infinity(); }
  virtual double facet_end(long k) const { (void)k; return std::numeric_limits<double>::infinity(); }
  // The corner between facet k and facet k + 1.
  virtual Corner corner_after(long k) const { (void)k; return Corner::None; }
  // h, h', h'' of facet k at x (extended beyond the facet's ends).
  virtual double h(long k, double x) const = 0;
  virtual double dh(long k, double x) const = 0;
  virtual double d2h(long k, double x) const = 0;
  bool piecewise() const { return std::isfinite(facet_end(0)); }

  // Convenience: evaluate on the facet containing x.
  double h(double x) const { return h(facet_of(x), x); }
  double dh(double x) const { return dh(facet_of(x), x); }

  // Maximum slope max h'(x) (= static friction mu_S, spec) and where it is reached in [0, lambda).
  virtual double max_slope(double* x_at = nullptr) const;
  // A lowest point of the profile in [0, lambda) (the isotropic "equilibrium" O of Fig. 11).
  virtual double lowest_point() const;

protected:
  double H_ = 0, lambda_ = 1;
};

// Factory. kind: sine | sawtooth | triangle | fourier | table. Throws std::invalid_argument with a
// one-line message for bad parameters (H <= 0, r outside (0, 1), malformed harmonics or table).
struct ProfileSpec {
  std::string kind = "sine";
  double H = 0.1, lambda = 1.0;
  double rise_fraction = 0.5;       // triangle
  std::vector<Harmonic> harmonics;  // fourier (normalised to peak-to-peak H)
  std::string table_file;           // table: CSV of x,h over one period, first and last h equal
  bool rescale_table = false;       // table: rescale to H and lambda instead of keeping the file's
};
std::unique_ptr<Profile> make_profile(const ProfileSpec& spec);
std::vector<Harmonic> parse_harmonics(const std::string& text);  // "n:amp[:phase],..."
const std::vector<std::string>& profile_names();

}  // namespace fl::slider
