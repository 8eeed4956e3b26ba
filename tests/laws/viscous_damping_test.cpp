// Tsuji damping (kernel/laws/viscous_damping.hpp, kernel/laws/hertz.hpp damping_factor) against
// its closed form, docs/model.md §2.
#include "kernel/laws/hertz.hpp"
#include "kernel/laws/viscous_damping.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using mcdem::laws::Hertz;
using mcdem::laws::ViscousDamping;

TEST(ViscousDamping, FactorIsMinusTwoRootFiveSixthsBeta) {
  for (double e : {0.1, 0.5, 0.9, 0.99}) {
    const double beta = std::log(e) / std::hypot(std::log(e), std::numbers::pi);
    const double expected = -2.0 * std::sqrt(5.0 / 6.0) * beta;
    EXPECT_NEAR(Hertz::damping_factor(e), expected, 1e-15) << e;
    EXPECT_GT(Hertz::damping_factor(e), 0.0) << "dissipative for e < 1";
  }
}

TEST(ViscousDamping, ElasticRestitutionHasNoDamping) {
  EXPECT_EQ(Hertz::damping_factor(1.0), 0.0);
}

TEST(ViscousDamping, LessRestitutionMeansMoreDamping) {
  EXPECT_GT(Hertz::damping_factor(0.3), Hertz::damping_factor(0.6));
  EXPECT_GT(Hertz::damping_factor(0.6), Hertz::damping_factor(0.9));
}

TEST(ViscousDamping, CoefficientIsFactorTimesRootOfStiffnessTimesMass) {
  const double factor = Hertz::damping_factor(0.5), stiffness = 3.2e4, mass = 6.5e-4;
  EXPECT_DOUBLE_EQ(ViscousDamping::coefficient(factor, stiffness, mass),
                   factor * std::sqrt(stiffness) * std::sqrt(mass));
}
