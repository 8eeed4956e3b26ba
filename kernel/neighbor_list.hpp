#pragma once
// Verlet lists in CSR form, built from the cell grid: for every grain the full row of grains
// (both directions of each pair, sorted by index) and of walls that it can touch before the next
// rebuild. Each row is written only by its grain (count, scan, fill), so the build needs no
// atomics.
#include "kernel/aligned_vector.hpp"
#include "kernel/cell_grid.hpp"
#include "kernel/particles.hpp"
#include "kernel/walls.hpp"

#include <cstdint>
#include <vector>

namespace mcdem {

struct NeighborList {
  AlignedVector<std::uint32_t>
      offsets; // grain i's partners are partners[offsets[i] .. offsets[i+1])
  AlignedVector<std::uint32_t> partners;
  AlignedVector<std::uint32_t> wall_offsets;
  AlignedVector<std::uint32_t> walls;
  // Periodic cells only: 1 for a grain with a partner through a face (whose separation the
  // nearest image shifts). The loops take the others without the shift, which changes nothing
  // for them: until the next rebuild their separations stay far below half the cell.
  AlignedVector<std::uint8_t> across;

  std::size_t size() const { return offsets.empty() ? 0 : offsets.size() - 1; }
  std::size_t bytes() const;
  // Row i's first entry towards a higher grain (a row is sorted): counted, not searched, since
  // a binary search's comparisons mispredict on rows of eight. run_evaluated_by_partners counts
  // the same beside the run's start, but needs the row's block: the contact history's release,
  // which needs only this, measured 2–3 % slower through it (contact_history_carry, 10⁵ grains).
  std::uint32_t first_upper_entry(std::size_t i) const {
    const std::uint32_t row_begin = offsets[i], row_end = offsets[i + 1];
    const auto grain = static_cast<std::uint32_t>(i);
    std::uint32_t below = 0;
    for (std::uint32_t s = row_begin; s < row_end; ++s)
      below += partners[s] < grain;
    return row_begin + below;
  }
};

// Pairs are kept while r_i + r_j − |x_j − x_i| > −margin, walls while r_i − h > −margin; in a
// periodic cell x_j − x_i is the nearest image's separation. A cell at least twice the reach
// across leaves each pair one image within reach, so a row holds each partner once.
NeighborList build_neighbor_list(const Particles& particles, const std::vector<Wall>& walls,
                                 double margin, CellGrid& grid, const Domain& domain = {});

// Sets list.across from the positions (after a restore, which keeps the rows only).
void mark_rows_across(NeighborList& list, const Particles& particles, const Domain& domain);

// For a grain row entry, the index of the twin entry in the partner's row.
AlignedVector<std::uint32_t> mirror_entries(const NeighborList& list);

} // namespace mcdem
