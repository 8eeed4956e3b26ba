#include "neighbor_list.hpp"

#include "first_touch.hpp"
#include "parallel.hpp"
#include "prefix_sum.hpp"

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

template <bool periodic, class Visit>
void visit_partners(const Particles& p, const CellGrid& grid, const Domain& domain, std::size_t i,
                    double margin, Visit&& visit) {
  const Vec3 xi = p.position(i);
  grid.for_each_candidate(xi, [&](std::uint32_t j) {
    if (j == i) return;
    const double reach = p.radius[i] + p.radius[j] + margin;
    Vec3 separation = p.position(j) - xi;
    if constexpr (periodic) separation = domain.minimum_image(separation);
    if (squared_norm(separation) < reach * reach) visit(j);
  });
}

template <class Visit>
void visit_walls(const Particles& p, const std::vector<Wall>& walls, std::size_t i, double margin,
                 Visit&& visit) {
  for (std::size_t w = 0; w < walls.size(); ++w)
    if (p.radius[i] - walls[w].signed_distance(p.position(i)) > -margin)
      visit(static_cast<std::uint32_t>(w));
}
template <bool periodic>
NeighborList build_rows(const Particles& particles, const std::vector<Wall>& walls, double margin,
                        CellGrid& grid, const Domain& domain) {
  const std::size_t n = particles.size();
  grid.build(particles, 2.0 * largest_radius(particles) + margin, domain);
  NeighborList list;
  resize_for_parallel_fill(list.offsets, n + 1);
  resize_for_parallel_fill(list.wall_offsets, n + 1);
  list.offsets[0] = list.wall_offsets[0] = 0;
  parallel_for(n, [&](std::size_t i) {
    std::uint32_t count = 0, wall_count = 0;
    visit_partners<periodic>(particles, grid, domain, i, margin, [&](std::uint32_t) { ++count; });
    visit_walls(particles, walls, i, margin, [&](std::uint32_t) { ++wall_count; });
    list.offsets[i + 1] = count;
    list.wall_offsets[i + 1] = wall_count;
  });
  inclusive_scan_in_parallel(list.offsets);
  inclusive_scan_in_parallel(list.wall_offsets);
  list.partners.resize(list.offsets[n]);
  list.walls.resize(list.wall_offsets[n]);
  parallel_for(n, [&](std::size_t i) {
    std::uint32_t* row = list.partners.data() + list.offsets[i];
    std::uint32_t k = 0;
    visit_partners<periodic>(particles, grid, domain, i, margin,
                             [&](std::uint32_t j) { row[k++] = j; });
    std::sort(row, row + k);
    std::uint32_t* wall_row = list.walls.data() + list.wall_offsets[i];
    std::uint32_t w = 0;
    visit_walls(particles, walls, i, margin, [&](std::uint32_t wall) { wall_row[w++] = wall; });
  });
  if constexpr (periodic) mark_rows_across(list, particles, domain);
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
      const Vec3 d = p.position(list.partners[s]) - p.position(i);
      across |= !(domain.minimum_image(d) == d);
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
