// The parallel pieces of a rebuild and of the wall totals against their serial results: the
// stable key order against std::stable_sort, prefix sums against std::partial_sum, and the cell
// grid, Morton order, neighbour list and wall totals built at 1, 2, 3 and 4 threads against one
// another (same bits) and, for the wall totals, against one running sum in grain order.
#include "kernel/cell_grid.hpp"
#include "kernel/key_order.hpp"
#include "kernel/neighbor_list.hpp"
#include "kernel/prefix_sum.hpp"
#include "kernel/space_filling_order.hpp"
#include "kernel/wall_loads.hpp"
#include "support/random_packing.hpp"
#include "support/thread_count.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

using namespace mcdem;

namespace {

// Keys with many ties, so stability is tested: a 21-bit range (two radix passes) drawn from only
// a few hundred values.
AlignedVector<std::uint32_t> tied_keys(std::size_t count) {
  std::mt19937_64 engine(5);
  AlignedVector<std::uint32_t> keys(count);
  for (auto& k : keys)
    k = static_cast<std::uint32_t>(engine() % 300) * 6151u;
  return keys;
}

TEST(KeyOrder, IsTheStableSortAtEveryThreadCount) {
  for (std::size_t count : {std::size_t{0}, std::size_t{1}, std::size_t{4097}, std::size_t{9999}}) {
    const AlignedVector<std::uint32_t> keys = tied_keys(count);
    std::vector<std::uint32_t> expected(count);
    std::iota(expected.begin(), expected.end(), 0u);
    std::stable_sort(expected.begin(), expected.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return keys[a] < keys[b]; });
    for (int threads : test_threads::thread_counts) {
      test_threads::ScopedThreadCount scoped(threads);
      const KeyOrder order = order_by_key(keys, 21);
      ASSERT_EQ(order.index.size(), count);
      for (std::size_t k = 0; k < count; ++k) {
        ASSERT_EQ(order.index[k], expected[k]) << count << " keys, " << threads << " threads";
        ASSERT_EQ(order.key[k], keys[expected[k]]);
      }
    }
  }
}

TEST(PrefixSum, IsTheSerialScanAtEveryThreadCount) {
  for (std::size_t count : {std::size_t{0}, std::size_t{1}, std::size_t{3}, std::size_t{5001}}) {
    const AlignedVector<std::uint32_t> counts = tied_keys(count);
    std::vector<std::uint64_t> expected(counts.begin(), counts.end());
    std::partial_sum(expected.begin(), expected.end(), expected.begin());
    for (int threads : test_threads::thread_counts) {
      test_threads::ScopedThreadCount scoped(threads);
      AlignedVector<std::uint64_t> values(counts.begin(), counts.end());
      inclusive_scan_in_parallel(values);
      ASSERT_EQ(std::vector<std::uint64_t>(values.begin(), values.end()), expected)
          << count << " values, " << threads << " threads";
    }
  }
}

support::Packing dense_packing() {
  return support::random_packing(support::PackingOptions::dense(4500, 3));
}

TEST(ParallelRebuild, OrderGridAndListAreTheSameAtEveryThreadCount) {
  struct Built {
    AlignedVector<std::uint32_t> order;
    std::vector<std::uint32_t> candidates; // grid visits around a sample of grains, in order
    NeighborList list;
  };
  const auto build = [](int threads) {
    test_threads::ScopedThreadCount scoped(threads);
    support::Packing packing = dense_packing();
    Built b;
    b.order = space_filling_order(packing.particles);
    packing.particles.permute(b.order);
    CellGrid grid;
    b.list = build_neighbor_list(packing.particles, packing.walls, 0.2e-3, grid);
    for (std::size_t i = 0; i < packing.particles.size(); i += 97)
      grid.for_each_candidate(packing.particles.position(i),
                              [&](std::uint32_t j) { b.candidates.push_back(j); });
    return b;
  };
  const Built reference = build(1);
  ASSERT_GT(reference.list.partners.size(), 4500u);
  ASSERT_GT(reference.list.walls.size(), 0u);
  for (int threads : {2, 3, 4}) {
    const Built other = build(threads);
    EXPECT_EQ(other.order, reference.order) << threads << " threads";
    EXPECT_EQ(other.candidates, reference.candidates) << threads << " threads";
    EXPECT_EQ(other.list.offsets, reference.list.offsets) << threads << " threads";
    EXPECT_EQ(other.list.partners, reference.list.partners) << threads << " threads";
    EXPECT_EQ(other.list.wall_offsets, reference.list.wall_offsets) << threads << " threads";
    EXPECT_EQ(other.list.walls, reference.list.walls) << threads << " threads";
  }
}

