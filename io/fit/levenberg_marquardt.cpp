#include "io/fit/levenberg_marquardt.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace mcdem::io {

namespace {

using Matrix = std::vector<std::vector<double>>;

double sum_of_squares(const std::vector<double>& r) {
  double s = 0.0;
  for (double v : r)
    s += v * v;
  return s;
}

// The inverse of a small symmetric positive matrix by Gauss–Jordan elimination; empty when it is
// singular.
std::optional<Matrix> inverse(Matrix a) {
  const std::size_t n = a.size();
  Matrix inv(n, std::vector<double>(n, 0.0));
  for (std::size_t k = 0; k < n; ++k)
    inv[k][k] = 1.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (!(std::abs(a[k][k]) > 0.0)) return std::nullopt;
    const double pivot = a[k][k];
    for (std::size_t j = 0; j < n; ++j)
      a[k][j] /= pivot, inv[k][j] /= pivot;
    for (std::size_t i = 0; i < n; ++i) {
      if (i == k) continue;
      const double f = a[i][k];
      for (std::size_t j = 0; j < n; ++j)
        a[i][j] -= f * a[k][j], inv[i][j] -= f * inv[k][j];
    }
  }
  return inv;
}

class Search {
public:
  Search(const std::vector<SearchParameter>& parameters, const ResidualFunction& residuals)
      : parameters_(parameters), residuals_(residuals) {}

  double to_theta(std::size_t k, double u) const {
    return parameters_[k].logarithmic ? std::exp(u) : u;
  }
  double to_u(std::size_t k, double theta) const {
    return parameters_[k].logarithmic ? std::log(theta) : theta;
  }
  // A linear parameter stays at or above its lowest value.
  double clamp(std::size_t k, double u) const {
    return parameters_[k].logarithmic ? u : std::max(u, parameters_[k].lowest);
  }

  std::optional<std::vector<double>> at(const std::vector<double>& u) const {
    std::vector<double> theta(u.size());
    for (std::size_t k = 0; k < u.size(); ++k)
      theta[k] = to_theta(k, u[k]);
    return residuals_(theta);
  }

  // Forward differences, backward where the forward run fails; empty when neither can be run.
  std::optional<Matrix> jacobian(const std::vector<double>& u, const std::vector<double>& r) {
    Matrix j(r.size(), std::vector<double>(u.size()));
    for (std::size_t k = 0; k < u.size(); ++k) {
      double h = parameters_[k].difference_step;
      std::vector<double> shifted = u;
      shifted[k] = u[k] + h;
      auto moved = at(shifted);
      if (!moved && clamp(k, u[k] - h) == u[k] - h) {
        h = -h;
        shifted[k] = u[k] + h;
        moved = at(shifted);
      }
      if (!moved) return std::nullopt;
      for (std::size_t i = 0; i < r.size(); ++i)
        j[i][k] = ((*moved)[i] - r[i]) / h;
    }
    return j;
  }

private:
  const std::vector<SearchParameter>& parameters_;
  const ResidualFunction& residuals_;
};

} // namespace

SearchResult least_squares(const std::vector<SearchParameter>& parameters,
                           const ResidualFunction& residuals, const SearchSettings& settings) {
  Search search(parameters, residuals);
  const std::size_t p = parameters.size();
  std::vector<double> u(p);
  for (std::size_t k = 0; k < p; ++k)
    u[k] = search.clamp(k, search.to_u(k, parameters[k].start));
  auto first = search.at(u);
  if (!first) throw SearchFailure("the run at the start failed");
  std::vector<double> r = std::move(*first);
  double misfit = sum_of_squares(r);
  SearchResult result;
  std::optional<Matrix> normal; // JᵀJ at the last Jacobian
  double lambda = 1e-3;
  const auto within_tolerance = [&](const std::vector<double>& step) {
    for (std::size_t k = 0; k < p; ++k)
      if (std::abs(step[k]) > parameters[k].tolerance) return false;
    return true;
  };
  while (!result.converged && result.iterations < settings.most_iterations) {
    if (misfit == 0.0) {
      result.converged = true, result.reason = "the misfit is zero";
      break;
    }
    ++result.iterations;
    const auto j = search.jacobian(u, r);
    if (!j) {
      result.reason = "the runs beside the current point failed";
      break;
    }
    Matrix a(p, std::vector<double>(p, 0.0));
    std::vector<double> g(p, 0.0);
    for (std::size_t i = 0; i < r.size(); ++i)
      for (std::size_t k = 0; k < p; ++k) {
        g[k] += (*j)[i][k] * r[i];
        for (std::size_t l = 0; l < p; ++l)
          a[k][l] += (*j)[i][k] * (*j)[i][l];
      }
    normal = a;
    bool stepped = false;
    while (!stepped) {
      Matrix damped = a;
      for (std::size_t k = 0; k < p; ++k)
        damped[k][k] += lambda * a[k][k];
      const auto solver = inverse(damped);
      if (!solver) {
        result.reason = "the curve does not change with the parameters";
        break;
      }
      std::vector<double> trial = u, step(p, 0.0);
      for (std::size_t k = 0; k < p; ++k) {
        double delta = 0.0;
        for (std::size_t l = 0; l < p; ++l)
          delta -= (*solver)[k][l] * g[l];
        trial[k] = search.clamp(k, u[k] + delta);
        step[k] = trial[k] - u[k];
      }
      auto tried = search.at(trial);
      const double trial_misfit = tried ? sum_of_squares(*tried) : 0.0;
      if (tried && trial_misfit < misfit) {
        u = trial, r = std::move(*tried), misfit = trial_misfit;
        lambda = std::max(lambda / 10.0, 1e-9);
        stepped = true;
        if (within_tolerance(step))
          result.converged = true, result.reason = "the last step was within the tolerance";
      } else if (within_tolerance(step)) {
        // No step this short lowers the misfit: the minimum lies within the tolerance.
        result.converged = tried.has_value();
        result.reason = tried ? "no step within the tolerance lowers the misfit further"
                              : "the runs within the tolerance of the current point fail";
        break;
      } else {
        // At least halve the step: a λ far below 1 barely shortens it, and each try is a run.
        lambda = std::max(10.0 * lambda, 1.0);
      }
    }
    if (!stepped) break;
  }
  if (!result.converged && result.reason.empty())
    result.reason = fmt::format("{} iterations did not converge", settings.most_iterations);
  result.theta.resize(p);
  result.sigma.assign(p, std::numeric_limits<double>::infinity());
  for (std::size_t k = 0; k < p; ++k)
    result.theta[k] = search.to_theta(k, u[k]);
  const std::size_t n = r.size();
  if (normal && n > p)
    if (const auto covariance = inverse(*normal)) {
      const double variance = misfit / static_cast<double>(n - p);
      for (std::size_t k = 0; k < p; ++k) {
        const double sigma_u = std::sqrt(variance * (*covariance)[k][k]);
        // A logarithmic parameter's error in u is a relative one.
        result.sigma[k] = parameters[k].logarithmic ? sigma_u * result.theta[k] : sigma_u;
      }
    }
  result.residuals = std::move(r);
  result.misfit = misfit;
  return result;
}

} // namespace mcdem::io
