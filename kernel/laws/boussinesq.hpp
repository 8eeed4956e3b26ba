#pragma once
// Induced overlap of the multiple-contact model, MODEL.md §4 (Brodu, Dijksman & Behringer,
// Phys. Rev. E 91, 032201, 2015, eq. 5; Boussinesq's point force on an elastic half-space,
// Johnson, Contact Mechanics, eq. 3.9, with inward normals).
//
//   δ_{k→c} = −γ (1+ν) F_k / (2π E d) · [ (u·m_k)(u·m_c) + (3−4ν) m_k·m_c
//                                          − (1−2ν)(m_k + u)·m_c / (1 + u·m_k) ]
//
// with m the inward unit normals at contacts k and c, d = |p_c − p_k|, u = (p_c − p_k)/d.
#include "../vec3.hpp"

#include <cmath>
#include <numbers>

namespace mcdem::laws {

struct Boussinesq {
  // The factor γ(1+ν)/(2πE) of a grain's material; constant for the grain, hoisted out of the
  // pair loop.
  static double compliance(double geometric_factor, double youngs_modulus, double poisson_ratio) {
    return geometric_factor * (1.0 + poisson_ratio) / (2.0 * std::numbers::pi * youngs_modulus);
  }

  // Where the half-space picture breaks, the formula is regularised and the event counted:
  // the point-force field is meaningless inside the source's contact patch, so d is floored at
  // its contact radius; the term (m_k + u)/(1 + u·m_k) is singular only for points straight
  // outside the surface at k, which a convex grain's contacts approach but never reach, so its
  // denominator is floored at denominator_floor.
  static constexpr double denominator_floor = 1e-3;

  struct Regularised {
    bool distance = false;
    bool denominator = false;
  };

  static double induced_overlap(double compliance, double poisson_ratio, double source_force,
                                const Vec3& source_normal, const Vec3& target_normal,
                                const Vec3& target_minus_source, double distance_floor,
                                Regularised& regularised) {
    const double distance_squared = squared_norm(target_minus_source);
    double distance = std::sqrt(distance_squared);
    Vec3 direction;
    if (distance > 1e-9 * distance_floor) {
      direction = (1.0 / distance) * target_minus_source;
    } else {
      // Coincident points have no direction; any tangent of the source surface is the limit of
      // points approaching within it, and gives the same bounded value by symmetry.
      direction = tangent_of(source_normal, target_normal);
    }
    if (distance < distance_floor) {
      distance = distance_floor;
      regularised.distance = true;
    }
    const double u_dot_source = dot(direction, source_normal);
    const double u_dot_target = dot(direction, target_normal);
    const double normals_dot = dot(source_normal, target_normal);
    double denominator = 1.0 + u_dot_source;
    if (denominator < denominator_floor) {
      denominator = denominator_floor;
      regularised.denominator = true;
    }
    const double bracket = u_dot_source * u_dot_target + (3.0 - 4.0 * poisson_ratio) * normals_dot -
                           (1.0 - 2.0 * poisson_ratio) * (normals_dot + u_dot_target) / denominator;
    return -compliance * source_force / distance * bracket;
  }

private:
  static Vec3 tangent_of(const Vec3& normal, const Vec3& hint) {
    Vec3 t = hint - dot(hint, normal) * normal;
    if (squared_norm(t) < 1e-24)
      t = std::abs(normal.x) < 0.9 ? cross(normal, Vec3{1, 0, 0}) : cross(normal, Vec3{0, 1, 0});
    return (1.0 / norm(t)) * t;
  }
};

} // namespace mcdem::laws
