#include "granular/kernels/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "granular/model/contact_law.hpp"
#include "granular/simd/lanes.hpp"
#include "granular/simd/simd_target.hpp"

namespace fl::granular {

namespace {
#if defined(FL_MULTI_TARGET)
// A row's candidates q0 .. q1 eight at a time, the kept ones compressed into cand[kept ..] (one store
// of eight, so cand has 8 slots of room): the scalar scan's arithmetic, without fused multiply-adds,
// so the same list. Returns the new count.
FL_LANES_AVX512 std::size_t scan_avx512(const double* X, const double* Y, const double* Z, const int* items, int q0,
                                        int q1, int i, const Vec3& si, const LeesEdwardsCell& c, double rc2, int* cand,
                                        std::size_t kept) {
  using lanes::F64x8;
  const F64x8 sx = si.x, sy = si.y, sz = si.z;
  for (int q = q0; q < q1; q += 8) {
    const lanes::M8 live = lanes::first(q1 - q);
    const Separation<F64x8> r = separation(lanes::load(live, X + q) - sx, lanes::load(live, Y + q) - sy,
                                           lanes::load(live, Z + q) - sz, c);
    const lanes::M8 keep = lanes::greater_than(live & (r.d2 < rc2), items + q, i);  // near, and j > i
    lanes::compress_store(keep, items + q, cand + kept);
    kept += static_cast<std::size_t>(lanes::count(keep));
  }
  return kept;
}
#endif
}  // namespace

void NeighborList::build_brute(const std::vector<Vec3>& s, const LeesEdwardsCell& cell, double rc) {
  const int n = static_cast<int>(s.size());
  start_.assign(n + 1, 0);
  j_.clear();
  const double rc2 = rc * rc;
  for (int i = 0; i < n; ++i) {
    start_[i] = j_.size();
    for (int j = i + 1; j < n; ++j) {
      const Vec3 r = cell.min_image({s[j].x - s[i].x, s[j].y - s[i].y, s[j].z - s[i].z});
      if (squared_length(r.x, r.y, r.z) < rc2) j_.push_back(j);
    }
  }
  start_[n] = j_.size();
  i_.resize(j_.size());
  fill_owners(0, std::size_t(n));
  ++builds_;
}

void NeighborList::fill_owners(std::size_t i0, std::size_t i1) {
  for (std::size_t i = i0; i < i1; ++i)
    for (std::size_t k = start_[i]; k < start_[i + 1]; ++k) i_[k] = static_cast<int>(i);
}

void NeighborList::bin(const std::vector<Vec3>& s, const LeesEdwardsCell& cell, double rc, int parts) {
  const int n = static_cast<int>(s.size());
  // bins along each scaled axis, perpendicular width >= rc
  const double w1 = cell.L1 * cell.L2 / std::sqrt(cell.L2 * cell.L2 + cell.tilt * cell.tilt);
  const int nb[3] = {std::max(1, int(w1 / rc)), std::max(1, int(cell.L2 / rc)), std::max(1, int(cell.L3 / rc))};
  brute_ = nb[0] < 3 || nb[1] < 3 || nb[2] < 3;
  if (brute_) { build_brute(s, cell, rc); return; }
  s_ = &s;
  cell_ = cell;
  rc_ = rc;
  for (int a = 0; a < 3; ++a) nb_[a] = nb[a];
  const int nbins = nb[0] * nb[1] * nb[2];
  // a counting sort into bins: each bin's grains (and their positions) contiguous, so the rows'
  // candidate loops read memory in order instead of chasing a linked list
  bin_start_.assign(nbins + 1, 0);
  bin_of_.resize(n);
  bin_xyz_.resize(3 * static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    int bx = std::min(nb[0] - 1, int(wrap01(s[i].x) * nb[0]));
    int by = std::min(nb[1] - 1, int(wrap01(s[i].y) * nb[1]));
    int bz = std::min(nb[2] - 1, int(wrap01(s[i].z) * nb[2]));
    const int b = (bz * nb[1] + by) * nb[0] + bx;
    bin_of_[i] = b;
    bin_xyz_[3 * i] = bx; bin_xyz_[3 * i + 1] = by; bin_xyz_[3 * i + 2] = bz;
    ++bin_start_[b + 1];
  }
  for (int b = 0; b < nbins; ++b) bin_start_[b + 1] += bin_start_[b];
  bin_items_.resize(n);
  bin_x_.resize(n); bin_y_.resize(n); bin_z_.resize(n);
  std::vector<int> fill(bin_start_.begin(), bin_start_.end() - 1);
  for (int i = 0; i < n; ++i) {
    const int q = fill[bin_of_[i]]++;
    bin_items_[q] = i;
    bin_x_[q] = s[i].x; bin_y_[q] = s[i].y; bin_z_[q] = s[i].z;
  }
  start_.assign(n + 1, 0);
  part_j_.resize(parts);
}

void NeighborList::rows(int part) {
  if (brute_) return;
  const std::vector<Vec3>& s = *s_;
  const int n = static_cast<int>(s.size());
  const int parts = static_cast<int>(part_j_.size());
  // the part's rows in a vector of this thread's own (its buffer reused): the parts' vector headers
  // share a cache line, which every row's insert would otherwise pull from the other threads' cores
  std::vector<int> jl;
  jl.swap(part_j_[part]);
  jl.clear();
  const int i0 = static_cast<int>(static_cast<long>(n) * part / parts), i1 = static_cast<int>(static_cast<long>(n) * (part + 1) / parts);
  jl.reserve(static_cast<std::size_t>(i1 - i0) * 8);
  const int* nb = nb_;
  const double rc2 = rc_ * rc_;
  // a row's candidates are written without branching (the keep test is ~50 % j <= i and ~75 % out
  // of range among the rest: unpredictable) and kept by advancing the count; each row is sorted, so
  // the list does not depend on the order the bins are visited in
  std::vector<int> cand(64);
  // the periodic neighbour bin along each axis, c = -1 .. nb: a table instead of 39 integer
  // divisions per grain
  std::vector<int> wx(nb[0] + 2), wy(nb[1] + 2), wz(nb[2] + 2);
  for (int c = -1; c <= nb[0]; ++c) wx[c + 1] = (c + nb[0]) % nb[0];
  for (int c = -1; c <= nb[1]; ++c) wy[c + 1] = (c + nb[1]) % nb[1];
  for (int c = -1; c <= nb[2]; ++c) wz[c + 1] = (c + nb[2]) % nb[2];
  // the candidates in bins [q0, q1) of the binned order, each written and kept by advancing the count
#if defined(FL_MULTI_TARGET)
  const bool avx512 = target_ == SimdTarget::Avx512;
#endif
  auto scan = [&](int q0, int q1, int i, const Vec3& si, std::size_t& kept) {
    if (kept + std::size_t(q1 - q0) + 8 > cand.size()) cand.resize(2 * (kept + std::size_t(q1 - q0) + 8));
#if defined(FL_MULTI_TARGET)
    if (avx512) {
      kept = scan_avx512(bin_x_.data(), bin_y_.data(), bin_z_.data(), bin_items_.data(), q0, q1, i, si, cell_, rc2,
                         cand.data(), kept);
      return;
    }
#endif
    for (int q = q0; q < q1; ++q) {
      const int j = bin_items_[q];
      // the force loop's pair geometry (contact_law.hpp): |ds| < 1.5, positions wrapped every 500 steps
      const Separation<double> r = separation(bin_x_[q] - si.x, bin_y_[q] - si.y, bin_z_[q] - si.z, cell_);
      cand[kept] = j;
      kept += std::size_t((j > i) & (r.d2 < rc2));
    }
  };
  for (int i = i0; i < i1; ++i) {
    const std::size_t row0 = jl.size();
    const Vec3 si = s[i];
    std::size_t kept = 0;
    const int bx = bin_xyz_[3 * i], by = bin_xyz_[3 * i + 1], bz = bin_xyz_[3 * i + 2];
    for (int oz = -1; oz <= 1; ++oz) {
      const int cz = wz[bz + oz + 1];
      for (int oy = -1; oy <= 1; ++oy) {
        const int base = (cz * nb[1] + wy[by + oy + 1]) * nb[0];
        if (bx >= 1 && bx + 1 < nb[0]) {  // the three bins along x are consecutive: one range (fewer loop exits to mispredict)
          scan(bin_start_[base + bx - 1], bin_start_[base + bx + 2], i, si, kept);
        } else {
          for (int ox = -1; ox <= 1; ++ox) {
            const int bb = base + wx[bx + ox + 1];
            scan(bin_start_[bb], bin_start_[bb + 1], i, si, kept);
          }
        }
      }
    }
    jl.insert(jl.end(), cand.begin(), cand.begin() + static_cast<std::ptrdiff_t>(kept));
    std::sort(jl.begin() + static_cast<std::ptrdiff_t>(row0), jl.end());
    start_[i + 1] = jl.size() - row0;
  }
  jl.swap(part_j_[part]);
}

void NeighborList::assemble() {
  if (brute_) return;
  offsets();
  if (part_j_.size() == 1) {
    j_.swap(part_j_[0]);  // one part: the list is that part's rows (its old buffer is reused next time)
    i_.resize(j_.size());
    fill_owners(0, start_.size() - 1);
    return;
  }
  for (int p = 0; p < static_cast<int>(part_j_.size()); ++p) assemble_part(p);
}

void NeighborList::offsets() {
  if (brute_) return;
  const std::size_t n = start_.size() - 1;
  for (std::size_t i = 0; i < n; ++i) start_[i + 1] += start_[i];
  if (part_j_.size() > 1) { j_.resize(start_[n]); i_.resize(start_[n]); }
  s_ = nullptr;
  ++builds_;
}

void NeighborList::assemble_part(int part) {
  if (brute_) return;
  const std::size_t n = start_.size() - 1, parts = part_j_.size();
  const std::size_t i0 = n * std::size_t(part) / parts, i1 = n * std::size_t(part + 1) / parts;
  const std::vector<int>& jl = part_j_[part];
  std::copy(jl.begin(), jl.end(), j_.begin() + static_cast<std::ptrdiff_t>(start_[i0]));
  fill_owners(i0, i1);
}

}  // namespace fl::granular
