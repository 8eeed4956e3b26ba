#pragma once
// The blocks of the classical contact loop (kernel/contact_batch.hpp): grains cut by index into
// runs of consecutive grains. A pair inside a block is evaluated once, at the lower grain's row
// entry, for both grains; a pair across blocks by each side. So only the evaluated entries keep a
// Mindlin spring, and the springs of grain i are the slots spring_offsets[i] ..
// spring_offsets[i+1], one per evaluated entry of its row, in row order. The cut depends on the
// grain count only, never on the thread count.
#include "kernel/aligned_vector.hpp"
#include "kernel/neighbor_list.hpp"

#include <cstddef>
#include <cstdint>
#include <limits>

namespace mcdem {

// The cut of a run's grains into blocks: about tuning::contact_block_grains each, and a count
// that is a multiple of tuning::contact_block_multiple once there are that many, so that the
// threads of a static schedule get equal shares. Blocks are of one size (the last one short), so
// a grain's block is a division; then the count is an exact multiple up to contact_block_grains²
// grains (4 million), and past that is within a block of one among thousands.
class ContactBlocks {
public:
  explicit ContactBlocks(std::size_t grain_count);
  std::size_t grains() const { return grains_; } // per block; the last may have fewer
  std::size_t count() const { return count_; }
  // In 32 bits, which grain indices fit (the neighbour rows hold them so): the narrower
  // division is the faster one on many cores.
  std::size_t index(std::size_t grain) const {
    return static_cast<std::uint32_t>(grain) / static_cast<std::uint32_t>(grains_);
  }
  std::size_t start(std::size_t grain) const { return index(grain) * grains_; }
  // Row i's entry of partner j is evaluated at j's entry instead: same block, j the lower.
  struct Row {
    std::size_t grain, block_start;
    bool evaluated_by_partner(std::size_t j) const { return j < grain && j >= block_start; }
  };
  // Made once for a row's loop, so that the loop divides once: a local copy, which the loop's
  // stores cannot be taken to change (a division per entry made the contact history's carry
  // measurably slower).
  Row row(std::size_t i) const { return {i, start(i)}; }

private:
  std::size_t grains_, count_;
};

// Row i's entries evaluated by their partners: those of partners in [blocks.start(i), i), the
// entries [first, last) of the sorted row. The row's other entries are its grain's slots, in order.
struct PartnerRun {
  std::uint32_t first, last;
};
PartnerRun run_evaluated_by_partners(const NeighborList& list, const ContactBlocks& blocks,
                                     std::size_t i);

// Calls visit(s) for each entry s of row i that its grain evaluates, in row order: one per slot.
template <class Visit>
void for_each_slot_entry(const NeighborList& list, const ContactBlocks& blocks, std::size_t i,
                         Visit&& visit) {
  const PartnerRun skipped = run_evaluated_by_partners(list, blocks, i);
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
