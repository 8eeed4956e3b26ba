// The multiple-contact model's forces run through the blocked contact loop
// (kernel/contact_batch.hpp): a pair inside a block evaluated once for both grains, a pair across
// blocks by each side, and only the items whose δ_eff is positive reach the law. On a dense
// packing of several blocks under lagged coupling, with last step's forces in the rows and every
// term of the law active, one evaluation must give each grain the sum of its pairs evaluated one
// by one with contact_force on the normal, δ_L and δ_eff of the rows, leave the spring and the
// elastic force that one evaluation gives, and set δ_eff = δ_L + S_a + S_b from the sums.
#include "kernel/contact_forces.hpp"
#include "kernel/contact_lever.hpp"
#include "support/random_packing.hpp"

#include <gtest/gtest.h>

#include <random>

using namespace mcdem;

namespace {
using AllEffects = EffectSet<effects::ViscousDamping, effects::MindlinFriction,
                             effects::ConstantTorqueRolling, effects::MultiContact>;

double symmetric_unit(std::mt19937_64& random) {
  return 2.0 * support::unit_uniform(random) - 1.0;
}

double magnitude_sum(const std::vector<Vec3>& terms) {
  double sum = 0.0;
  for (const Vec3& t : terms)
    sum += norm(t);
  return sum;
}
} // namespace

TEST(MultiContactBlocks, EachGrainGetsThePairByPairSumOfItsContacts) {
  support::PackingScene scene;
  scene.effects = {true, true, true, true};
  scene.gravity = {};
  const support::PackingOptions options = support::PackingOptions::dense(6000, 11);
  SimulationSetup setup = support::packing_setup(options, scene);
  setup.materials = MaterialTable({scene.material}, {{0, 0, 0.5, 0.3, 0.05}});
  setup.multi_contact.coupling = Coupling::lagged;
  setup.multi_contact.gap = 0.05 * options.mean_radius;
  std::mt19937_64 random(7);
  Particles& initial = setup.particles;
  for (std::size_t i = 0; i < initial.size(); ++i) {
    initial.vx[i] = 0.05 * symmetric_unit(random), initial.vy[i] = 0.05 * symmetric_unit(random);
    initial.vz[i] = 0.05 * symmetric_unit(random);
    initial.wx[i] = 50.0 * symmetric_unit(random), initial.wy[i] = 50.0 * symmetric_unit(random);
    initial.wz[i] = 50.0 * symmetric_unit(random);
  }
  Simulation sim(std::move(setup));
  sim.run(3); // springs and last step's forces, so the sums are not zero
  ASSERT_GT(sim.particles().size(), 2u * contact_block_grains);

  // One more evaluation on copies, from a state whose springs are known.
  Particles p = sim.particles();
  std::vector<Wall> walls = sim.walls();
  ContactState state = sim.contact_state();
  const ContactState before = state;
  const NeighborList& list = sim.neighbor_list();
  ForceSettings settings;
  settings.dt = sim.dt();
  settings.multi_contact = sim.multi_contact();
  ContactForces<AllEffects>::evaluate(p, walls, sim.materials(), list, state, settings);
  const MultiContactRows& rows = state.multi;
  const double gap = settings.multi_contact.gap;

  std::vector<std::vector<Vec3>> forces(p.size()), torques(p.size());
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
      const ContactForce cf = contact_force<AllEffects>(
          g, {p.velocity(a), p.spin(a)}, {p.velocity(b), p.spin(b)}, ra * rb / (ra + rb),
          1.0 / (p.inv_mass[a] + p.inv_mass[b]), sim.materials().pair(0, 0), spring, sim.dt());
      EXPECT_EQ(state.grain_springs[slot], spring) << "pair " << a << "–" << b;
      EXPECT_EQ(rows.elastic_force[s], cf.elastic_normal_force) << "pair " << a << "–" << b;
      forces[a].push_back(cf.force_on_a);
      forces[b].push_back(-cf.force_on_a);
      torques[a].push_back(cross(g.lever_a * g.normal, cf.tangential_on_a) +
                           cf.rolling_torque_on_a);
      torques[b].push_back(cross(g.lever_b * g.normal, cf.tangential_on_a) -
                           cf.rolling_torque_on_a);
      ++pairs;
      inner += block_start(a) == block_start(b);
    }
  }
  EXPECT_EQ(wrong_targets, 0u);
  // Both kinds of pair occur in numbers, and so do contacts closed by induced overlaps alone.
  EXPECT_GT(inner, pairs / 2);
  EXPECT_GT(pairs - inner, 500u);
  EXPECT_GT(induced_contacts, 0u);

  for (std::size_t i = 0; i < p.size(); ++i) {
    Vec3 force{}, torque{};
    for (const Vec3& f : forces[i])
      force += f;
    for (const Vec3& t : torques[i])
      torque += t;
    // As in the classical loop's test (tests/kernel/contact_blocks_test.cpp): another order of
    // the same n ≤ 20 terms differs by at most n ε Σ|term|, far below 1e-12 Σ|term|, while a
    // contact missed or counted twice changes the sum by a whole term.
    const double force_tolerance = 1e-12 * (magnitude_sum(forces[i]) + 1e-30);
    const double torque_tolerance = 1e-12 * (magnitude_sum(torques[i]) + 1e-30);
    if (list.wall_offsets[i + 1] == list.wall_offsets[i]) { // walls add terms left out here
      EXPECT_NEAR(p.fx[i], force.x, force_tolerance) << "grain " << i;
      EXPECT_NEAR(p.fy[i], force.y, force_tolerance) << "grain " << i;
      EXPECT_NEAR(p.fz[i], force.z, force_tolerance) << "grain " << i;
      EXPECT_NEAR(p.tx[i], torque.x, torque_tolerance) << "grain " << i;
      EXPECT_NEAR(p.ty[i], torque.y, torque_tolerance) << "grain " << i;
      EXPECT_NEAR(p.tz[i], torque.z, torque_tolerance) << "grain " << i;
    }
    EXPECT_EQ(state.grain_contacts[i], forces[i].size()) << "grain " << i;
  }
}
