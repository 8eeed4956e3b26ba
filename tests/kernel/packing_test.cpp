// The shared packing generator (tests/support/random_packing): reproducible from its seed, and
// its dense state has the contacts the invariance tests and benchmarks rely on.
#include "support/random_packing.hpp"

#include <gtest/gtest.h>

#include <cstring>

using namespace mcdem;

namespace {
template <class T> bool same_bits(const AlignedVector<T>& a, const AlignedVector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}
} // namespace

TEST(RandomPacking, SameSeedSameBitsOtherSeedOtherPacking) {
  const auto options = support::PackingOptions::dense(500, 42);
  const support::Packing first = support::random_packing(options);
  const support::Packing second = support::random_packing(options);
  EXPECT_TRUE(same_bits(first.particles.x, second.particles.x));
  EXPECT_TRUE(same_bits(first.particles.z, second.particles.z));
  EXPECT_TRUE(same_bits(first.particles.radius, second.particles.radius));
  const support::Packing other = support::random_packing(support::PackingOptions::dense(500, 43));
  EXPECT_FALSE(same_bits(first.particles.radius, other.particles.radius));
}

TEST(RandomPacking, RadiiSpanTheRequestedRangeAndGrainsStayInTheBox) {
  support::PackingOptions o;
  o.grain_count = 2000;
  o.mean_radius = 2e-3;
  o.radius_spread = 0.2;
  const support::Packing packing = support::random_packing(o);
  const Particles& p = packing.particles;
  ASSERT_EQ(p.size(), 2000u);
  double smallest = 1.0, largest = 0.0, sum = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    smallest = std::min(smallest, p.radius[i]);
    largest = std::max(largest, p.radius[i]);
    sum += p.radius[i];
    EXPECT_EQ(p.tag[i], i + 1);
    for (const Wall& w : packing.walls)
      EXPECT_GT(w.signed_distance(p.position(i)), 0.0);
  }
  EXPECT_GE(smallest, 0.8 * 2e-3);
  EXPECT_LE(largest, 1.2 * 2e-3);
  // 2000 uniform draws: the extremes come within ~1/2000 of the range ends, and the mean within
  // a few standard errors (0.4 r̄/√12/√2000 = 0.26%) of r̄.
  EXPECT_LT(smallest, 0.81 * 2e-3);
  EXPECT_GT(largest, 1.19 * 2e-3);
  EXPECT_NEAR(sum / 2000.0, 2e-3, 0.01 * 2e-3);
  ASSERT_EQ(packing.walls.size(), 6u);
  for (const Wall& w : packing.walls)
    EXPECT_DOUBLE_EQ(norm(w.normal), 1.0);
}

TEST(RandomPacking, DenseStateHasCoordinationAboveFour) {
  const support::Packing packing = support::random_packing(support::PackingOptions::dense(3000));
  EXPECT_GE(support::mean_coordination(packing.particles), 4.0);
}

TEST(RandomPacking, LooseStateHasNoContacts) {
  support::PackingOptions o;
  o.grain_count = 1000;
  o.spacing = 1.3; // 2.6 r̄ apart, more than the largest radius sum 2.4 r̄ plus jitter
  const support::Packing packing = support::random_packing(o);
  EXPECT_EQ(support::mean_coordination(packing.particles), 0.0);
}
