// The search of `mcdem fit` against closed forms: linear least squares, whose minimum and
// standard error are exact formulas, and a two-parameter exponential it must recover from far
// away.
#include "io/fit/levenberg_marquardt.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace mcdem::io {
namespace {

// A fixed pseudo-random sequence, so the noise is the same on every platform.
class Noise {
public:
  double uniform() {
    state_ = state_ * 6364136223846793005ull + 1442695040888963407ull;
    return (static_cast<double>(state_ >> 11) + 0.5) / 9007199254740992.0;
  }
  // Box–Muller.
  double normal() {
    const double u = uniform(), v = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(6.283185307179586 * v);
  }

private:
  std::uint64_t state_ = 12345;
};

TEST(LeastSquares, LinearModelGivesTheClosedFormSlopeAndItsStandardError) {
  // y = a x + noise: â = Σxy / Σx², σ_a = √(s² / Σx²), s² = Σ(y − â x)² / (n − 1). The model is
  // linear, so the forward difference is its slope to rounding and one step lands on â.
  Noise noise;
  std::vector<double> x, y;
  for (int i = 1; i <= 40; ++i) {
    x.push_back(0.05 * i);
    y.push_back(2.5 * x.back() + 0.1 * noise.normal());
  }
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i)
    sxy += x[i] * y[i], sxx += x[i] * x[i];
  const double slope = sxy / sxx;
  double ssr = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i)
    ssr += (y[i] - slope * x[i]) * (y[i] - slope * x[i]);
  const double sigma = std::sqrt(ssr / static_cast<double>(x.size() - 1) / sxx);

  const ResidualFunction residuals = [&](const std::vector<double>& theta) {
    std::vector<double> r;
    for (std::size_t i = 0; i < x.size(); ++i)
      r.push_back(theta[0] * x[i] - y[i]);
    return std::optional(r);
  };
  const SearchResult result =
      least_squares({{"a", 0.3, false, 1e-3, 1e-10, -1e9}}, residuals, SearchSettings{});
  ASSERT_TRUE(result.converged) << result.reason;
  // The finite difference carries the rounding of r (1e-16 relative) over a step of 1e-3.
  EXPECT_NEAR(result.theta[0], slope, 1e-9);
  EXPECT_NEAR(result.sigma[0], sigma, 1e-6 * sigma);
  EXPECT_NEAR(result.misfit, ssr, 1e-9 * ssr);
}

TEST(LeastSquares, RecoversBothParametersOfAnExponentialFromFarAway) {
  // y = A exp(−k x), A = 3, k = 2, without noise: the minimum is the true pair, misfit 0. A is
  // searched in ln A (a logarithmic parameter), k linearly.
  std::vector<double> x, y;
  for (int i = 0; i < 30; ++i) {
    x.push_back(0.1 * i);
    y.push_back(3.0 * std::exp(-2.0 * x.back()));
  }
  int calls = 0;
  const ResidualFunction residuals = [&](const std::vector<double>& theta) {
    ++calls;
    std::vector<double> r;
    for (std::size_t i = 0; i < x.size(); ++i)
      r.push_back(theta[1] * std::exp(-theta[0] * x[i]) - y[i]);
    return std::optional(r);
  };
  const SearchResult result =
      least_squares({{"k", 0.8, false, 1e-4, 1e-10, 0.0}, {"A", 10.0, true, 1e-4, 1e-10, 0.0}},
                    residuals, SearchSettings{});
  ASSERT_TRUE(result.converged) << result.reason;
  // The step tolerance is 1e-10; Gauss–Newton converges quadratically on a zero-residual
  // problem, so the last step lands far closer than that.
  EXPECT_NEAR(result.theta[0], 2.0, 1e-8);
  EXPECT_NEAR(result.theta[1], 3.0, 1e-8);
  EXPECT_LT(calls, 60);
}

TEST(LeastSquares, StepsBackFromPointsThatCannotBeEvaluated) {
  // r_i = (a² − 1) i, minimum at a = 1, and every a above 1.5 "blows up": the Gauss–Newton step
  // from a = 0.2, −(a² − 1)/(2a), goes to 2.6, which fails, and the search must come back with
  // shorter ones.
  const ResidualFunction residuals = [](const std::vector<double>& theta) {
    if (theta[0] > 1.5) return std::optional<std::vector<double>>();
    std::vector<double> r;
    for (int i = 1; i <= 10; ++i)
      r.push_back(theta[0] * theta[0] * i - i);
    return std::optional(r);
  };
  const SearchResult result =
      least_squares({{"a", 0.2, false, 1e-6, 1e-9, 0.0}}, residuals, SearchSettings{});
  ASSERT_TRUE(result.converged) << result.reason;
  EXPECT_NEAR(result.theta[0], 1.0, 1e-8);
}

TEST(LeastSquares, AStartThatCannotBeEvaluatedIsAFailure) {
  const ResidualFunction residuals = [](const std::vector<double>&) {
    return std::optional<std::vector<double>>();
  };
  EXPECT_THROW(least_squares({{"a", 1.0, false, 1e-3, 1e-6, 0.0}}, residuals, SearchSettings{}),
               SearchFailure);
}

} // namespace
} // namespace mcdem::io
