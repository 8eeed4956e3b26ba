// Reordering grains in space-filling order (kernel/space_filling_order, Particles::permute) and
// carrying the per-contact history across it (ContactState::rebuild).
#include "kernel/cell_grid.hpp"
#include "kernel/contact_state.hpp"
#include "kernel/neighbor_list.hpp"
#include "kernel/space_filling_order.hpp"
#include "support/random_packing.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <set>

using namespace mcdem;

namespace {
support::Packing scrambled_packing(std::size_t count) {
  support::PackingOptions o;
  o.grain_count = count;
  o.spacing = 1.0;
  o.jitter = 0.3;
  o.seed = 21;
  support::Packing packing = support::random_packing(o);
  // Lattice order is already nearly spatial; reverse-interleave it so the order has work to do.
  AlignedVector<std::uint32_t> scramble(count);
  for (std::size_t k = 0; k < count; ++k)
    scramble[k] = static_cast<std::uint32_t>((k * 7919) % count);
  packing.particles.permute(scramble);
  return packing;
}
} // namespace

TEST(SpaceFillingOrder, IsAPermutation) {
  const support::Packing packing = scrambled_packing(1000);
  AlignedVector<std::uint32_t> order = space_filling_order(packing.particles);
  ASSERT_EQ(order.size(), packing.particles.size());
  std::sort(order.begin(), order.end());
  AlignedVector<std::uint32_t> identity(order.size());
  std::iota(identity.begin(), identity.end(), 0u);
  EXPECT_EQ(order, identity);
}

TEST(SpaceFillingOrder, BringsNeighboursCloserInMemory) {
  support::Packing packing = scrambled_packing(1000);
  const auto mean_index_gap = [](const Particles& p) {
    CellGrid grid;
    const NeighborList list = build_neighbor_list(p, {}, 0.0, grid);
    double gap = 0.0;
    for (std::size_t i = 0; i < list.size(); ++i)
      for (std::uint32_t s = list.offsets[i]; s < list.offsets[i + 1]; ++s)
        gap += std::abs(static_cast<double>(list.partners[s]) - static_cast<double>(i));
    return gap / static_cast<double>(list.partners.size());
  };
  const double before = mean_index_gap(packing.particles);
  packing.particles.permute(space_filling_order(packing.particles));
  // A scrambled order puts partners ~N/3 apart; a Z-order a small fraction of that.
  EXPECT_LT(mean_index_gap(packing.particles), 0.25 * before);
}

TEST(Particles, PermuteMovesEveryFieldTogether) {
  Particles p;
  for (std::uint32_t k = 0; k < 5; ++k) {
    const double v = k + 1.0;
    p.add({{v, 2 * v, 3 * v},
           {4 * v, 5 * v, 6 * v},
           {7 * v, 8 * v, 9 * v},
           0.1 * v,
           1000 * v,
           k,
           100 + k});
    p.fx[k] = 10 * v, p.fy[k] = 11 * v, p.fz[k] = 12 * v;
    p.tx[k] = 13 * v, p.ty[k] = 14 * v, p.tz[k] = 15 * v;
  }
  const Particles original = p;
  const AlignedVector<std::uint32_t> new_to_old{3, 0, 4, 2, 1};
  p.permute(new_to_old);
  for (std::size_t k = 0; k < 5; ++k) {
    const std::size_t o = new_to_old[k];
    EXPECT_EQ(p.tag[k], original.tag[o]);
    EXPECT_EQ(p.material[k], original.material[o]);
    EXPECT_EQ(p.position(k), original.position(o));
    EXPECT_EQ(p.velocity(k), original.velocity(o));
    EXPECT_EQ(p.spin(k), original.spin(o));
    EXPECT_EQ(p.force(k), original.force(o));
    EXPECT_EQ(p.torque(k), original.torque(o));
    EXPECT_EQ(p.radius[k], original.radius[o]);
    EXPECT_EQ(p.inv_mass[k], original.inv_mass[o]);
    EXPECT_EQ(p.inv_inertia[k], original.inv_inertia[o]);
  }
}

