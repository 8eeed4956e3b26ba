#pragma once
// Constant directional rolling resistance (Zhou et al. 1999, model A of Ai et al. 2011),
// docs/model.md §2: a torque μ_r R* |F_n| against the relative rolling angular velocity.
#include "../vec3.hpp"

#include <cmath>

namespace mcdem::laws {

struct RollingResistance {
  // Torque on a. Below a tiny rolling rate the direction is undefined and the torque is zero,
  // rather than flipping sign every step around rest.
  static Vec3 torque(const Vec3& relative_spin, const Vec3& normal, double rolling_friction,
                     double effective_radius, double normal_force_magnitude) {
    const Vec3 rolling = relative_spin - dot(relative_spin, normal) * normal;
    const double rate = norm(rolling);
    const double scale = -rolling_friction * effective_radius * normal_force_magnitude / rate;
    const auto pick = [&](double component) { return rate <= 1e-12 ? 0.0 : scale * component; };
    return {pick(rolling.x), pick(rolling.y), pick(rolling.z)};
  }
};

} // namespace mcdem::laws
