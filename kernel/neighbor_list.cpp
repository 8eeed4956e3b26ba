#include "kernel/neighbor_list.hpp"

#include "kernel/first_touch.hpp"
#include "kernel/parallel.hpp"
#include "kernel/prefix_sum.hpp"
#include "kernel/tuning.hpp"

#include <algorithm>

namespace mcdem {

std::size_t NeighborList::bytes() const {
  return capacity_bytes(offsets) + capacity_bytes(partners) + capacity_bytes(wall_offsets) +
         capacity_bytes(walls) + capacity_bytes(across);
}

namespace {
double largest_radius(const Particles& particles) {
  return parallel_max(particles.size(), [&](std::size_t i) { return particles.radius[i]; });
}

// Copies of the coordinates and radii in the grid's order, where a cell's stencil is a few
// contiguous pieces to copy (docs/performance.md, "Choices in the neighbour rows"). They live
// for one build: 32 bytes a grain beside the new rows.
struct BinnedGrains {
  AlignedVector<double> x, y, z, radius;
};

BinnedGrains bin_grains(const Particles& p, const CellGrid& grid) {
  const AlignedVector<std::uint32_t>& sorted = grid.sorted_grains();
  BinnedGrains b;
  for (auto* a : {&b.x, &b.y, &b.z, &b.radius})
    resize_for_parallel_fill(*a, sorted.size());
  parallel_for(sorted.size(), [&](std::size_t k) {
    const std::uint32_t i = sorted[k];
    b.x[k] = p.x[i], b.y[k] = p.y[i], b.z[k] = p.z[i], b.radius[k] = p.radius[i];
  });
  return b;
}

// The test of a pair, the same arithmetic for a candidate and for the grain itself.
template <bool periodic>
bool within_reach(const Domain& domain, Vec3 separation, double ri, double rj, double margin) {
  if constexpr (periodic) separation = domain.minimum_image(separation);
  const double reach = ri + rj + margin;
  return squared_norm(separation) < reach * reach;
}

// Whether a separation takes another image: its partner is reached through a face.
bool through_a_face(const Domain& domain, const Vec3& separation) {
  return !(domain.minimum_image(separation) == separation);
}

// One cell's stencil copied into one contiguous run: every grain of the cell tests the same
// candidates, so a copy serves the two or three grains a cell holds, and each grain's tests are
// one vector loop over the whole stencil instead of 27 loops over a cell's few grains.
struct StencilCopy {
  std::vector<double> x, y, z, radius;
  std::vector<std::uint32_t> grain;
  // Flags as wide as the partners' indices, which the compaction reads beside them.
  std::vector<std::uint32_t> kept;
  std::vector<std::uint8_t> shifted;
  std::uint32_t size = 0;

  void gather(const CellGrid& grid, const BinnedGrains& b, std::size_t cell) {
    size = 0;
    grid.for_each_run_around_cell(cell, [&](std::uint32_t first, std::uint32_t last) {
      const std::uint32_t at = size;
      size += last - first;
      if (grain.size() < size) {
        for (auto* a : {&x, &y, &z, &radius})
          a->resize(2 * size);
        for (auto* a : {&grain, &kept})
          a->resize(2 * size);
        shifted.resize(2 * size);
      }
      // A few grains a run: a plain loop, not a library copy per array.
      for (std::uint32_t k = first, to = at; k < last; ++k, ++to) {
        x[to] = b.x[k], y[to] = b.y[k], z[to] = b.z[k], radius[to] = b.radius[k];
        grain[to] = grid.sorted_grains()[k];
      }
    });
  }

