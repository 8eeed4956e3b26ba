#include "time_step.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace mcdem {

double rayleigh_time(const Material& m, double radius) {
  const double shear_modulus = m.youngs_modulus / (2.0 * (1.0 + m.poisson_ratio));
  return std::numbers::pi * radius * std::sqrt(m.density / shear_modulus) /
         (0.1631 * m.poisson_ratio + 0.8766);
}

TimeStepBound time_step_bound(const Particles& p, const MaterialTable& materials) {
  TimeStepBound bound;
  bound.rayleigh_time = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    Material m = materials.material(p.material[i]);
    // The grain's own density (a data file may set it per grain) from its mass.
    m.density = 1.0 / (p.inv_mass[i] * 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[i], 3));
    const double t = rayleigh_time(m, p.radius[i]);
    if (t < bound.rayleigh_time) bound.rayleigh_time = t, bound.limiting_tag = p.tag[i];
  }
  bound.safe_dt = safe_rayleigh_fraction * bound.rayleigh_time;
  return bound;
}

} // namespace mcdem
