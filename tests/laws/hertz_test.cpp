// Hertz normal contact (kernel/laws/hertz.hpp) against Johnson, Contact Mechanics, §4.2 and §11.4.
#include "kernel/laws/hertz.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using mcdem::laws::Hertz;

namespace {
constexpr double effective_modulus = 5.5e6; // [Pa]
constexpr double effective_radius = 2.5e-3; // [m]

double force_at(double overlap) {
  return Hertz::elastic_force(effective_modulus, std::sqrt(effective_radius * overlap), overlap);
}
} // namespace

TEST(Hertz, ElasticForceIsFourThirdsEStarRootRDeltaToTheThreeHalves) {
  for (double overlap : {1e-9, 1e-6, 1e-4}) {
    const double expected =
        4.0 / 3.0 * effective_modulus * std::sqrt(effective_radius) * std::pow(overlap, 1.5);
    // Two different association orders of the same product: a few ulps apart at most.
    EXPECT_NEAR(force_at(overlap), expected, 1e-14 * expected) << overlap;
  }
}

TEST(Hertz, NormalStiffnessIsTheDerivativeOfTheForce) {
  for (double overlap : {1e-7, 1e-5, 1e-4}) {
    const double h = 1e-4 * overlap;
    // Central difference: truncation error (h/δ)² · F''' δ²/6 relative ~ 1e-9; round-off ~ 1e-12.
    const double derivative = (force_at(overlap + h) - force_at(overlap - h)) / (2.0 * h);
    const double stiffness =
        Hertz::normal_stiffness(effective_modulus, std::sqrt(effective_radius * overlap));
    EXPECT_NEAR(stiffness, derivative, 1e-7 * stiffness) << overlap;
  }
}

TEST(Hertz, ElasticEnergyIsTheWorkOfTheForce) {
  const double overlap = 1e-4;
  // Simpson's rule on F(δ) = c δ^{3/2}: its error comes from the δ^{3/2} cusp at 0 and falls
  // as n^{-2.5}; with 20000 intervals it is below 1e-9 relative.
  const int intervals = 20000;
  const double h = overlap / intervals;
  double sum = force_at(0.0) + force_at(overlap);
  for (int k = 1; k < intervals; ++k)
    sum += (k % 2 ? 4.0 : 2.0) * force_at(k * h);
  const double work = sum * h / 3.0;
  const double energy = Hertz::elastic_energy(effective_modulus, effective_radius, overlap);
  EXPECT_NEAR(energy, work, 1e-8 * energy);
}

TEST(Hertz, ContactRadiusIsRootOfRadiusTimesOverlap) {
  // Johnson eq. 4.22 for two spheres: a² = R* δ.
  const double overlap = 3e-5;
  const double a = Hertz::contact_radius(effective_radius, overlap);
  EXPECT_DOUBLE_EQ(a * a, effective_radius * overlap);
}

TEST(Hertz, ContactTimeMatchesTheExactHertzIntegral) {
  // Johnson eq. 11.24 exactly: t_c = 2.9432 (15 m* / (16 E* √R*))^{2/5} v₀^{-1/5}; the law's
  // 2.87 (m*²/(R* E*² v₀))^{1/5} is the same with the prefactor rounded to three digits
  // ((15/16)^{2/5} · 2.9432 = 2.868), so they agree to 0.1%.
  const double effective_mass = 6.5e-4;
  for (double speed : {0.01, 1.0, 10.0}) {
    const double exact =
        2.9432 *
        std::pow(15.0 * effective_mass / (16.0 * effective_modulus * std::sqrt(effective_radius)),
                 0.4) *
        std::pow(speed, -0.2);
    EXPECT_NEAR(Hertz::contact_time(effective_mass, effective_radius, effective_modulus, speed),
                exact, 1e-3 * exact)
        << speed;
  }
}
