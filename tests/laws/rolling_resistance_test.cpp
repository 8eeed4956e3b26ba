// Constant directional rolling resistance (kernel/laws/rolling_resistance.hpp), docs/model.md §2.
#include "kernel/laws/rolling_resistance.hpp"

#include <gtest/gtest.h>

using namespace mcdem;
using mcdem::laws::RollingResistance;

TEST(RollingResistance, TorqueOpposesTheRollingSpinWithMagnitudeMuRRStarFn) {
  const Vec3 normal{0, 0, 1};
  const Vec3 spin{3.0, -4.0, 0.0}; // rolling only, rate 5
  const double mu_r = 0.05, radius = 2e-3, normal_force = 7.0;
  const Vec3 torque = RollingResistance::torque(spin, normal, mu_r, radius, normal_force);
  const double magnitude = mu_r * radius * normal_force;
  EXPECT_NEAR(norm(torque), magnitude, 1e-15 * magnitude);
  // Exactly antiparallel to the spin: the cross product vanishes, the dot product is −|τ||ω|.
  EXPECT_NEAR(norm(cross(torque, spin)), 0.0, 1e-15 * magnitude * 5.0);
  EXPECT_NEAR(dot(torque, spin), -magnitude * 5.0, 1e-14 * magnitude * 5.0);
}

TEST(RollingResistance, TwistAboutTheNormalIsNotResisted) {
  const Vec3 normal{0.6, 0.0, 0.8};
  const Vec3 torque_twist = RollingResistance::torque(5.0 * normal, normal, 0.05, 2e-3, 7.0);
  EXPECT_LT(norm(torque_twist), 1e-15);
  // A spin with both parts is resisted only along its rolling part.
  const Vec3 rolling{0.0, 2.0, 0.0};
  const Vec3 torque = RollingResistance::torque(rolling + 5.0 * normal, normal, 0.05, 2e-3, 7.0);
  EXPECT_NEAR(torque.y, -0.05 * 2e-3 * 7.0, 1e-15);
  EXPECT_NEAR(dot(torque, normal), 0.0, 1e-18);
}

TEST(RollingResistance, NoTorqueAtRest) {
  const Vec3 torque = RollingResistance::torque({}, {0, 0, 1}, 0.05, 2e-3, 7.0);
  EXPECT_EQ(torque, Vec3{});
}
