// The size distributions of the packing generator (packing/radius_distribution.hpp) against
// their closed forms: the mean and extremes of uniform draws, the median, spread and clip of the
// truncated lognormal, and the exact counts of the bidisperse mix.
#include "packing/radius_distribution.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

using namespace mcdem;

// Sampling bounds: a mean is tested to 5 standard errors (a false alarm once in 1.7 million
// runs); an extreme of N draws lies within 20/N of the range's end with probability 1 − e^{−20}.
TEST(RadiusDistribution, UniformRadiiFillTheirRange) {
  std::mt19937_64 engine(3);
  const UniformRadii d{0.5e-3, 1.5e-3};
  const std::size_t n = 100000;
  const std::vector<double> r = draw_radii(d, n, engine);
  const double width = d.largest - d.smallest;
  double sum = 0.0;
  for (double x : r)
    sum += x;
  EXPECT_NEAR(sum / n, 1e-3, 5.0 * width / std::sqrt(12.0 * n));
  const auto [lo, hi] = std::minmax_element(r.begin(), r.end());
  EXPECT_GE(*lo, d.smallest);
  EXPECT_LT(*lo, d.smallest + 20.0 * width / n);
  EXPECT_LE(*hi, d.largest);
  EXPECT_GT(*hi, d.largest - 20.0 * width / n);
}

TEST(RadiusDistribution, LognormalRadiiHaveTheirMedianSpreadAndClip) {
  std::mt19937_64 engine(4);
  const LognormalRadii d{1e-3, 0.3, 2.0};
  const std::size_t n = 100000;
  const std::vector<double> r = draw_radii(d, n, engine);
  double sum = 0.0, squares = 0.0;
  for (double x : r) {
    const double z = std::log(x / d.median);
    sum += z, squares += z * z;
  }
  // ln(r/median) is a normal truncated to ±c σ: mean 0, variance σ²(1 − 2cφ(c)/(2Φ(c) − 1)).
  const double c = d.clip;
  const double density = std::exp(-0.5 * c * c) / std::sqrt(2.0 * std::numbers::pi);
  const double inside = std::erf(c / std::sqrt(2.0));
  const double sd = d.sigma * std::sqrt(1.0 - 2.0 * c * density / inside);
  EXPECT_NEAR(sum / n, 0.0, 5.0 * sd / std::sqrt(double(n)));
  // The sample standard deviation of a truncated normal (kurtosis below 3) has a relative
  // standard error below √(2/4N) = 0.22 % here.
  EXPECT_NEAR(std::sqrt(squares / n), sd, 0.011 * sd);
  const auto [lo, hi] = std::minmax_element(r.begin(), r.end());
  EXPECT_GE(*lo, d.median * std::exp(-c * d.sigma));
  EXPECT_LE(*hi, d.median * std::exp(c * d.sigma));
  // About 1 % of the draws lie within 0.2 σ of each clip; none there is a broken clip.
  EXPECT_LT(*lo, d.median * std::exp(-(c - 0.2) * d.sigma));
  EXPECT_GT(*hi, d.median * std::exp((c - 0.2) * d.sigma));
}

TEST(RadiusDistribution, BidisperseRadiiComeInTheRequestedNumbers) {
  std::mt19937_64 engine(5);
  const BidisperseRadii d{0.5e-3, 2.0, 0.3};
  const std::vector<double> r = draw_radii(d, 1001, engine);
  const auto small = std::count(r.begin(), r.end(), 0.5e-3);
  EXPECT_EQ(small, 300);
  EXPECT_EQ(std::count(r.begin(), r.end(), 1e-3), 1001 - 300);
}