TEST(ContactState, RebuildCarriesSpringsOfPersistingPairsAcrossAReorder) {
  support::Packing packing = scrambled_packing(600);
  Particles& p = packing.particles;
  const double margin = 0.1e-3;
  const ContactHistory springs{true, false};
  CellGrid grid;
  const NeighborList old_list = build_neighbor_list(p, packing.walls, margin, grid);
  AlignedVector<std::uint32_t> identity(p.size());
  std::iota(identity.begin(), identity.end(), 0u);
  ContactState state;
  state.rebuild(NeighborList{}, old_list, identity, springs);
  ASSERT_EQ(state.grain_springs.size(), state.items.offsets.back());
  ASSERT_LT(state.grain_springs.size(), old_list.partners.size()) << "pairs in a block keep one";
  ASSERT_EQ(state.wall_springs.size(), old_list.walls.size());

  // Each spring remembers its pair: (lower grain's tag, upper grain's tag) at the lower grain's
  // entry, which always has a current copy; a copy at the upper grain's entry (a pair across
  // blocks) is marked, to show that the carry does not read it.
  std::set<std::pair<std::uint32_t, std::uint32_t>> old_pairs, old_walls;
  for (std::size_t i = 0; i < old_list.size(); ++i) {
    for (std::uint32_t s = old_list.offsets[i]; s < old_list.offsets[i + 1]; ++s) {
      const std::uint32_t j = old_list.partners[s];
      old_pairs.insert({p.tag[i], p.tag[j]});
      const std::size_t slot = state.grain_spring_slot(old_list, i, s);
      if (slot == no_spring) continue;
      state.grain_springs[slot] =
          i < j ? Vec3{double(p.tag[i]), double(p.tag[j]), 1.0} : Vec3{-7.0, -7.0, -7.0};
    }
    for (std::uint32_t w = old_list.wall_offsets[i]; w < old_list.wall_offsets[i + 1]; ++w) {
      state.wall_springs[w] = {double(p.tag[i]), double(old_list.walls[w]), 2.0};
      old_walls.insert({p.tag[i], old_list.walls[w]});
    }
  }

  // Move every fifth grain by half a radius so some pairs end and others begin, then reorder.
  for (std::size_t i = 0; i < p.size(); i += 5)
    p.x[i] += 0.5e-3;
  std::map<std::uint32_t, std::size_t> old_index;
  for (std::size_t i = 0; i < p.size(); ++i)
    old_index[p.tag[i]] = i;
  const AlignedVector<std::uint32_t> order = space_filling_order(p);
  p.permute(order);
  const NeighborList new_list = build_neighbor_list(p, packing.walls, margin, grid);
  state.rebuild(old_list, new_list, order, springs);
  ASSERT_EQ(state.grain_springs.size(), state.items.offsets.back());
  ASSERT_EQ(state.wall_springs.size(), new_list.walls.size());

  // A spring is ξ of the pair with the lower index first: a pair whose order the reorder swaps
  // carries −ξ, so that the tangential force it exerts does not change.
  std::size_t carried = 0, fresh = 0, swapped = 0;
  for (std::size_t i = 0; i < new_list.size(); ++i) {
    for (std::uint32_t s = new_list.offsets[i]; s < new_list.offsets[i + 1]; ++s) {
      const std::size_t j = new_list.partners[s];
      const std::uint32_t ti = p.tag[i], tj = p.tag[j];
      const std::size_t slot = state.grain_spring_slot(new_list, i, s);
      if (slot == no_spring) continue;
      if (old_pairs.count({ti, tj})) {
        const bool i_was_lower = old_index[ti] < old_index[tj];
        const bool order_swapped = (i < j) != i_was_lower;
        const double sign = order_swapped ? -1.0 : 1.0;
        const Vec3 lower_copy =
            i_was_lower ? Vec3{double(ti), double(tj), 1.0} : Vec3{double(tj), double(ti), 1.0};
        EXPECT_EQ(state.grain_springs[slot], sign * lower_copy);
        swapped += order_swapped;
        ++carried;
      } else {
        EXPECT_EQ(state.grain_springs[slot], Vec3{}) << "a new pair starts unloaded";
        ++fresh;
      }
    }
    for (std::uint32_t w = new_list.wall_offsets[i]; w < new_list.wall_offsets[i + 1]; ++w) {
      const std::uint32_t ti = p.tag[i], wall = new_list.walls[w];
      if (old_walls.count({ti, wall}))
        EXPECT_EQ(state.wall_springs[w], (Vec3{double(ti), double(wall), 2.0}));
      else
        EXPECT_EQ(state.wall_springs[w], Vec3{});
    }
  }
  EXPECT_GT(carried, 1000u);
  EXPECT_GT(fresh, 10u);
  EXPECT_GT(swapped, 100u) << "the scrambled start makes the reorder swap many pairs";
}
