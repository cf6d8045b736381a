#pragma once
// Grain identity and per-contact memory.
//
// The engine reorders its grains along the bins (cache locality), so an array index names a grain
// only between two sorts. A GrainId is the grain's own label: it follows the grain through sorts,
// restarts, .cfg files (v2), LAMMPS data files (the atom id, id + 1) and OVITO frames.
//
// A contact law with history (tangential friction: the spring xi_t of a Cundall-Strack / Mindlin
// contact) keeps `width` doubles per pair. They live in ContactMemory, aligned with the neighbour
// list's entries (entry k's values at values[k * width]: the force loop reads them by the entry it
// walks) and keyed by the two ids, so they survive list rebuilds and sorts (remap) and restarts (the
// .cfg's `contacts` section). Conventions:
//   - a pair's key is (lo, hi) = (min id, max id); vector values are oriented from lo to hi (a loop
//     that meets the pair as (i, j) with id_i > id_j reverses them);
//   - a pair keeps its memory while it is listed (within a + skin at a build); a law must treat a
//     pair out of contact as a new contact (the friction spring breaks when the contact opens), so
//     that which non-touching pairs a rebuilt list holds - a restart's list, a sort's - changes
//     nothing.
// A frictionless run keeps width 0 and pays nothing: no keys, no remap.
#include <cstdint>
#include <vector>

namespace fl::granular {

using GrainId = std::int64_t;

struct ContactMemory {
  int width = 0;                  // doubles per pair; 0: no memory kept
  std::vector<GrainId> lo, hi;    // per pair (per list entry inside the engine): its two ids, lo < hi
  std::vector<double> values;     // width per pair
  std::size_t pairs() const { return lo.size(); }
  double* at(std::size_t k) { return values.data() + k * std::size_t(width); }
  const double* at(std::size_t k) const { return values.data() + k * std::size_t(width); }
};

// Ids 0 .. n-1 (a fresh pack, or a file of format v1 whose grains are in id order).
std::vector<GrainId> sequential_ids(std::size_t n);
// Throws std::invalid_argument unless `id` holds n distinct ids >= 0.
void check_ids(const std::vector<GrainId>& id, std::size_t n);

// The memory `from` carried over to the pairs (i, j) of a new list - entry k is the pair of grains
// owners[k] and neighbors[k], whose ids are id[...] - : a pair found in `from` keeps its values, a
// new pair starts at zero, a pair no longer listed is dropped.
ContactMemory remap(const ContactMemory& from, const std::vector<int>& owners, const std::vector<int>& neighbors,
                    const std::vector<GrainId>& id);

// The pairs whose values are not all zero (what a restart file needs: a zero pair is a new one).
ContactMemory nonzero_pairs(const ContactMemory& m);

}  // namespace fl::granular