// A cell keeps its grains in index order, as a serial counting sort leaves them.
TEST(ParallelRebuild, CellsListTheirGrainsInIndexOrder) {
  test_threads::ScopedThreadCount scoped(4);
  const support::Packing packing = dense_packing();
  CellGrid grid;
  grid.build(packing.particles, 3e-3);
  std::vector<std::uint32_t> seen;
  grid.for_each_candidate(packing.particles.position(0),
                          [&](std::uint32_t j) { seen.push_back(j); });
  ASSERT_FALSE(seen.empty());
  // The stencil visits 27 cells one after the other: within a cell indices rise, so the visit
  // sequence falls at most 26 times.
  std::size_t falls = 0;
  for (std::size_t k = 1; k < seen.size(); ++k)
    falls += seen[k] < seen[k - 1];
  EXPECT_LE(falls, 26u);
}

struct WallTotals {
  std::vector<Vec3> force, torque;
  std::vector<double> force_magnitudes, torque_magnitudes, terms; // Σ|t| and m, running sum only
};

WallTotals wall_totals_at(int threads, WallTotals* running_sum) {
  test_threads::ScopedThreadCount scoped(threads);
  support::PackingScene scene;
  Simulation sim(support::packing_setup(support::PackingOptions::dense(9000, 3), scene));
  WallTotals totals;
  for (const Wall& w : sim.walls())
    totals.force.push_back(w.force), totals.torque.push_back(w.torque);
  if (running_sum) {
    // One running sum over all grains in grain order: the serial loop the blocks replace.
    const Particles& p = sim.particles();
    const NeighborList& list = sim.neighbor_list();
    const ContactState& state = sim.contact_state();
    const std::size_t walls = sim.walls().size();
    running_sum->force.assign(walls, Vec3{}), running_sum->torque.assign(walls, Vec3{});
    running_sum->force_magnitudes.assign(walls, 0.0);
    running_sum->torque_magnitudes.assign(walls, 0.0);
    running_sum->terms.assign(walls, 0.0);
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::uint32_t w = list.wall_offsets[i]; w < list.wall_offsets[i + 1]; ++w) {
        const Wall& wall = sim.walls()[list.walls[w]];
        const Vec3 on_wall = -state.wall_forces[w];
        const double h = wall.signed_distance(p.position(i));
        const Vec3 point = p.position(i) - 0.5 * (p.radius[i] + h) * wall.normal;
        const Vec3 torque = cross(point - wall.point, on_wall);
        const std::uint32_t k = list.walls[w];
        running_sum->force[k] += on_wall, running_sum->torque[k] += torque;
        running_sum->force_magnitudes[k] += norm(on_wall);
        running_sum->torque_magnitudes[k] += norm(torque);
        running_sum->terms[k] += 1.0;
      }
  }
  return totals;
}

TEST(WallLoads, SameBitsAtEveryThreadCountAndTheRunningSumToRounding) {
  WallTotals serial;
  const WallTotals reference = wall_totals_at(1, &serial);
  for (int threads : {2, 3, 4}) {
    const WallTotals other = wall_totals_at(threads, nullptr);
    for (std::size_t w = 0; w < reference.force.size(); ++w)
      for (int a = 0; a < 3; ++a) {
        const auto component = [a](const Vec3& v) { return a == 0 ? v.x : a == 1 ? v.y : v.z; };
        EXPECT_EQ(component(other.force[w]), component(reference.force[w])) << "wall " << w;
        EXPECT_EQ(component(other.torque[w]), component(reference.torque[w])) << "wall " << w;
      }
  }
  // Any order of summing m terms lies within (m − 1) ε Σ|t| of the exact sum, per component
  // (the bound for a summation tree of depth at most m − 1), so two orders differ by at most
  // 2 (m − 1) ε Σ|t| per component and √3 times that in norm. A lost or doubled contact would
  // shift a total by a whole contact force, far above it.
  const double eps = 0x1.0p-53;
  ASSERT_EQ(serial.force.size(), 6u);
  for (std::size_t w = 0; w < 6; ++w) {
    ASSERT_GT(serial.terms[w], 10.0) << "wall " << w << " carries load";
    const double bound = 2.0 * std::sqrt(3.0) * (serial.terms[w] - 1.0) * eps;
    EXPECT_LE(norm(reference.force[w] - serial.force[w]), bound * serial.force_magnitudes[w])
        << "wall " << w;
    EXPECT_LE(norm(reference.torque[w] - serial.torque[w]), bound * serial.torque_magnitudes[w])
        << "wall " << w;
  }
}

} // namespace
