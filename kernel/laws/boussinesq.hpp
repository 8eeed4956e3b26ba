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

  // Two contacts P and Q of one grain share their distance and direction, so the engine
  // evaluates δ_{Q→P} and δ_{P→Q} together. offset = p_P − p_Q; m the inward normals.
  // Floors are given squared (R*δ of the source contact), which spares a square root.
  struct ContactPair {
    double distance_squared, inverse_distance;
    double u_dot_p, u_dot_q, normals_dot; // u = offset / distance

    static ContactPair of(const Vec3& offset, const Vec3& q_normal, const Vec3& p_normal) {
      const double distance_squared = squared_norm(offset);
      if (distance_squared > 0.0) {
        const double inverse = 1.0 / std::sqrt(distance_squared);
        const Vec3 u = inverse * offset;
        return {distance_squared, inverse, dot(u, p_normal), dot(u, q_normal),
                dot(p_normal, q_normal)};
      }
      // Coincident points have no direction; a tangent of Q's surface is the limit of points
      // approaching within it. The distance floor then sets the magnitude.
      const Vec3 u = tangent_of(q_normal, p_normal);
      return {0.0, 0.0, dot(u, p_normal), dot(u, q_normal), dot(p_normal, q_normal)};
    }

    // δ_{Q→P}; source_scale = γ(1+ν)F_Q/(2πE), squared floor = R*δ of Q.
    double induced_on_first(double nu, double source_scale, double squared_distance_floor,
                            Regularised& flags) const {
      return term(nu, source_scale, squared_distance_floor, u_dot_q, u_dot_p, flags);
    }
    // δ_{P→Q}: the direction from P to Q is −u.
    double induced_on_second(double nu, double source_scale, double squared_distance_floor,
                             Regularised& flags) const {
      return term(nu, source_scale, squared_distance_floor, -u_dot_p, -u_dot_q, flags);
    }

  private:
    double term(double nu, double source_scale, double squared_distance_floor, double u_dot_source,
                double u_dot_target, Regularised& flags) const {
      double inverse = inverse_distance;
      if (distance_squared < squared_distance_floor) {
        inverse = 1.0 / std::sqrt(squared_distance_floor);
        flags.distance = true;
      }
      double denominator = 1.0 + u_dot_source;
      if (denominator < denominator_floor) {
        denominator = denominator_floor;
        flags.denominator = true;
      }
      const double bracket = u_dot_source * u_dot_target + (3.0 - 4.0 * nu) * normals_dot -
                             (1.0 - 2.0 * nu) * (normals_dot + u_dot_target) / denominator;
      return -source_scale * inverse * bracket;
    }
  };

  // δ_{k→c} for one source k and target c; target_minus_source = p_c − p_k.
  static double induced_overlap(double compliance, double poisson_ratio, double source_force,
                                const Vec3& source_normal, const Vec3& target_normal,
                                const Vec3& target_minus_source, double distance_floor,
                                Regularised& regularised) {
    return ContactPair::of(target_minus_source, source_normal, target_normal)
        .induced_on_first(poisson_ratio, compliance * source_force, distance_floor * distance_floor,
                          regularised);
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
