#include "granular/model/contact_memory.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace fl::granular {

std::vector<GrainId> sequential_ids(std::size_t n) {
  std::vector<GrainId> id(n);
  std::iota(id.begin(), id.end(), GrainId{0});
  return id;
}

void check_ids(const std::vector<GrainId>& id, std::size_t n) {
  if (id.size() != n)
    throw std::invalid_argument(std::to_string(id.size()) + " grain ids for " + std::to_string(n) + " grains");
  std::vector<GrainId> sorted(id);
  std::sort(sorted.begin(), sorted.end());
  if (!sorted.empty() && sorted.front() < 0)
    throw std::invalid_argument("grain id " + std::to_string(sorted.front()) + " is negative");
  const auto dup = std::adjacent_find(sorted.begin(), sorted.end());
  if (dup != sorted.end()) throw std::invalid_argument("grain id " + std::to_string(*dup) + " is given to two grains");
}

namespace {
struct PairKey {
  GrainId lo, hi;
  bool operator==(const PairKey&) const = default;
};
struct PairHash {
  std::size_t operator()(const PairKey& k) const {
    return std::hash<GrainId>()(k.lo) * 0x9E3779B97F4A7C15ull ^ std::hash<GrainId>()(k.hi);
  }
};
}  // namespace

ContactMemory remap(const ContactMemory& from, const std::vector<int>& owners, const std::vector<int>& neighbors,
                    const std::vector<GrainId>& id) {
  ContactMemory to;
  to.width = from.width;
  const std::size_t n = neighbors.size(), w = std::size_t(from.width);
  to.lo.resize(n);
  to.hi.resize(n);
  to.values.assign(n * w, 0.0);
  std::unordered_map<PairKey, std::size_t, PairHash> old;
  old.reserve(from.pairs());
  for (std::size_t k = 0; k < from.pairs(); ++k) old.emplace(PairKey{from.lo[k], from.hi[k]}, k);
  for (std::size_t k = 0; k < n; ++k) {
    const GrainId a = id[std::size_t(owners[k])], b = id[std::size_t(neighbors[k])];
    to.lo[k] = std::min(a, b);
    to.hi[k] = std::max(a, b);
    if (const auto it = old.find({to.lo[k], to.hi[k]}); it != old.end())
      std::copy_n(from.at(it->second), w, to.at(k));
  }
  return to;
}

ContactMemory nonzero_pairs(const ContactMemory& m) {
  ContactMemory out;
  out.width = m.width;
  for (std::size_t k = 0; k < m.pairs(); ++k) {
    const double* v = m.at(k);
    // +0 only: a -0 is kept, so that a restart has every bit
    if (std::all_of(v, v + m.width, [](double x) { return x == 0.0 && !std::signbit(x); })) continue;
    out.lo.push_back(m.lo[k]);
    out.hi.push_back(m.hi[k]);
    out.values.insert(out.values.end(), v, v + m.width);
  }
  return out;
}

}  // namespace fl::granular