  // kept[k] for every candidate k, and with `faces` whether it is reached through a face.
  template <bool periodic, bool faces = false>
  void test(const Domain& domain, const Vec3& xi, double ri, double margin) {
    const double* __restrict cx = x.data();
    const double* __restrict cy = y.data();
    const double* __restrict cz = z.data();
    const double* __restrict cr = radius.data();
    std::uint32_t* __restrict in = kept.data();
    std::uint8_t* __restrict through_face = shifted.data();
    // A local bound: the flags' integer stores may alias the member, which would then be
    // reloaded every candidate and keep the loop from vectorising.
    const std::uint32_t candidates = size;
    for (std::uint32_t k = 0; k < candidates; ++k) {
      const Vec3 d{cx[k] - xi.x, cy[k] - xi.y, cz[k] - xi.z};
      in[k] = within_reach<periodic>(domain, d, ri, cr[k], margin);
      if constexpr (faces) through_face[k] = through_a_face(domain, d);
    }
  }
};

// Grain i's partners in index order appended to `rows`, returning how many; ORs into `across`
// whether one is reached through a face. `found` holds every candidate: each is written and then
// kept or overwritten.
template <bool periodic>
std::uint32_t append_row(StencilCopy& s, const Domain& domain, std::uint32_t i, const Vec3& xi,
                         double ri, double margin, std::vector<std::uint32_t>& found,
                         AlignedVector<std::uint32_t>& rows, std::uint8_t& across) {
  s.test<periodic, periodic>(domain, xi, ri, margin);
  const std::uint32_t candidates = s.size; // local, as in StencilCopy::test
  if (found.size() < candidates) found.resize(2 * candidates);
  std::uint32_t n = 0;
  for (std::uint32_t k = 0; k < candidates; ++k) {
    const std::uint32_t j = s.grain[k];
    const bool kept = s.kept[k] && j != i;
    if constexpr (periodic) across |= kept && s.shifted[k];
    found[n] = j;
    n += kept;
  }
  // A dense packing's row of a few partners: each goes straight to its place in index order, its
  // rank among them, counted by vector loops without branches, where a sort's comparisons
  // mispredict. The counts grow as the square of the row: a large grain's long row is sorted.
  constexpr std::uint32_t longest_ranked_row = 32;
  const std::size_t at = rows.size();
  rows.resize(at + n);
  std::uint32_t* __restrict row = rows.data() + at;
  if (n > longest_ranked_row) {
    std::sort(found.data(), found.data() + n);
    std::copy_n(found.data(), n, row);
    return n;
  }
  const std::uint32_t* __restrict unsorted = found.data();
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t j = unsorted[k];
    std::uint32_t rank = 0;
    for (std::uint32_t m = 0; m < n; ++m)
      rank += (unsorted[m] < j) | ((unsorted[m] == j) & (m < k));
    row[rank] = j;
  }
  return n;
}

// The rows a thread made, chunk after chunk of cells (tuning::neighbor_chunk_cells), before
// their places in the list are known. One buffer a thread, not one a chunk: at 10⁶ grains a
// thread's is large enough to be mapped on its own (kernel/aligned_vector.hpp) and goes back to
// the system when freed, where a chunk's few tens of kB came from the heap, which kept them
// resident and raised the peak through rebuilds (docs/performance.md).
struct ThreadRows {
  AlignedVector<std::uint32_t> partners, walls;
};

// Where a chunk's rows begin: in which thread's buffer, and at which entries.
struct ChunkPlace {
  std::size_t thread = 0, partners = 0, walls = 0;
};

template <class Visit>
void visit_walls(const Particles& p, const std::vector<Wall>& walls, std::size_t i, double margin,
                 Visit&& visit) {
  for (std::size_t w = 0; w < walls.size(); ++w)
    if (p.radius[i] - walls[w].signed_distance(p.position(i)) > -margin)
      visit(static_cast<std::uint32_t>(w));
}

// One pass over the cells: each chunk of cells tests its grains' candidates once and its thread
// appends their rows to its own buffer, setting each row's length; the rows are then copied into
// place. A row's content does not depend on the chunk or the thread, so the list is the same
// for any thread count.
template <bool periodic>
NeighborList build_rows(const Particles& particles, const std::vector<Wall>& walls, double margin,
                        CellGrid& grid, const Domain& domain) {
  const std::size_t n = particles.size();
  grid.build(particles, 2.0 * largest_radius(particles) + margin, domain);
  const std::uint32_t* sorted = grid.sorted_grains().data();
  NeighborList list;
  resize_for_parallel_fill(list.offsets, n + 1);
  resize_for_parallel_fill(list.wall_offsets, n + 1);
  list.offsets[0] = list.wall_offsets[0] = 0;
  if constexpr (periodic) resize_for_parallel_fill(list.across, n);
  constexpr std::size_t chunk_cells = tuning::neighbor_chunk_cells;
  const std::size_t cells = grid.cell_count();
  const auto for_each_grain_in = [&](std::size_t first_cell, std::size_t last_cell,
                                     auto&& cell_start, auto&& grain) {
    for (std::size_t cell = first_cell; cell < last_cell; ++cell) {
      if (grid.cell_start(cell) == grid.cell_start(cell + 1)) continue;
      cell_start(cell);
      for (std::uint32_t k = grid.cell_start(cell); k < grid.cell_start(cell + 1); ++k)
        grain(sorted[k]);
    }
  };
  // Room for more entries than a dense packing's rows hold, so that a buffer rarely grows (and is
  // copied) while it is filled; only what is written becomes resident.
  constexpr std::size_t room_per_grain = 16;
  std::vector<ThreadRows> rows(static_cast<std::size_t>(thread_count()));
  for (ThreadRows& buffer : rows)
    buffer.partners.reserve(room_per_grain * (n / rows.size() + 1));
  std::vector<ChunkPlace> places((cells + chunk_cells - 1) / chunk_cells);
  {
    const BinnedGrains binned = bin_grains(particles, grid);
    parallel_for_ranges(cells, chunk_cells, [&](std::size_t first_cell, std::size_t last_cell) {
      thread_local StencilCopy stencil;
      thread_local std::vector<std::uint32_t> found;
      const auto thread = static_cast<std::size_t>(omp_get_thread_num());
      ThreadRows& out = rows[thread];
      places[first_cell / chunk_cells] = {thread, out.partners.size(), out.walls.size()};
      for_each_grain_in(
          first_cell, last_cell, [&](std::size_t cell) { stencil.gather(grid, binned, cell); },
          [&](std::uint32_t i) {
            std::uint8_t across = 0;
            list.offsets[i + 1] =
                append_row<periodic>(stencil, domain, i, particles.position(i), particles.radius[i],
                                     margin, found, out.partners, across);
            if constexpr (periodic) list.across[i] = across;
            const std::size_t walls_before = out.walls.size();
            visit_walls(particles, walls, i, margin,
                        [&](std::uint32_t wall) { out.walls.push_back(wall); });
            list.wall_offsets[i + 1] = static_cast<std::uint32_t>(out.walls.size() - walls_before);
          });
    });
  }
  inclusive_scan_in_parallel(list.offsets);
  inclusive_scan_in_parallel(list.wall_offsets);
  resize_for_parallel_fill(list.partners, list.offsets[n]);
  resize_for_parallel_fill(list.walls, list.wall_offsets[n]);
  parallel_for_ranges(cells, chunk_cells, [&](std::size_t first_cell, std::size_t last_cell) {
    const ChunkPlace& place = places[first_cell / chunk_cells];
    const std::uint32_t* partners = rows[place.thread].partners.data() + place.partners;
    const std::uint32_t* wall_rows = rows[place.thread].walls.data() + place.walls;
    for_each_grain_in(
        first_cell, last_cell, [](std::size_t) {},
        [&](std::uint32_t i) {
          // A few entries a row: plain loops, not a library copy per row.
          for (std::uint32_t s = list.offsets[i]; s < list.offsets[i + 1]; ++s)
            list.partners[s] = *partners++;
          for (std::uint32_t w = list.wall_offsets[i]; w < list.wall_offsets[i + 1]; ++w)
            list.walls[w] = *wall_rows++;
        });
  });
  return list;
}

} // namespace

