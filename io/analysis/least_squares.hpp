#pragma once
// The straight-line fits of `mcdem analyze`: y = intercept + slope x by least squares, with a
// weight per point, and the slope of y against x with a second regressor z taken out.
#include <cstddef>
#include <vector>

namespace mcdem::io {

struct LineFit {
  double slope = 0.0, intercept = 0.0;
  std::size_t points = 0;
};

// Weighted least squares over the points (all weights positive); slope and intercept are NaN
// with fewer than two points or when every x is the same.
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y,
                 const std::vector<double>& weight = {});

// The coefficient of x in y = c + s x + t z by least squares, unweighted. When z does not vary
// (its spread below 1e-12 in rms), z is left out and this is fit_line's slope; when x and z are
// so nearly proportional that their effects cannot be told apart (1 − ρ² < 1e-9, ρ their
// correlation), it is NaN, and so with fewer than three points (two without z).
double partial_slope(const std::vector<double>& x, const std::vector<double>& y,
                     const std::vector<double>& z);

} // namespace mcdem::io
