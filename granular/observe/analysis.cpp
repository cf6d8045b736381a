#include "granular/observe/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

namespace fl::granular {

PackingStats analyze(const Engine& e) { return analyze(e, e.contacts()); }

PackingStats analyze(const Engine& e, const std::vector<Engine::ContactRecord>& cs) {
  PackingStats st;
  const std::size_t n = e.size();
  st.N = n;
  std::vector<int> deg(n, 0);
  std::size_t carrying = 0;
  double fsum = 0;
  for (const auto& c : cs) {
    if (c.force <= 0) continue;  // force-carrying contacts only
    ++deg[c.i]; ++deg[c.j]; ++carrying;
    fsum += c.force;
  }
  st.contacts = carrying;
  st.mean_force = carrying ? fsum / carrying : 0.0;
  {
    std::size_t zero = 0;
    for (int dgi : deg) zero += dgi == 0 ? 1 : 0;
    st.no_contact_fraction = double(zero) / n;
  }
  // recursive removal of grains with fewer than 4 force-carrying contacts (queue, O(contacts))
  std::vector<std::vector<int>> adj(n);
  for (const auto& c : cs)
    if (c.force > 0) { adj[c.i].push_back(c.j); adj[c.j].push_back(c.i); }
  std::vector<char> rat(n, 0);
  std::vector<int> queue;
  for (std::size_t i = 0; i < n; ++i)
    if (deg[i] < 4) { rat[i] = 1; queue.push_back(static_cast<int>(i)); }
  while (!queue.empty()) {
    const int i = queue.back();
    queue.pop_back();
    for (int j : adj[i]) {
      if (rat[j]) continue;
      if (--deg[j] < 4) { rat[j] = 1; queue.push_back(j); }
    }
  }
  for (const auto& c : cs)
    if (c.force > 0 && !rat[c.i] && !rat[c.j]) ++st.backbone_contacts;
  for (char r : rat) st.rattlers += r ? 1 : 0;
  st.is_rattler = rat;
  st.phi = e.solid_fraction();
  st.z = 2.0 * carrying / n;
  const std::size_t nb = n - st.rattlers;
  st.z_backbone = nb ? 2.0 * st.backbone_contacts / nb : 0.0;
  st.rattler_fraction = double(st.rattlers) / n;
  st.max_force_residual = e.max_force_residual();
  st.kinetic_energy_per_grain = e.kinetic_energy() / n;
  st.sigma = e.compute_stress(cs, &st.sigma_contact);
  st.pressure = st.sigma.trace() / 3.0;
  return st;
}

Fabric fabric(const std::vector<Engine::ContactRecord>& contacts) {
  Fabric fb;
  double fsum = 0;
  for (const auto& c : contacts) {
    if (c.force <= 0) continue;
    Eigen::Vector3d n(c.n.x, c.n.y, c.n.z);
    fb.F += n * n.transpose();
    ++fb.contacts;
    fsum += c.force;
  }
  if (fb.contacts) {
    fb.F /= double(fb.contacts);
    fb.mean_force = fsum / fb.contacts;
  }
  return fb;
}

std::vector<double> force_distribution(const std::vector<Engine::ContactRecord>& contacts, int bins, double fmax) {
  std::vector<double> h(std::max(bins, 0), 0.0);
  const Fabric fb = fabric(contacts);
  if (bins <= 0 || fb.contacts == 0) return h;
  const double w = fmax / bins;
  for (const auto& c : contacts) {
    if (c.force <= 0) continue;
    const int b = int(c.force / fb.mean_force / w);
    if (b < bins) h[b] += 1.0 / (fb.contacts * w);
  }
  return h;
}

}  // namespace fl::granular

namespace fl::granular {

BondOrder bond_order(const Engine& e, double rc) {
  const std::size_t n = e.size();
  NeighborList nl;
  nl.build(e.scaled(), e.cell(), rc);
  const int L[2] = {4, 6};
  std::vector<std::vector<std::complex<double>>> q(n, std::vector<std::complex<double>>(4 + 1 + 6 + 1, 0.0));
  std::vector<int> nb(n, 0);
  const auto& start = nl.start();
  const auto& jj = nl.neighbors();
  auto add = [&](std::size_t i, const Vec3& r) {
    const double d = std::sqrt(r.x * r.x + r.y * r.y + r.z * r.z);
    const double theta = std::acos(std::clamp(r.z / d, -1.0, 1.0)), phi = std::atan2(r.y, r.x);
    int off = 0;
    for (int l : L) {
      for (int m = 0; m <= l; ++m) q[i][off + m] += std::sph_legendre(l, m, theta) * std::polar(1.0, m * phi);
      off += l + 1;
    }
    ++nb[i];
  };
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = start[i]; k < start[i + 1]; ++k) {
      const int j = jj[k];
      const Vec3& a = e.scaled()[i];
      const Vec3& b = e.scaled()[j];
      const Vec3 r = e.cell().min_image({b.x - a.x, b.y - a.y, b.z - a.z});
      add(i, r);
      add(j, {-r.x, -r.y, -r.z});
    }
  BondOrder bo;
  bo.Q4.assign(n, 0.0);
  bo.Q6.assign(n, 0.0);
  std::size_t fcc = 0, hcp = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (nb[i] == 0) continue;
    int off = 0;
    double Q[2];
    for (int a = 0; a < 2; ++a) {
      const int l = L[a];
      double s = std::norm(q[i][off]);
      for (int m = 1; m <= l; ++m) s += 2 * std::norm(q[i][off + m]);  // |q_{l,-m}| = |q_{l,m}|
      Q[a] = std::sqrt(4 * M_PI / (2 * l + 1) * s) / nb[i];
      off += l + 1;
    }
    bo.Q4[i] = Q[0];
    bo.Q6[i] = Q[1];
    if (std::abs(Q[0] - 0.191) < 0.05 && std::abs(Q[1] - 0.574) < 0.05) ++fcc;
    else if (std::abs(Q[0] - 0.097) < 0.05 && std::abs(Q[1] - 0.485) < 0.05) ++hcp;
    bo.mean_Q4 += Q[0] / n;
    bo.mean_Q6 += Q[1] / n;
  }
  bo.fcc_fraction = double(fcc) / n;
  bo.hcp_fraction = double(hcp) / n;
  return bo;
}

json bond_order_summary(const BondOrder& bo) {
  return {{"Q4", bo.mean_Q4}, {"Q6", bo.mean_Q6}, {"fcc_fraction", bo.fcc_fraction},
          {"hcp_fraction", bo.hcp_fraction}, {"ordered", bo.ordered()}};
}

}  // namespace fl::granular
