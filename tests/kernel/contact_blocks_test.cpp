// The classical loop evaluates a pair inside a block of grains once, for both grains, and a pair
// across blocks from each side (kernel/contact_batch.hpp). On a dense packing of several blocks,
// with every term of the law active, each grain's contact force and torque must be the sum of
// its pairs evaluated one by one with contact_force, and the spring at the lower grain's entry
// must be what that one evaluation leaves.
#include "kernel/contact_blocks.hpp"
#include "kernel/contact_lever.hpp"
#include "kernel/model/contact_model.hpp"
#include "kernel/pair_geometry.hpp"
#include "kernel/tuning.hpp"
#include "support/model_choices.hpp"
#include "support/pair_sum_oracle.hpp"
#include "support/random_packing.hpp"

#include <gtest/gtest.h>

using namespace mcdem;

namespace {
using AllEffects =
    ContactModel<model::HertzNormal, model::RestitutionDamping, model::MindlinCoulomb,
                 model::ConstantTorqueRolling, model::GeometricOverlap>;
} // namespace

TEST(ContactBlocks, EachGrainGetsThePairByPairSumOfItsContacts) {
  // 10⁴ grains: eight blocks of 1250 (a size that is not a power of two), and far more than the
  // parallel threshold's block edges.
  support::PackingScene scene;
  scene.model = support::model_with(true, true, true, false);
  scene.gravity = {};
  SimulationSetup setup = support::packing_setup(support::PackingOptions::dense(10'000, 11), scene);
  setup.materials =
      MaterialTable({scene.material}, {{0, 0, 0.5, 0.3, 0.05}}, support::hertz_constants());
  support::randomise_motion(setup.particles, 99);
  // The constructor builds the list and evaluates the forces once, from springs at zero.
  const Simulation sim(std::move(setup));
  const Particles& p = sim.particles();
  const NeighborList& list = sim.neighbor_list();
  const ContactState& state = sim.contact_state();
  const ContactBlocks blocks(p.size());
  ASSERT_EQ(blocks.count(), 8u);

  support::PairSumOracle oracle(p.size());
  std::size_t pairs = 0, inner = 0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    for (std::uint32_t s = list.offsets[a]; s < list.offsets[a + 1]; ++s) {
      const std::size_t b = list.partners[s];
      if (b < a) continue;
      const double ra = p.radius[a], rb = p.radius[b];
      const PairGeometry pg = pair_geometry(p.position(b) - p.position(a), ra + rb);
      if (!(pg.overlap > 0.0)) {
        EXPECT_EQ(state.grain_springs[state.grain_spring_slot(list, a, s)], Vec3{});
        continue;
      }
      const ContactGeometry g{pg.normal, pg.overlap, contact_lever(ra, pg.overlap),
                              contact_lever(rb, pg.overlap)};
      Vec3 spring{};
      const ContactForce cf = AllEffects::evaluate(
          g, {p.velocity(a), p.spin(a)}, {p.velocity(b), p.spin(b)}, ra * rb / (ra + rb),
          1.0 / (p.inv_mass[a] + p.inv_mass[b]), sim.materials().pair(0, 0), spring, sim.dt());
      EXPECT_EQ(state.grain_springs[state.grain_spring_slot(list, a, s)], spring)
          << "pair " << a << "–" << b;
      oracle.add(a, b, g, cf);
      ++pairs;
      inner += blocks.index(a) == blocks.index(b);
    }
  }
  // Both kinds of pair occur in numbers.
  EXPECT_GT(inner, pairs / 2);
  EXPECT_GT(pairs - inner, 500u);

  oracle.expect_grain_totals(p, list, state);
}

TEST(ContactBlocks, ItemsAreTheEvaluatedEntriesInSlotOrder) {
  // Every row entry not evaluated by its partner is one item, in grain then row order, at the
  // slot the springs use; with entries, each item names its row entry. Checked against a plain
  // walk over the rows of a packing of three blocks.
  support::PackingScene scene;
  scene.model = support::model_with(true, true, false, true);
  const Simulation sim(support::packing_setup(support::PackingOptions::dense(5000, 3), scene));
  const NeighborList& list = sim.neighbor_list();
  const ContactItems& items = sim.contact_state().items;
  ASSERT_EQ(items.offsets.size(), list.size() + 1);
  const ContactBlocks blocks(list.size());
  std::size_t k = 0, cross_block = 0;
  for (std::size_t i = 0; i < list.size(); ++i) {
    ASSERT_EQ(items.offsets[i], k) << "grain " << i;
    for (std::uint32_t s = list.offsets[i]; s < list.offsets[i + 1]; ++s) {
      const std::uint32_t j = list.partners[s];
      if (j < i && j >= blocks.start(i)) continue;
      ASSERT_LT(k, items.grain.size());
      EXPECT_EQ(items.grain[k], i);
      EXPECT_EQ(items.partner[k], j);
      EXPECT_EQ(items.entry[k], s);
      EXPECT_EQ(sim.contact_state().grain_spring_slot(list, i, s), k);
      cross_block += j < blocks.start(i);
      ++k;
    }
  }
  EXPECT_EQ(k, items.grain.size());
  EXPECT_GT(cross_block, 0u) << "the packing must have pairs across blocks";
  // A pair in a block is one item, a pair across blocks two (cross_block counts each once).
  EXPECT_EQ(2 * k, list.partners.size() + 2 * cross_block);
}

TEST(ContactBlocks, TheCutSharesOutEvenlyAndCoversEveryGrain) {
  // Whole blocks go to threads in equal numbers when the count is a multiple of
  // tuning::contact_block_multiple (up to aimed² grains, see ContactBlocks); each block is near the
  // size aimed at (within a half of it, so that neither the pairs evaluated twice nor the blocks a
  // thread gets change much), and the blocks cover [0, n) with only the last one short.
  constexpr std::size_t aimed = tuning::contact_block_grains,
                        multiple = tuning::contact_block_multiple;
  for (std::size_t n : {std::size_t{1}, std::size_t{2047}, aimed, multiple * aimed / 2 - 1}) {
    const ContactBlocks blocks(n);
    EXPECT_EQ(blocks.grains(), aimed) << n << " grains";
  }
  for (std::size_t n = multiple * aimed / 2; n < 20'000'000; n = n * 9 / 7 + 13) {
    const ContactBlocks blocks(n);
    if (n <= aimed * aimed) {
      EXPECT_EQ(blocks.count() % multiple, 0u) << n << " grains";
    }
    EXPECT_GE(blocks.grains() * blocks.count(), n) << n << " grains";
    EXPECT_LT(blocks.grains() * (blocks.count() - 1), n) << n << " grains";
    EXPECT_GE(2 * blocks.grains(), aimed) << n << " grains";
    EXPECT_LE(2 * blocks.grains(), 3 * aimed) << n << " grains";
    EXPECT_EQ(blocks.index(n - 1), blocks.count() - 1);
    EXPECT_EQ(blocks.start(n - 1), blocks.grains() * (blocks.count() - 1));
  }
  const ContactBlocks run_of_1e5(100'000);
  EXPECT_EQ(run_of_1e5.count(), 48u);
}

TEST(ContactBlocks, ClassicalItemsCarryNoEntries) {
  support::PackingScene scene;
  scene.model = support::model_with(true, true, false, false);
  const Simulation sim(support::packing_setup(support::PackingOptions::dense(500, 4), scene));
  EXPECT_TRUE(sim.contact_state().items.entry.empty());
  EXPECT_FALSE(sim.contact_state().items.grain.empty());
}
