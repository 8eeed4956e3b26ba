#pragma once
// Boussinesq's point-force solution in Johnson's component form (Contact Mechanics, eq. 3.9):
// the independent reference the engine's vector form is tested against.
#include "kernel/vec3.hpp"

#include <cmath>
#include <numbers>

namespace mcdem::testing {

// Displacement at offset d from a point force F pushing into a half-space along the inward unit
// normal m: u_ρ-components in the frame (e1, e2, m), with z = d·m the depth.
inline Vec3 boussinesq_displacement(double force, double youngs, double nu, const Vec3& m,
                                    const Vec3& d) {
  const Vec3 helper = std::abs(m.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  Vec3 e1 = cross(m, helper);
  e1 = (1.0 / norm(e1)) * e1;
  const Vec3 e2 = cross(m, e1);
  const double x = dot(d, e1), y = dot(d, e2), z = dot(d, m);
  const double rho = std::sqrt(x * x + y * y + z * z);
  const double shear = youngs / (2.0 * (1.0 + nu));
  const double scale = force / (4.0 * std::numbers::pi * shear);
  const double lateral = scale * (z / (rho * rho * rho) - (1.0 - 2.0 * nu) / (rho * (rho + z)));
  const double ux = lateral * x, uy = lateral * y;
  const double uz = scale * (z * z / (rho * rho * rho) + 2.0 * (1.0 - nu) / rho);
  return ux * e1 + uy * e2 + uz * m;
}

} // namespace mcdem::testing
