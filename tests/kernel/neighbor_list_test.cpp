// Cell grid and Verlet lists (kernel/cell_grid, kernel/neighbor_list) against a brute-force N²
// oracle that applies the documented criteria: a pair is listed iff r_i + r_j − |x_j − x_i| >
// −margin, a wall iff r_i − h > −margin.
#include "kernel/cell_grid.hpp"
#include "kernel/neighbor_list.hpp"
#include "support/random_packing.hpp"
#include "support/thread_count.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

using namespace mcdem;

namespace {

struct Rows {
  std::vector<std::vector<std::uint32_t>> grains, walls;
};

Rows oracle(const Particles& p, const std::vector<Wall>& walls, double margin) {
  Rows rows;
  rows.grains.resize(p.size());
  rows.walls.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = 0; j < p.size(); ++j) {
      if (i == j) continue;
      const double reach = p.radius[i] + p.radius[j] + margin;
      if (squared_norm(p.position(j) - p.position(i)) < reach * reach)
        rows.grains[i].push_back(static_cast<std::uint32_t>(j));
    }
    for (std::size_t w = 0; w < walls.size(); ++w)
      if (p.radius[i] - walls[w].signed_distance(p.position(i)) > -margin)
        rows.walls[i].push_back(static_cast<std::uint32_t>(w));
  }
  return rows;
}

std::vector<std::uint32_t> row(const AlignedVector<std::uint32_t>& offsets,
                               const AlignedVector<std::uint32_t>& entries, std::size_t i) {
  return {entries.begin() + offsets[i], entries.begin() + offsets[i + 1]};
}

// An irregular polydisperse packing: large jitter so that distances spread across the margin.
support::Packing irregular_packing(std::size_t count, std::uint64_t seed) {
  support::PackingOptions o;
  o.grain_count = count;
  o.radius_spread = 0.3;
  o.spacing = 1.05;
  o.jitter = 0.4;
  o.seed = seed;
  return support::random_packing(o);
}

void expect_matches_oracle(const Particles& p, const std::vector<Wall>& walls, double margin,
                           const NeighborList& list) {
  const Rows expected = oracle(p, walls, margin);
  ASSERT_EQ(list.size(), p.size());
  std::size_t pairs = 0, wall_entries = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto grains = row(list.offsets, list.partners, i);
    EXPECT_TRUE(std::is_sorted(grains.begin(), grains.end())) << "row " << i;
    EXPECT_EQ(grains, expected.grains[i]) << "row " << i;
    auto walls_found = row(list.wall_offsets, list.walls, i);
    std::sort(walls_found.begin(), walls_found.end());
    EXPECT_EQ(walls_found, expected.walls[i]) << "row " << i;
    pairs += grains.size();
    wall_entries += walls_found.size();
  }
  // The oracle must have had something to find, or the comparison proves nothing.
  EXPECT_GT(pairs, 2 * p.size());
  EXPECT_GT(wall_entries, 0u);
}

} // namespace

TEST(NeighborList, MatchesBruteForceAtEveryThreadCount) {
  const support::Packing packing = irregular_packing(700, 3);
  const double margin = 0.1e-3;
  for (int threads : test_threads::thread_counts) {
    test_threads::ScopedThreadCount scoped(threads);
    CellGrid grid;
    const NeighborList list = build_neighbor_list(packing.particles, packing.walls, margin, grid);
    SCOPED_TRACE(threads);
    expect_matches_oracle(packing.particles, packing.walls, margin, list);
  }
}

TEST(NeighborList, RowsAreSymmetric) {
  const support::Packing packing = irregular_packing(500, 5);
  CellGrid grid;
  const NeighborList list = build_neighbor_list(packing.particles, packing.walls, 0.2e-3, grid);
  for (std::size_t i = 0; i < list.size(); ++i)
    for (std::uint32_t s = list.offsets[i]; s < list.offsets[i + 1]; ++s) {
      const auto back = row(list.offsets, list.partners, list.partners[s]);
      EXPECT_TRUE(std::binary_search(back.begin(), back.end(), static_cast<std::uint32_t>(i)))
          << i << " lists " << list.partners[s] << " but not the reverse";
    }
}

