#pragma once
// Verlet neighbour list with a skin (half list, i < j), built in O(N) by binning the scaled
// coordinates; bins are at least (a + skin) wide in perpendicular distance, so the 27 neighbouring
// bins contain every pair closer than the cutoff, in any sheared or compressed cell. The list is
// rebuilt when 2 x (largest peculiar displacement since the build) + (largest relative affine
// displacement of a pair at the cutoff since the build) exceeds the skin, or after a flip.
#include <cstddef>
#include <vector>

#include "granular/model/lees_edwards_cell.hpp"
#include "granular/simd/simd_target.hpp"

namespace fl::granular {

class NeighborList {
public:
  // the instruction set of the candidate scan (the same list on every one)
  void use(SimdTarget t) { target_ = t; }
  void build(const std::vector<Vec3>& s, const LeesEdwardsCell& cell, double cutoff) {
    bin(s, cell, cutoff, 1);
    rows(0);
    assemble();
  }
  // The same build in stages for a thread team (the list is the same, bit for bit, for any number
  // of parts): bin() on one thread; rows(p) on each thread p < parts for its grains
  // [p n / parts, (p + 1) n / parts); once every part is done, assemble() on one thread, or
  // offsets() on one thread and then assemble_part(p) on each. s must stay unchanged until the
  // list is assembled.
  void bin(const std::vector<Vec3>& s, const LeesEdwardsCell& cell, double cutoff, int parts);
  void rows(int part);
  void assemble();
  void offsets();                // the rows' offsets (start() is final after it)
  void assemble_part(int part);  // part's rows and their owners copied into the list
  // Brute-force O(N^2) build (tests and tiny systems).
  void build_brute(const std::vector<Vec3>& s, const LeesEdwardsCell& cell, double cutoff);
  std::size_t pairs() const { return j_.size(); }
  const std::vector<std::size_t>& start() const { return start_; }
  const std::vector<int>& neighbors() const { return j_; }
  const std::vector<int>& owners() const { return i_; }  // the i of every entry (flattened pair loops)
  long builds() const { return builds_; }

private:
  void fill_owners(std::size_t i0, std::size_t i1);  // i_ of rows [i0, i1)
  std::vector<std::size_t> start_;   // CSR: neighbours of i are j_[start_[i] .. start_[i+1])
  std::vector<int> j_, i_;
  std::vector<int> bin_start_, bin_items_, bin_of_;  // bin b holds bin_items_[bin_start_[b] .. bin_start_[b+1])
  std::vector<double> bin_x_, bin_y_, bin_z_;         // their positions, in the same order (arrays: the AVX-512 scan's loads)
  std::vector<int> bin_xyz_;                          // grain i's bin coordinates (3 i .. 3 i + 2)
  // between bin() and assemble(): the binned positions and each part's rows (start_[i + 1] holds
  // the length of row i until assemble() turns the lengths into offsets)
  const std::vector<Vec3>* s_ = nullptr;
  LeesEdwardsCell cell_{};
  double rc_ = 0;
  int nb_[3] = {0, 0, 0};
  bool brute_ = false;  // fewer than 3 bins along an axis: bin() built the list by brute force
  std::vector<std::vector<int>> part_j_;
  long builds_ = 0;
  SimdTarget target_ = SimdTarget::Baseline;
};

}  // namespace fl::granular
