#pragma once
// Hertz normal contact, MODEL.md §2 (Johnson, Contact Mechanics, eq. 4.23).
//
// This header is the pattern for every contact law in kernel/laws/: a stateless struct of static
// inline functions of scalars, no storage, no loops, no knowledge of particles. A new law is a new
// header like this one plus a policy in kernel/effects.hpp that says when the loop calls it.
#include <cmath>

namespace mcdem::laws {

struct Hertz {
  // F_el = (4/3) E* √R* δ^{3/2}; given √(R*δ) (shared with the stiffnesses below) this is
  // (4/3) E* √(R*δ) δ.
  static double elastic_force(double effective_modulus, double sqrt_radius_overlap,
                              double overlap) {
    return 4.0 / 3.0 * effective_modulus * sqrt_radius_overlap * overlap;
  }

  // S_n = dF_el/dδ = 2 E* √(R*δ): the tangent stiffness that sets the damping and the time step.
  static double normal_stiffness(double effective_modulus, double sqrt_radius_overlap) {
    return 2.0 * effective_modulus * sqrt_radius_overlap;
  }

  // U = (8/15) E* √R* δ^{5/2}, the work stored in the contact.
  static double elastic_energy(double effective_modulus, double effective_radius, double overlap) {
    return 8.0 / 15.0 * effective_modulus * std::sqrt(effective_radius) * std::pow(overlap, 2.5);
  }

  // Contact radius a = √(R*δ): the size of the patch, inside which a point-force picture fails.
  static double contact_radius(double effective_radius, double overlap) {
    return std::sqrt(effective_radius * overlap);
  }

  // t_c = 2.87 (m*² / (R* E*² v₀))^{1/5} for an elastic impact at speed v₀ (Johnson eq. 11.24).
  static double contact_time(double effective_mass, double effective_radius,
                             double effective_modulus, double impact_speed) {
    return 2.87 *
           std::pow(effective_mass * effective_mass /
                        (effective_radius * effective_modulus * effective_modulus * impact_speed),
                    0.2);
  }
};

} // namespace mcdem::laws
