#pragma once
// Induced overlap of the multiple-contact model, docs/model.md §4 (Brodu, Dijksman & Behringer,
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
  // outside the surface at k, which on a sphere only two contact points closer than about half
  // the difference of their overlaps come near (inside the source's patch, docs/model.md §4), so
  // its denominator is floored at denominator_floor.
  static constexpr double denominator_floor = 1e-3;

  struct Regularised {
    bool distance = false;
    bool denominator = false;
  };

  // 1 + u·m_k raised to its floor.
  static double floored_denominator(double u_dot_source) {
    const double shifted = 1.0 + u_dot_source;
    return shifted > denominator_floor ? shifted : denominator_floor;
  }

  // −scale / d · bracket, given u·m_k, u·m_c, m_k·m_c, 1/d (already lowered to 1/floor where d is
  // below the floor) and 1/floored_denominator; scale = γ(1+ν)F_k/(2πE). Free of branches and
  // divisions, so that a loop over the contact pairs of a grain vectorises and shares them. Real
  // is double, or float for the mixed-precision sums.
  template <class Real>
  static Real term(Real u_dot_source, Real u_dot_target, Real normals_dot, Real inverse_distance,
                   Real inverse_denominator, Real source_scale, Real poisson_ratio) {
    const Real bracket =
        u_dot_source * u_dot_target + (Real(3) - Real(4) * poisson_ratio) * normals_dot -
        (Real(1) - Real(2) * poisson_ratio) * (normals_dot + u_dot_target) * inverse_denominator;
    return -source_scale * inverse_distance * bracket;
  }

  // δ_{k→c} for one source k and target c; target_minus_source = p_c − p_k.
  static double induced_overlap(double compliance, double poisson_ratio, double source_force,
                                const Vec3& source_normal, const Vec3& target_normal,
                                const Vec3& target_minus_source, double distance_floor,
                                Regularised& regularised) {
    const double distance = norm(target_minus_source);
    // Coincident points have no direction; a tangent of the source surface is the limit of
    // points approaching within it.
    const Vec3 u = distance > 0.0 ? (1.0 / distance) * target_minus_source
                                  : tangent_of(source_normal, target_normal);
    double inverse_distance = distance > 0.0 ? 1.0 / distance : HUGE_VAL;
    if (distance < distance_floor) {
      inverse_distance = 1.0 / distance_floor;
      regularised.distance = true;
    }
    const double u_dot_source = dot(u, source_normal);
    regularised.denominator = 1.0 + u_dot_source < denominator_floor;
    return term(u_dot_source, dot(u, target_normal), dot(source_normal, target_normal),
                inverse_distance, 1.0 / floored_denominator(u_dot_source),
                compliance * source_force, poisson_ratio);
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
