#pragma once
// The pair-by-pair oracle of the blocked contact loop (tests/kernel/contact_blocks_test.cpp,
// tests/multi_contact/block_forces_test.cpp): every pair evaluated once with contact_force, its
// force and torques collected per grain, and each grain's total compared with what the loop
// wrote.
#include "kernel/contact_state.hpp"
#include "kernel/model/contact_model.hpp"
#include "kernel/neighbor_list.hpp"
#include "kernel/particles.hpp"
#include "support/random_packing.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace mcdem::support {

// Velocities in ±0.05 m/s and spins in ±50 rad/s, so that every term of the law is active.
inline void randomise_motion(Particles& p, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  const auto symmetric_unit = [&] { return 2.0 * unit_uniform(random) - 1.0; };
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.vx[i] = 0.05 * symmetric_unit(), p.vy[i] = 0.05 * symmetric_unit();
    p.vz[i] = 0.05 * symmetric_unit();
    p.wx[i] = 50.0 * symmetric_unit(), p.wy[i] = 50.0 * symmetric_unit();
    p.wz[i] = 50.0 * symmetric_unit();
  }
}

class PairSumOracle {
public:
  explicit PairSumOracle(std::size_t grains) : forces_(grains), torques_(grains) {}

  // Pair a–b (a the lower index) as the law gave it on geometry g.
  void add(std::size_t a, std::size_t b, const ContactGeometry& g, const ContactForce& cf) {
    forces_[a].push_back(cf.force_on_a);
    forces_[b].push_back(-cf.force_on_a);
    torques_[a].push_back(cross(g.lever_a * g.normal, cf.tangential_on_a) + cf.rolling_torque_on_a);
    torques_[b].push_back(cross(g.lever_b * g.normal, cf.tangential_on_a) - cf.rolling_torque_on_a);
  }

  // Each grain away from the walls (whose terms the oracle leaves out) must carry the sum of its
  // pairs, and every grain the count of them.
  void expect_grain_totals(const Particles& p, const NeighborList& list,
                           const ContactState& state) const {
    for (std::size_t i = 0; i < p.size(); ++i) {
      Vec3 force{}, torque{};
      for (const Vec3& f : forces_[i])
        force += f;
      for (const Vec3& t : torques_[i])
        torque += t;
      // The engine adds the same terms in another order: a sum of n terms differs by at most
      // n ε Σ|term| between orders (ε = 1.1e-16, n ≤ 20), far below 1e-12 Σ|term|, while a
      // contact missed or counted twice changes it by a whole term.
      const double force_tolerance = 1e-12 * (magnitude_sum(forces_[i]) + 1e-30);
      const double torque_tolerance = 1e-12 * (magnitude_sum(torques_[i]) + 1e-30);
      if (list.wall_offsets[i + 1] == list.wall_offsets[i]) {
        EXPECT_NEAR(p.fx[i], force.x, force_tolerance) << "grain " << i;
        EXPECT_NEAR(p.fy[i], force.y, force_tolerance) << "grain " << i;
        EXPECT_NEAR(p.fz[i], force.z, force_tolerance) << "grain " << i;
        EXPECT_NEAR(p.tx[i], torque.x, torque_tolerance) << "grain " << i;
        EXPECT_NEAR(p.ty[i], torque.y, torque_tolerance) << "grain " << i;
        EXPECT_NEAR(p.tz[i], torque.z, torque_tolerance) << "grain " << i;
      }
      EXPECT_EQ(state.grain_contacts[i], forces_[i].size()) << "grain " << i;
    }
  }

private:
  static double magnitude_sum(const std::vector<Vec3>& terms) {
    double sum = 0.0;
    for (const Vec3& t : terms)
      sum += norm(t);
    return sum;
  }

  std::vector<std::vector<Vec3>> forces_, torques_;
};

} // namespace mcdem::support
