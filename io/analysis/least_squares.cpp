#include "io/analysis/least_squares.hpp"

#include <cmath>
#include <limits>

namespace mcdem::io {

namespace {

constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();

double mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (double value : v)
    sum += value;
  return sum / static_cast<double>(v.size());
}

// Σ (a − ā)(b − b̄), about the means so that large offsets (log of small overlaps) cost no digits.
double co_sum(const std::vector<double>& a, double a_mean, const std::vector<double>& b,
              double b_mean) {
  double sum = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k)
    sum += (a[k] - a_mean) * (b[k] - b_mean);
  return sum;
}

} // namespace

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y,
                 const std::vector<double>& weight) {
  LineFit fit{not_a_number, not_a_number, x.size()};
  if (x.size() < 2) return fit;
  double w_sum = 0.0, wx = 0.0, wy = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double w = weight.empty() ? 1.0 : weight[k];
    w_sum += w, wx += w * x[k], wy += w * y[k];
  }
  const double x_mean = wx / w_sum, y_mean = wy / w_sum;
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double w = weight.empty() ? 1.0 : weight[k];
    sxx += w * (x[k] - x_mean) * (x[k] - x_mean);
    sxy += w * (x[k] - x_mean) * (y[k] - y_mean);
  }
  if (!(sxx > 0.0)) return fit;
  fit.slope = sxy / sxx;
  fit.intercept = y_mean - fit.slope * x_mean;
  return fit;
}

double partial_slope(const std::vector<double>& x, const std::vector<double>& y,
                     const std::vector<double>& z) {
  if (x.size() < 2) return not_a_number;
  const double x_mean = mean(x), y_mean = mean(y), z_mean = mean(z);
  const double szz = co_sum(z, z_mean, z, z_mean);
  const auto n = static_cast<double>(x.size());
  if (szz <= n * 1e-24) return fit_line(x, y).slope;
  if (x.size() < 3) return not_a_number;
  const double sxx = co_sum(x, x_mean, x, x_mean), sxz = co_sum(x, x_mean, z, z_mean);
  const double sxy = co_sum(x, x_mean, y, y_mean), szy = co_sum(z, z_mean, y, y_mean);
  const double determinant = sxx * szz - sxz * sxz;
  if (!(determinant > 1e-9 * sxx * szz)) return not_a_number;
  return (sxy * szz - szy * sxz) / determinant;
}

} // namespace mcdem::io
