#pragma once
// Levenberg–Marquardt on a residual vector r(θ) of one or two parameters, with the Jacobian by
// forward differences: what `mcdem fit` searches with (docs/user-guide.md, "mcdem fit"). The
// misfit is S(θ) = Σ r_i²; near its minimum S ≈ S* + δᵀ (JᵀJ) δ, so JᵀJ is half its curvature
// and the standard error of θ is √(s² [(JᵀJ)⁻¹]_kk), s² = S*/(n − p) the residual variance.
// Every step depends on the residuals alone, so the same residuals give the same search.
#include <cstddef>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace mcdem::io {

struct SearchParameter {
  std::string name;
  double start = 0.0;
  // The search moves u = θ, or u = ln θ for a logarithmic parameter (a modulus, whose effect
  // scales with its size); the difference step and the tolerance are in u.
  bool logarithmic = false;
  double difference_step = 1e-3;
  double tolerance = 1e-5;
  double lowest = 0.0; // of θ, for a linear parameter
};

struct SearchSettings {
  std::size_t most_iterations = 30;
};

// The residuals at θ, or nothing when θ cannot be evaluated (its run blew up): the search then
// takes a shorter step.
using ResidualFunction =
    std::function<std::optional<std::vector<double>>(const std::vector<double>& theta)>;

struct SearchResult {
  std::vector<double> theta;
  std::vector<double> sigma; // one standard error per parameter, of θ; ∞ where r does not vary
  std::vector<double> residuals;
  double misfit = 0.0; // Σ r_i² at θ
  std::size_t iterations = 0;
  bool converged = false;
  std::string reason; // why the search stopped
};

class SearchFailure : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

// Throws SearchFailure when the residuals at the start cannot be evaluated.
SearchResult least_squares(const std::vector<SearchParameter>& parameters,
                           const ResidualFunction& residuals, const SearchSettings& settings);

} // namespace mcdem::io
