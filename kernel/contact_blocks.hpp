#pragma once
// The blocks of the classical contact loop (kernel/contact_batch.hpp): grains cut by index into
// runs of contact_block_grains. A pair inside a block is evaluated once, at the lower grain's
// row entry, for both grains; a pair across blocks by each side. So only the evaluated entries
// keep a Mindlin spring, and the springs of grain i are the slots
// spring_offsets[i] .. spring_offsets[i+1], one per evaluated entry of its row, in row order. The
// cut depends on the grain index only, never on the thread count.
#include "kernel/aligned_vector.hpp"
#include "kernel/neighbor_list.hpp"

#include "kernel/tuning.hpp"

#include <cstddef>
#include <cstdint>
#include <limits>

namespace mcdem {

inline constexpr std::size_t contact_block_grains = tuning::contact_block_grains;

inline std::size_t block_start(std::size_t grain) {
  return grain - grain % contact_block_grains;
}

// Row i's entry of partner j is evaluated at j's entry instead: same block, j the lower.
inline bool evaluated_by_partner(std::size_t i, std::size_t j) {
  return j < i && j >= block_start(i);
}

// Row i's entries evaluated by their partners: those of partners in [block_start(i), i), the
// entries [first, last) of the sorted row. The row's other entries are its grain's slots, in order.
struct PartnerRun {
  std::uint32_t first, last;
};
PartnerRun run_evaluated_by_partners(const NeighborList& list, std::size_t i);

// Calls visit(s) for each entry s of row i that its grain evaluates, in row order: one per slot.
template <class Visit>
void for_each_slot_entry(const NeighborList& list, std::size_t i, Visit&& visit) {
  const PartnerRun skipped = run_evaluated_by_partners(list, i);
  for (std::uint32_t s = list.offsets[i]; s < skipped.first; ++s)
    visit(s);
  for (std::uint32_t s = skipped.last; s < list.offsets[i + 1]; ++s)
    visit(s);
}

AlignedVector<std::uint32_t> spring_offsets(const NeighborList& list);

inline constexpr std::size_t no_spring = std::numeric_limits<std::size_t>::max();

// The slot of row i's entry s in that layout, or no_spring for an entry evaluated by its partner.
std::size_t spring_slot(const NeighborList& list, const AlignedVector<std::uint32_t>& offsets,
                        std::size_t i, std::uint32_t s);

// The entries the contact loop evaluates, one item per slot of that layout: made with each
// neighbour list, so that a step reads them instead of sorting its rows again.
struct ContactItems {
  AlignedVector<std::uint32_t> offsets; // grain i's items are offsets[i] .. offsets[i+1]
  AlignedVector<std::uint32_t> grain, partner;
  AlignedVector<std::uint32_t> entry; // the row entry, for the multiple-contact model's rows
  std::size_t bytes() const;
};

ContactItems contact_items(const NeighborList& list, bool with_entries);
// The same, given spring_offsets(list).
ContactItems contact_items(const NeighborList& list, bool with_entries,
                           AlignedVector<std::uint32_t> offsets);

} // namespace mcdem
