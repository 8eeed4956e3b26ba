#include "kernel/contact_blocks.hpp"

#include "kernel/parallel.hpp"
#include "kernel/prefix_sum.hpp"
#include "kernel/tuning.hpp"

#include <algorithm>

namespace mcdem {

ContactBlocks::ContactBlocks(std::size_t grain_count) {
  constexpr std::size_t aimed = tuning::contact_block_grains,
                        multiple = tuning::contact_block_multiple;
  // Below `multiple` blocks of half the aimed size the blocks keep that size: the threads then
  // have little to share, and smaller blocks would evaluate more pairs from both sides.
  if (grain_count < multiple * aimed / 2) {
    grains_ = aimed;
  } else {
    const std::size_t groups = std::max<std::size_t>(
        1, (grain_count + multiple * aimed / 2) / (multiple * aimed)); // the nearest whole number
    grains_ = (grain_count + groups * multiple - 1) / (groups * multiple);
  }
  count_ = grain_count == 0 ? 0 : (grain_count + grains_ - 1) / grains_;
}

// Counted, not searched: a binary search's comparisons mispredict on rows of eight.
PartnerRun run_evaluated_by_partners(const NeighborList& list, const ContactBlocks& blocks,
                                     std::size_t i) {
  const std::uint32_t row_begin = list.offsets[i], row_end = list.offsets[i + 1];
  const std::uint32_t* partners = list.partners.data();
  const auto first_in_block = static_cast<std::uint32_t>(blocks.start(i));
  const auto grain = static_cast<std::uint32_t>(i);
  std::uint32_t below_block = 0, below_grain = 0;
  for (std::uint32_t s = row_begin; s < row_end; ++s) {
    below_block += partners[s] < first_in_block;
    below_grain += partners[s] < grain;
  }
  return {row_begin + below_block, row_begin + below_grain};
}

AlignedVector<std::uint32_t> spring_offsets(const NeighborList& list) {
  const std::size_t n = list.size();
  const ContactBlocks blocks(n);
  AlignedVector<std::uint32_t> offsets(n + 1);
  offsets[0] = 0;
  parallel_for(n, [&](std::size_t i) {
    const PartnerRun skipped = run_evaluated_by_partners(list, blocks, i);
    offsets[i + 1] = list.offsets[i + 1] - list.offsets[i] - (skipped.last - skipped.first);
  });
  inclusive_scan_in_parallel(offsets);
  return offsets;
}

std::size_t spring_slot(const NeighborList& list, const AlignedVector<std::uint32_t>& offsets,
                        std::size_t i, std::uint32_t s) {
  const ContactBlocks blocks(list.size());
  const std::size_t j = list.partners[s];
  if (blocks.row(i).evaluated_by_partner(j)) return no_spring;
  const std::size_t position = s - list.offsets[i];
  if (j < blocks.start(i)) return offsets[i] + position;
  const PartnerRun skipped = run_evaluated_by_partners(list, blocks, i);
  return offsets[i] + position - (skipped.last - skipped.first);
}

ContactItems contact_items(const NeighborList& list, bool with_entries) {
  return contact_items(list, with_entries, spring_offsets(list));
}

ContactItems contact_items(const NeighborList& list, bool with_entries,
                           AlignedVector<std::uint32_t> offsets) {
  ContactItems items;
  items.offsets = std::move(offsets);
  const std::size_t count = items.offsets.back();
  items.grain.resize(count), items.partner.resize(count);
  if (with_entries) items.entry.resize(count);
  const ContactBlocks blocks(list.size());
  parallel_for(list.size(), [&](std::size_t i) {
    std::uint32_t k = items.offsets[i];
    for_each_slot_entry(list, blocks, i, [&](std::uint32_t s) {
      items.grain[k] = static_cast<std::uint32_t>(i), items.partner[k] = list.partners[s];
      if (with_entries) items.entry[k] = s;
      ++k;
    });
  });
  return items;
}

std::size_t ContactItems::bytes() const {
  return capacity_bytes(offsets) + capacity_bytes(grain) + capacity_bytes(partner) +
         capacity_bytes(entry);
}

} // namespace mcdem
