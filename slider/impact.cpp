#include "impact.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace fl::slider {

ImpactResult resolve_impact(double M, double vx, double vy, std::vector<Contact>& c) {
  const int n = static_cast<int>(c.size());
  ImpactResult r;
  std::vector<double> u0(n);
  for (int i = 0; i < n; ++i) u0[i] = c[i].nx * (vx - c[i].wx) + c[i].ny * vy;
  const double tol = 1e-12 * (std::abs(vx) + std::abs(vy) + 1e-300) + 1e-15;
  // Enumerate active sets, smallest first (a plastic impact has a unique post-impact velocity).
  for (int size = 0; size <= n && !r.solved; ++size) {
    for (int mask = 0; mask < (1 << n); ++mask) {
      if (__builtin_popcount(mask) != size) continue;
      std::vector<int> act;
      for (int i = 0; i < n; ++i) if (mask & (1 << i)) act.push_back(i);
      const int m = static_cast<int>(act.size());
      Eigen::VectorXd P = Eigen::VectorXd::Zero(m);
      if (m) {
        Eigen::MatrixXd A(m, m);
        Eigen::VectorXd b(m);
        for (int a = 0; a < m; ++a) {
          const Contact& ca = c[act[a]];
          for (int bb = 0; bb < m; ++bb) {
            const Contact& cb = c[act[bb]];
            A(a, bb) = (ca.nx * cb.nx + ca.ny * cb.ny) / M;
          }
          b(a) = -(1.0 + ca.e) * u0[act[a]];
        }
        P = A.completeOrthogonalDecomposition().solve(b);
        if ((A * P - b).norm() > 1e-9 * (b.norm() + 1e-300)) continue;  // inconsistent set
      }
      bool ok = true;
      for (int a = 0; a < m; ++a) if (P(a) < -tol * M) ok = false;
      double wx = vx, wy = vy;
      for (int a = 0; a < m; ++a) { wx += P(a) * c[act[a]].nx / M; wy += P(a) * c[act[a]].ny / M; }
      for (int i = 0; i < n && ok; ++i) {
        const double u = c[i].nx * (wx - c[i].wx) + c[i].ny * wy;
        if (u + c[i].e * u0[i] < -tol) ok = false;
      }
      if (!ok) continue;
      for (auto& ci : c) ci.impulse = 0;
      for (int a = 0; a < m; ++a) c[act[a]].impulse = std::max(0.0, P(a));
      for (int i = 0; i < n; ++i) c[i].u_after = c[i].nx * (wx - c[i].wx) + c[i].ny * wy;
      r.vx = wx; r.vy = wy; r.solved = true;
      break;
    }
  }
  return r;
}

}  // namespace fl::slider
