#pragma once
// Verlet neighbour list with a skin (half list, i < j), built in O(N) by binning the scaled
// coordinates; bins are at least (a + skin) wide in perpendicular distance, so the 27 neighbouring
// bins contain every pair closer than the cutoff, in any sheared or compressed cell. The list is
// rebuilt when 2 x (largest peculiar displacement since the build) + (largest relative affine
// displacement of a pair at the cutoff since the build) exceeds the skin, or after a flip.
#include <cstddef>
#include <vector>

#include "lees_edwards_cell.hpp"

namespace fl::granular {

class NeighborList {
public:
  void build(const std::vector<Vec3>& s, const LeesEdwardsCell& cell, double cutoff);
  // Brute-force O(N^2) build (tests and tiny systems).
  void build_brute(const std::vector<Vec3>& s, const LeesEdwardsCell& cell, double cutoff);
  std::size_t pairs() const { return j_.size(); }
  const std::vector<std::size_t>& start() const { return start_; }
  const std::vector<int>& neighbors() const { return j_; }
  const std::vector<int>& owners() const { return i_; }  // the i of every entry (flattened pair loops)
  long builds() const { return builds_; }

private:
  void fill_owners();
  std::vector<std::size_t> start_;   // CSR: neighbours of i are j_[start_[i] .. start_[i+1])
  std::vector<int> j_, i_;
  std::vector<int> bin_head_, bin_next_, bin_of_;
  long builds_ = 0;
};

}  // namespace fl::granular
