#pragma once
// What the contact loop keeps per neighbour-list entry between steps, allocated only for the
// effects a run uses: the Mindlin springs (friction), and the geometry, forces and induced sums
// of the multiple-contact model. Each side of a pair has its own copy, updated by the same
// canonical arithmetic, so no thread reads what another writes in the same stage. The classical
// loop evaluates a pair inside one block of grains once (kernel/contact_batch.hpp), so there
// only the lower grain's spring is current: read a pair's spring at that grain's entry.
#include "aligned_vector.hpp"
#include "effects.hpp"
#include "neighbor_list.hpp"
#include "vec3.hpp"

#include <cstdint>
#include <vector>

namespace mcdem {

struct MultiContactRows {
  AlignedVector<std::uint32_t> mirror;     // twin entry in the partner's row
  AlignedVector<Vec3> normal;              // from the row's grain towards its partner
  AlignedVector<double> overlap;           // δ_L
  AlignedVector<double> induced_sum;       // Σ_{k≠c} δ_{k→c} over the row's grain
  AlignedVector<double> effective_overlap; // δ_eff, last sweep
  AlignedVector<double> elastic_force;     // F_el(δ_eff), last sweep
  AlignedVector<double> wall_overlap;      // the same for wall entries
  AlignedVector<double> wall_induced_sum;
  AlignedVector<double> wall_effective_overlap;
  AlignedVector<double> wall_elastic_force;
};

struct ContactState {
  AlignedVector<Vec3> grain_springs; // aligned with NeighborList::partners, friction only
  AlignedVector<Vec3> wall_springs;  // aligned with NeighborList::walls, friction only
  AlignedVector<Vec3> wall_forces;   // on the grain from the wall, aligned with NeighborList::walls
  AlignedVector<std::uint32_t> grain_contacts; // per grain: touching grains, last evaluation
  AlignedVector<std::uint32_t> wall_contacts;  // per grain: touching walls, last evaluation
  MultiContactRows multi;

  // Sizes the arrays for a new list and carries every per-entry value of a pair that is in both
  // lists; new_to_old maps the new grain indices to those of the old list.
  void rebuild(const NeighborList& old_list, const NeighborList& new_list,
               const std::vector<std::uint32_t>& new_to_old, const EffectFlags& effects);
  std::size_t bytes() const;
};

} // namespace mcdem
