#pragma once
// Linear (Hooke) normal contact, docs/model.md §2: a spring of stiffness k set by the scene, the
// model of LAMMPS' gran/hooke/history. With viscous damping c = −2β √(k m*) (β of the
// restitution, as for Hertz, without Hertz's √(5/6)) the pair is a damped linear oscillator, so
// the restitution is e exactly at any impact speed and the contact lasts π/ω_d.
#include <cmath>
#include <numbers>

namespace mcdem::laws {

struct Hooke {
  // F_el = k δ.
  static double elastic_force(double stiffness, double overlap) { return stiffness * overlap; }

  // U = k δ² / 2.
  static double elastic_energy(double stiffness, double overlap) {
    return 0.5 * stiffness * overlap * overlap;
  }

  // Half the period of the undamped spring, π √(m*/k): how long an elastic impact lasts,
  // whatever the impact speed.
  static double contact_time(double effective_mass, double stiffness) {
    return std::numbers::pi * std::sqrt(effective_mass / stiffness);
  }

  // The factor f of c = f √(k m*) that gives restitution e: the damped oscillator
  // m* δ'' + c δ' + k δ = 0 leaves the contact (δ = 0 again) after π/ω_d with its speed
  // multiplied by exp(−ζ π/√(1 − ζ²)), ζ = c / (2√(k m*)); solving for e gives ζ = −β.
  static double damping_factor(double restitution) {
    const double log_e = std::log(restitution);
    const double beta = log_e / std::sqrt(log_e * log_e + std::numbers::pi * std::numbers::pi);
    return -2.0 * beta;
  }
};

} // namespace mcdem::laws
