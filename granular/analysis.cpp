#include "analysis.hpp"

namespace fl::granular {

PackingStats analyze(const Engine& e) {
  PackingStats st;
  const std::size_t n = e.size();
  st.N = n;
  const auto cs = e.contacts();
  std::vector<int> deg(n, 0);
  std::vector<char> alive;
  std::size_t carrying = 0;
  double fsum = 0;
  for (const auto& c : cs) {
    if (c.force <= 0) continue;  // force-carrying contacts only
    ++deg[c.i]; ++deg[c.j]; ++carrying;
    fsum += c.force;
  }
  st.contacts = carrying;
  st.mean_force = carrying ? fsum / carrying : 0.0;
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
  st.sigma = e.compute_stress(&st.sigma_contact);
  st.pressure = st.sigma.trace() / 3.0;
  return st;
}

}  // namespace fl::granular
