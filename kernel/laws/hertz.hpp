#pragma once
// Hertz normal contact, docs/model.md §2 (Johnson, Contact Mechanics, eq. 4.23).
//
// Every contact law in kernel/laws/ is a stateless struct of static inline functions of scalars:
// no storage, no loops, no knowledge of particles. The slot policies of kernel/model/ say when
// the contact loop calls them (docs/architecture.md, "Adding a contact law").
#include <cmath>
#include <numbers>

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

  // The factor f of the damping γ = f √(S_n m*) that gives restitution e with the Hertz tangent
  // stiffness S_n (Tsuji et al. 1992, as LIGGGHTS' hertz model): f = −2 √(5/6) β with
  // β = ln e / √(ln² e + π²).
  static double damping_factor(double restitution) {
    const double log_e = std::log(restitution);
    const double beta = log_e / std::sqrt(log_e * log_e + std::numbers::pi * std::numbers::pi);
    return -2.0 * std::sqrt(5.0 / 6.0) * beta;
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
