// Mindlin tangential spring with Coulomb cap (kernel/laws/mindlin.hpp), docs/model.md §2.
#include "kernel/laws/mindlin.hpp"

#include <gtest/gtest.h>

using namespace mcdem;
using mcdem::laws::Mindlin;

TEST(Mindlin, StiffnessIsEightGStarRootRDelta) {
  EXPECT_DOUBLE_EQ(Mindlin::tangential_stiffness(2e6, 3e-5), 8.0 * 2e6 * 3e-5);
}

TEST(Mindlin, RotationIntoTheTangentPlaneKeepsTheLength) {
  const Vec3 spring{1e-6, 2e-6, 0.0};
  const Vec3 normal = (1.0 / norm(Vec3{0.1, 0.2, 1.0})) * Vec3{0.1, 0.2, 1.0};
  const Vec3 rotated = Mindlin::rotate_into_tangent_plane(spring, normal);
  EXPECT_NEAR(norm(rotated), norm(spring), 1e-15 * norm(spring));
  EXPECT_NEAR(dot(rotated, normal), 0.0, 1e-15 * norm(spring));
  // It stays in the plane spanned by the spring and the normal: a turn, not a twist.
  EXPECT_NEAR(dot(rotated, cross(spring, normal)), 0.0, 1e-27);
  EXPECT_GT(dot(rotated, spring), 0.0);
}

TEST(Mindlin, SpringAlreadyInThePlaneIsUnchanged) {
  const Vec3 spring{1e-6, -2e-6, 0.0};
  const Vec3 rotated = Mindlin::rotate_into_tangent_plane(spring, {0, 0, 1});
  EXPECT_EQ(rotated, spring);
}

TEST(Mindlin, SpringAlongTheNormalHasNoTangentialPart) {
  EXPECT_EQ(Mindlin::rotate_into_tangent_plane({0, 0, 1e-6}, {0, 0, 1}), Vec3{});
  EXPECT_EQ(Mindlin::rotate_into_tangent_plane({}, {0, 0, 1}), Vec3{});
}

TEST(Mindlin, StickingSpringGivesMinusStiffnessTimesSpringMinusDamping) {
  Vec3 spring{1e-7, 0.0, 0.0};
  const Vec3 velocity{1e-3, 2e-3, 0.0};
  const double stiffness = 1e4, damping = 0.5, dt = 1e-5;
  const auto r = Mindlin::force(spring, velocity, stiffness, damping, 0.5, 100.0, dt);
  const Vec3 advanced{1e-7 + 1e-8, 2e-8, 0.0};
  EXPECT_FALSE(r.sliding);
  EXPECT_NEAR(spring.x, advanced.x, 1e-22);
  EXPECT_NEAR(spring.y, advanced.y, 1e-22);
  const Vec3 expected = -stiffness * advanced - damping * velocity;
  EXPECT_NEAR(r.force.x, expected.x, 1e-15);
  EXPECT_NEAR(r.force.y, expected.y, 1e-15);
  EXPECT_EQ(r.force.z, 0.0);
}

TEST(Mindlin, CoulombCapLimitsForceAndShortensSpring) {
  Vec3 spring{3e-4, 4e-4, 0.0};
  const double stiffness = 1e4, friction = 0.3, normal_force = 2.0;
  const auto r = Mindlin::force(spring, {}, stiffness, 0.0, friction, normal_force, 1e-5);
  const double limit = friction * normal_force;
  EXPECT_TRUE(r.sliding);
  EXPECT_NEAR(norm(r.force), limit, 1e-14 * limit);
  EXPECT_NEAR(stiffness * norm(spring), limit, 1e-14 * limit);
  // Direction kept: force antiparallel to the spring, spring along its old direction.
  EXPECT_NEAR(r.force.x / r.force.y, 0.75, 1e-14);
  EXPECT_LT(r.force.x, 0.0);
  EXPECT_NEAR(spring.x / spring.y, 0.75, 1e-14);
  EXPECT_GT(spring.x, 0.0);
}

TEST(Mindlin, DampingDominatedSlipCapsForceButKeepsAShortSpring) {
  // Trial force mostly damping: the force is capped, the spring (already below the cap) is not
  // lengthened or shortened.
  Vec3 spring{0.0, 0.0, 0.0};
  const Vec3 velocity{1.0, 0.0, 0.0};
  const double dt = 1e-6, stiffness = 1e3, damping = 10.0;
  const auto r = Mindlin::force(spring, velocity, stiffness, damping, 0.5, 1.0, dt);
  EXPECT_TRUE(r.sliding);
  EXPECT_NEAR(r.force.x, -0.5, 1e-15);
  EXPECT_DOUBLE_EQ(spring.x, dt * 1.0);
}
