// The multiple-contact model's forces run through the blocked contact loop
// (kernel/contact_batch.hpp): a pair inside a block evaluated once for both grains, a pair across
// blocks by each side, and only the items whose δ_eff is positive reach the law. On a dense
// packing of several blocks under lagged coupling, with last step's forces in the rows and every
// term of the law active, one evaluation must give each grain the sum of its pairs evaluated one
// by one with contact_force on the normal, δ_L and δ_eff of the rows, leave the spring and the
// elastic force that one evaluation gives, and set δ_eff = δ_L + S_a + S_b from the sums.
#include "kernel/contact_forces.hpp"
#include "kernel/contact_lever.hpp"
#include "support/model_choices.hpp"
#include "support/pair_sum_oracle.hpp"
#include "support/random_packing.hpp"

#include <gtest/gtest.h>

using namespace mcdem;

namespace {
using AllEffects = ContactModel<model::HertzNormal, model::RestitutionDamping,
                                model::MindlinCoulomb, model::ConstantTorqueRolling,
                                model::InducedOverlap<SumPrecision::double_precision>>;
} // namespace

TEST(MultiContactBlocks, EachGrainGetsThePairByPairSumOfItsContacts) {
  support::PackingScene scene;
  scene.model = support::model_with(true, true, true, true);
  scene.gravity = {};
  const support::PackingOptions options = support::PackingOptions::dense(6000, 11);
  SimulationSetup setup = support::packing_setup(options, scene);
  setup.materials =
      MaterialTable({scene.material}, {{0, 0, 0.5, 0.3, 0.05}}, support::hertz_constants());
  setup.multi_contact.coupling = Coupling::lagged;
  setup.multi_contact.gap = 0.05 * options.mean_radius;
  support::randomise_motion(setup.particles, 7);
  Simulation sim(std::move(setup));
  sim.run(3); // springs and last step's forces, so the sums are not zero
  const ContactBlocks blocks(sim.particles().size());
  ASSERT_GT(blocks.count(), 2u);

  // One more evaluation on copies, from a state whose springs are known.
  Particles p = sim.particles();
  std::vector<Wall> walls = sim.walls();
  ContactState state = sim.contact_state();
  const ContactState before = state;
  const NeighborList& list = sim.neighbor_list();
  ForceSettings settings;
  settings.dt = sim.dt();
  settings.multi_contact = sim.multi_contact();
  ContactForces<AllEffects>::evaluate(p, walls, sim.materials(), list, state, settings, nullptr);
  const MultiContactRows& rows = state.multi;
  const double gap = settings.multi_contact.gap;

  support::PairSumOracle oracle(p.size());
  std::size_t pairs = 0, inner = 0, induced_contacts = 0, wrong_targets = 0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    for (std::uint32_t s = list.offsets[a]; s < list.offsets[a + 1]; ++s) {
      const std::size_t b = list.partners[s];
      if (b < a) continue;
      const double geometric = rows.overlap[s];
      const double target =
          geometric > -gap ? geometric + (rows.induced_sum[s] + rows.induced_sum[rows.mirror[s]])
                           : geometric;
      wrong_targets += rows.effective_overlap[s] != target;
      const std::size_t slot = state.grain_spring_slot(list, a, s);
      if (!(target > 0.0)) {
        EXPECT_EQ(state.grain_springs[slot], Vec3{});
        EXPECT_EQ(rows.elastic_force[s], 0.0);
        continue;
      }
      induced_contacts += geometric <= 0.0;
      const double ra = p.radius[a], rb = p.radius[b];
      const ContactGeometry g{rows.normal[s], target, contact_lever(ra, geometric),
                              contact_lever(rb, geometric)};
      Vec3 spring = before.grain_springs[slot];
      const ContactForce cf = AllEffects::evaluate(
          g, {p.velocity(a), p.spin(a)}, {p.velocity(b), p.spin(b)}, ra * rb / (ra + rb),
          1.0 / (p.inv_mass[a] + p.inv_mass[b]), sim.materials().pair(0, 0), spring, sim.dt());
      EXPECT_EQ(state.grain_springs[slot], spring) << "pair " << a << "–" << b;
      EXPECT_EQ(rows.elastic_force[s], cf.elastic_normal_force) << "pair " << a << "–" << b;
      oracle.add(a, b, g, cf);
      ++pairs;
      inner += blocks.index(a) == blocks.index(b);
    }
  }
  EXPECT_EQ(wrong_targets, 0u);
  // Both kinds of pair occur in numbers, and so do contacts closed by induced overlaps alone.
  EXPECT_GT(inner, pairs / 2);
  EXPECT_GT(pairs - inner, 500u);
  EXPECT_GT(induced_contacts, 0u);

  oracle.expect_grain_totals(p, list, state);
}
