// The contact network recomputed for output against the engine: per grain, the contact forces it
// reports plus gravity add up to the force the engine integrated; the stress tensor of a grain on
// a plane against its closed form; a squeezed packing has compressive (negative) mean stress.
#include "kernel/contact_snapshot.hpp"
#include "packing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace mcdem;

namespace {

ContactSnapshot snapshot_of(const Simulation& s, bool contacts, bool stress) {
  return take_contact_snapshot({s.particles(), s.walls(), s.materials(), s.neighbor_list(),
                                s.contact_state(), s.effects(),
                                s.step_count() == 0 ? 0.0 : 0.5 * s.dt()},
                               contacts, stress);
}

class ForceBalance : public ::testing::TestWithParam<EffectFlags> {};

} // namespace

TEST_P(ForceBalance, ContactForcesPlusGravityAreTheEngineForceOfEachGrain) {
  const SimulationSetup setup = hdf5_testing::dense_setup(GetParam());
  Simulation simulation{SimulationSetup(setup)};
  for (int round = 0; round < 3; ++round) {
    if (round > 0) simulation.run(30);
    const ContactSnapshot snapshot = snapshot_of(simulation, true, false);
    const Particles& p = simulation.particles();
    std::vector<Vec3> total(p.size()), largest(p.size());
    const auto add = [&](std::size_t i, const Vec3& f) {
      total[i] += f;
      largest[i] = {std::max(largest[i].x, std::abs(f.x)), std::max(largest[i].y, std::abs(f.y)),
                    std::max(largest[i].z, std::abs(f.z))};
    };
    for (const GrainContactRecord& c : snapshot.grain_contacts) {
      const Vec3 f = c.normal_force + c.tangential_force;
      add(c.a, f), add(c.b, -f);
    }
    for (const WallContactRecord& c : snapshot.wall_contacts)
      add(c.grain, c.normal_force + c.tangential_force);
    std::size_t touching = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3 expected = p.force(i) - p.mass(i) * setup.gravity;
      const double scale = norm(largest[i]) + p.mass(i) * norm(setup.gravity);
      touching += norm(largest[i]) > 0.0;
      EXPECT_NEAR(total[i].x, expected.x, 1e-10 * scale) << "grain " << p.tag[i];
      EXPECT_NEAR(total[i].y, expected.y, 1e-10 * scale) << "grain " << p.tag[i];
      EXPECT_NEAR(total[i].z, expected.z, 1e-10 * scale) << "grain " << p.tag[i];
    }
    EXPECT_GT(touching, p.size() / 2);
  }
}

INSTANTIATE_TEST_SUITE_P(Effects, ForceBalance,
                         ::testing::Values(hdf5_testing::undamped(), hdf5_testing::frictionless(),
                                           hdf5_testing::undamped_multi_contact()));

TEST(Stress, GrainOnAPlaneHasTheClosedFormTensor) {
  const double radius = 5e-3, overlap = 1e-5, modulus = 1e7, poisson = 0.3;
  SimulationSetup setup;
  setup.materials = MaterialTable({{"grain", modulus, poisson, 2500.0}}, {{0, 0, 0.5, 0.5, 0.0}});
  setup.effects = {false, false, false, false};
  setup.dt = 1e-6;
  setup.skin = 0.1 * radius;
  ParticleInit grain;
  grain.position = {0.0, 0.0, radius - overlap};
  grain.radius = radius;
  grain.density = 2500.0;
  grain.tag = 1;
  setup.particles.add(grain);
  Wall floor;
  floor.name = "floor";
  floor.normal = {0.0, 0.0, 1.0};
  setup.walls.push_back(floor);
  const Simulation simulation(std::move(setup));

  const ContactSnapshot snapshot = snapshot_of(simulation, true, true);
  ASSERT_EQ(snapshot.wall_contacts.size(), 1u);
  const double e_star = modulus / (2.0 * (1.0 - poisson * poisson)); // grain and wall alike
  const double hertz = 4.0 / 3.0 * e_star * std::sqrt(radius) * std::pow(overlap, 1.5);
  EXPECT_NEAR(snapshot.wall_contacts[0].normal_force.z, hertz, 1e-12 * hertz);
  EXPECT_NEAR(snapshot.wall_contacts[0].point.z, -0.5 * overlap, 1e-15);
  // σ_zz = s_z F_z / V with s_z = −(r − δ/2) and F_z = +F: compression is negative.
  const double volume = 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  const double sigma_zz = -(radius - 0.5 * overlap) * hertz / volume;
  const StressTensor& sigma = snapshot.stress[0];
  EXPECT_NEAR(sigma[8], sigma_zz, 1e-12 * std::abs(sigma_zz));
  for (int k = 0; k < 8; ++k)
    EXPECT_EQ(sigma[k], 0.0) << "component " << k;
}

TEST(Stress, SqueezedPackingHasNegativeMeanStress) {
  Simulation simulation(hdf5_testing::dense_setup(hdf5_testing::classical()));
  simulation.run(20);
  const ContactSnapshot snapshot = snapshot_of(simulation, false, true);
  EXPECT_TRUE(snapshot.grain_contacts.empty()); // not asked for
  const Particles& p = simulation.particles();
  ASSERT_EQ(snapshot.stress.size(), p.size());
  std::size_t squeezed = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const StressTensor& s = snapshot.stress[i];
    const double trace = s[0] + s[4] + s[8];
    if (simulation.contact_state().grain_contacts[i] < 2) continue;
    ++squeezed;
    EXPECT_LT(trace, 0.0) << "grain " << p.tag[i];
  }
  EXPECT_GT(squeezed, p.size() / 2);
  // The packing as a whole, Σ V_i σ_i, is in compression too.
  double trace = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const StressTensor& s = snapshot.stress[i];
    trace += (s[0] + s[4] + s[8]) * 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[i], 3);
  }
  EXPECT_LT(trace, 0.0);
}

// With damping and friction a sliding contact's force cannot be recovered exactly from the
// capped spring (docs/user-guide.md, "Contact forces"); what must still hold is the Coulomb bound,
// at the full μ.
TEST(ContactSnapshot, DampedFrictionalForcesRespectTheCoulombBound) {
  const SimulationSetup setup = hdf5_testing::dense_setup(hdf5_testing::classical());
  Simulation simulation{SimulationSetup(setup)};
  simulation.run(30);
  const ContactSnapshot snapshot = snapshot_of(simulation, true, false);
  const double mu = simulation.materials().pair(0, 0).friction;
  std::size_t at_the_bound = 0;
  for (const GrainContactRecord& c : snapshot.grain_contacts) {
    const double limit = mu * norm(c.normal_force);
    EXPECT_LE(norm(c.tangential_force), limit * (1.0 + 1e-12));
    at_the_bound += norm(c.tangential_force) > limit * (1.0 - 1e-9);
  }
  EXPECT_GT(at_the_bound, 0u) << "no sliding contact: the bound was never tested";
}