NeighborList build_neighbor_list(const Particles& particles, const std::vector<Wall>& walls,
                                 double margin, CellGrid& grid, const Domain& domain) {
  return (domain.any_periodic() ? build_rows<true> : build_rows<false>)(particles, walls, margin,
                                                                        grid, domain);
}

void mark_rows_across(NeighborList& list, const Particles& p, const Domain& domain) {
  resize_for_parallel_fill(list.across, list.size());
  parallel_for(list.size(), [&](std::size_t i) {
    std::uint8_t across = 0;
    for (std::uint32_t s = list.offsets[i]; s < list.offsets[i + 1]; ++s) {
      across |= through_a_face(domain, p.position(list.partners[s]) - p.position(i));
    }
    list.across[i] = across;
  });
}

AlignedVector<std::uint32_t> mirror_entries(const NeighborList& list) {
  AlignedVector<std::uint32_t> mirror(list.partners.size());
  parallel_for(list.size(), [&](std::size_t i) {
    for (std::uint32_t s = list.offsets[i]; s < list.offsets[i + 1]; ++s) {
      const std::uint32_t j = list.partners[s];
      const auto first = list.partners.begin() + list.offsets[j];
      const auto last = list.partners.begin() + list.offsets[j + 1];
      mirror[s] = static_cast<std::uint32_t>(
          std::lower_bound(first, last, static_cast<std::uint32_t>(i)) - list.partners.begin());
    }
  });
  return mirror;
}

} // namespace mcdem
