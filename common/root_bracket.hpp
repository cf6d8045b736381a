#pragma once
// Bracketed scalar root finding (Illinois variant of regula falsi, Dowell & Jarratt 1971):
// superlinear convergence, never leaves the bracket. Used to locate events inside a fixed step.
#include <cmath>
#include <functional>

namespace fl {

struct Bracket {
  double lo, hi;    // f(lo) and f(hi) have opposite signs (or f(hi) == 0)
  int iterations;
};

// Shrink [lo, hi] until hi - lo <= tol. flo, fhi: f at the ends (opposite signs).
inline Bracket illinois(const std::function<double(double)>& f, double lo, double hi, double flo,
                        double fhi, double tol, int max_iter = 200) {
  int side = 0, it = 0;
  while (hi - lo > tol && it < max_iter) {
    ++it;
    double x = (lo * fhi - hi * flo) / (fhi - flo);
    if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);  // guard against round-off / degenerate secant
    // keep a bisection fallback when the secant stalls near an end
    if (x - lo < 1e-3 * (hi - lo) || hi - x < 1e-3 * (hi - lo)) {
      if (it % 3 == 0) x = 0.5 * (lo + hi);
    }
    double fx = f(x);
    if (fx == 0.0) { hi = x; fhi = 0.0; lo = std::nextafter(x, lo); break; }
    if ((fx < 0) == (fhi < 0)) {
      hi = x; fhi = fx;
      if (side == +1) flo *= 0.5;
      side = +1;
    } else {
      lo = x; flo = fx;
      if (side == -1) fhi *= 0.5;
      side = -1;
    }
  }
  return {lo, hi, it};
}

}  // namespace fl