TEST(NeighborList, StrayGrainFarAwayCoarsensTheGridButMissesNothing) {
  support::Packing packing = irregular_packing(300, 7);
  ParticleInit stray;
  stray.position = {1e3, -2e3, 5e2}; // a million radii away
  stray.radius = 1e-3;
  stray.density = 2500.0;
  stray.tag = 99999;
  packing.particles.add(stray);
  const double margin = 0.1e-3;
  CellGrid grid;
  const NeighborList list = build_neighbor_list(packing.particles, packing.walls, margin, grid);
  const auto dims = grid.dims();
  EXPECT_LE(static_cast<double>(dims[0]) * dims[1] * dims[2],
            2.0 * static_cast<double>(packing.particles.size()) + 64.0);
  expect_matches_oracle(packing.particles, packing.walls, margin, list);
}

// A dense packing's rows of a few partners and a large grain's row of many take different ways
// to index order (kernel/neighbor_list.cpp); both must give the oracle's rows.
TEST(NeighborList, ALargeGrainsLongRowIsComplete) {
  support::Packing packing = irregular_packing(600, 11);
  Particles& p = packing.particles;
  // The middle grain grown to several times its neighbours: it reaches far more of them.
  std::size_t middle = 0;
  Vec3 centre{};
  for (std::size_t i = 0; i < p.size(); ++i)
    centre += (1.0 / static_cast<double>(p.size())) * p.position(i);
  for (std::size_t i = 1; i < p.size(); ++i)
    if (squared_norm(p.position(i) - centre) < squared_norm(p.position(middle) - centre))
      middle = i;
  p.radius[middle] *= 4.0;
  const double margin = 0.1e-3;
  CellGrid grid;
  const NeighborList list = build_neighbor_list(p, packing.walls, margin, grid);
  EXPECT_GT(list.offsets[middle + 1] - list.offsets[middle], 32u); // the long row's way is used
  expect_matches_oracle(p, packing.walls, margin, list);
}

TEST(CellGrid, StencilVisitsEveryGrainWithinACellSizeExactlyOnce) {
  const support::Packing packing = irregular_packing(400, 11);
  const Particles& p = packing.particles;
  CellGrid grid;
  const double min_cell = 2.6e-3;
  grid.build(p, min_cell);
  ASSERT_GE(grid.cell_size(), min_cell);
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::vector<std::uint32_t> visited;
    grid.for_each_candidate(p.position(i), [&](std::uint32_t j) { visited.push_back(j); });
    std::sort(visited.begin(), visited.end());
    EXPECT_EQ(std::adjacent_find(visited.begin(), visited.end()), visited.end()) << i;
    for (std::size_t j = 0; j < p.size(); ++j)
      if (norm(p.position(j) - p.position(i)) < grid.cell_size()) {
        EXPECT_TRUE(
            std::binary_search(visited.begin(), visited.end(), static_cast<std::uint32_t>(j)))
            << j << " near " << i << " not visited";
      }
  }
}

TEST(NeighborList, MirrorEntriesPointAtTheTwin) {
  const support::Packing packing = irregular_packing(500, 13);
  CellGrid grid;
  const NeighborList list = build_neighbor_list(packing.particles, packing.walls, 0.1e-3, grid);
  const auto mirror = mirror_entries(list);
  ASSERT_EQ(mirror.size(), list.partners.size());
  for (std::size_t i = 0; i < list.size(); ++i)
    for (std::uint32_t s = list.offsets[i]; s < list.offsets[i + 1]; ++s) {
      const std::uint32_t j = list.partners[s], t = mirror[s];
      ASSERT_GE(t, list.offsets[j]);
      ASSERT_LT(t, list.offsets[j + 1]);
      EXPECT_EQ(list.partners[t], i);
      EXPECT_EQ(mirror[t], s);
    }
}
