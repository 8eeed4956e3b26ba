// Tsuji damping (kernel/laws/viscous_damping.hpp, kernel/materials.hpp damping_factor) against
// its closed form, docs/model.md §2.
#include "kernel/laws/viscous_damping.hpp"
#include "kernel/materials.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using mcdem::damping_factor;
using mcdem::laws::ViscousDamping;

TEST(ViscousDamping, FactorIsMinusTwoRootFiveSixthsBeta) {
  for (double e : {0.1, 0.5, 0.9, 0.99}) {
    const double beta = std::log(e) / std::hypot(std::log(e), std::numbers::pi);
    const double expected = -2.0 * std::sqrt(5.0 / 6.0) * beta;
    EXPECT_NEAR(damping_factor(e), expected, 1e-15) << e;
    EXPECT_GT(damping_factor(e), 0.0) << "dissipative for e < 1";
  }
}

TEST(ViscousDamping, ElasticRestitutionHasNoDamping) {
  EXPECT_EQ(damping_factor(1.0), 0.0);
}

TEST(ViscousDamping, LessRestitutionMeansMoreDamping) {
  EXPECT_GT(damping_factor(0.3), damping_factor(0.6));
  EXPECT_GT(damping_factor(0.6), damping_factor(0.9));
}

TEST(ViscousDamping, CoefficientIsFactorTimesRootOfStiffnessTimesMass) {
  const double factor = damping_factor(0.5), stiffness = 3.2e4, mass = 6.5e-4;
  EXPECT_DOUBLE_EQ(ViscousDamping::coefficient(factor, stiffness, mass),
                   factor * std::sqrt(stiffness) * std::sqrt(mass));
}
