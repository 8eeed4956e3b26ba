#include "io/analysis/contact_measures.hpp"

#include "io/analysis/least_squares.hpp"
#include "io/output/coordination.hpp"

#include <cmath>
#include <limits>

namespace mcdem::io {

namespace {

constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();

ForceHistogram histogram_of(const std::vector<double>& force, double mean, double bin_width) {
  ForceHistogram h;
  h.bin_width = bin_width;
  h.contacts = force.size();
  if (!(mean > 0.0)) return h;
  for (double f : force) {
    const auto bin = static_cast<std::size_t>(std::floor(f / mean / bin_width));
    if (bin >= h.counts.size()) h.counts.resize(bin + 1, 0);
    ++h.counts[bin];
  }
  return h;
}

void fit_tail(const ForceHistogram& h, FrameMeasures& m) {
  std::vector<double> x, log_density, weight;
  for (std::size_t k = 0; k < h.counts.size(); ++k) {
    // The lower edge k w at or above 1, with a margin for w that does not divide 1 exactly.
    if (static_cast<double>(k) * h.bin_width < 1.0 - 1e-12 || h.counts[k] == 0) continue;
    x.push_back((static_cast<double>(k) + 0.5) * h.bin_width);
    log_density.push_back(std::log(h.density(k)));
    // ln n has the variance 1/n for a Poisson count n.
    weight.push_back(static_cast<double>(h.counts[k]));
  }
  m.tail_bins = x.size();
  m.tail_exponent = -fit_line(x, log_density, weight).slope;
}

void measure_fabric(const FrameContacts& c, FrameMeasures& m) {
  std::array<double, 6> sum{};
  std::size_t directed = 0;
  for (const Vec3& force : c.normal_force) {
    const double length = norm(force);
    if (!(length > 0.0)) continue;
    const Vec3 n = (1.0 / length) * force;
    const std::array<double, 6> nn{n.x * n.x, n.y * n.y, n.z * n.z,
                                   n.x * n.y, n.x * n.z, n.y * n.z};
    for (std::size_t k = 0; k < 6; ++k)
      sum[k] += nn[k];
    ++directed;
  }
  if (directed == 0) {
    m.fabric.fill(not_a_number);
    m.fabric_anisotropy = not_a_number;
    return;
  }
  for (std::size_t k = 0; k < 6; ++k)
    m.fabric[k] = sum[k] / static_cast<double>(directed);
  const double third = (m.fabric[0] + m.fabric[1] + m.fabric[2]) / 3.0;
  double squared = 0.0;
  for (std::size_t k = 0; k < 3; ++k)
    squared +=
        (m.fabric[k] - third) * (m.fabric[k] - third) + 2.0 * m.fabric[k + 3] * m.fabric[k + 3];
  m.fabric_anisotropy = std::sqrt(1.5 * squared);
}

void measure_coordination(const FrameContacts& c, std::size_t grains, FrameMeasures& m) {
  std::vector<std::uint32_t> first(grains + 1, 0), partners(2 * c.rows.size());
  for (const auto& [a, b] : c.rows)
    ++first[a + 1], ++first[b + 1];
  for (std::size_t i = 0; i < grains; ++i)
    first[i + 1] += first[i];
  std::vector<std::uint32_t> next(first.begin(), first.end() - 1);
  for (const auto& [a, b] : c.rows)
    partners[next[a]++] = b, partners[next[b]++] = a;
  std::vector<std::uint32_t> walls(grains, 0);
  for (std::uint32_t grain : c.wall_grains)
    ++walls[grain];
  const Coordination z = coordination(first, partners, walls);
  m.coordination = z.all, m.rattler_free_coordination = z.rattler_free, m.rattlers = z.rattlers;
}

// The law's exponent against one choice of overlap; returns the contacts fitted.
std::size_t fit_exponent(const FrameContacts& c, const std::vector<double>& force,
                         const std::vector<double>& radius, const std::vector<double>& overlap,
                         double& exponent) {
  std::vector<double> log_overlap, log_force, log_radius;
  for (std::size_t k = 0; k < force.size(); ++k) {
    if (!(force[k] > 0.0) || !(overlap[k] > 0.0)) continue;
    const double ra = radius[c.rows[k][0]], rb = radius[c.rows[k][1]];
    log_overlap.push_back(std::log(overlap[k]));
    log_force.push_back(std::log(force[k]));
    log_radius.push_back(std::log(ra * rb / (ra + rb)));
  }
  exponent = partial_slope(log_overlap, log_force, log_radius);
  return log_force.size();
}

double mean_of(const std::vector<double>& values) {
  if (values.empty()) return not_a_number;
  double sum = 0.0;
  for (double v : values)
    sum += v;
  return sum / static_cast<double>(values.size());
}

} // namespace

double ForceHistogram::density(std::size_t k) const {
  return static_cast<double>(counts[k]) / (static_cast<double>(contacts) * bin_width);
}

FrameMeasures measure_frame(const FrameContacts& c, const std::vector<double>& radius,
                            double bin_width) {
  FrameMeasures m;
  m.grains = radius.size();
  m.contacts = c.rows.size();
  std::vector<double> force;
  for (const Vec3& f : c.normal_force)
    force.push_back(norm(f));
  m.mean_force = mean_of(force);
  m.histogram = histogram_of(force, m.mean_force, bin_width);
  fit_tail(m.histogram, m);
  measure_coordination(c, radius.size(), m);
  measure_fabric(c, m);
  m.fitted_contacts = fit_exponent(c, force, radius, c.law_overlap, m.contact_exponent);
  m.fitted_contacts_geometric =
      fit_exponent(c, force, radius, c.overlap, m.contact_exponent_geometric);
  m.mean_overlap = mean_of(c.overlap);
  m.mean_law_overlap = mean_of(c.law_overlap);
  return m;
}

} // namespace mcdem::io
