#pragma once
// The normal slot: the elastic force of an overlap, the tangent stiffness that the damping slot
// scales, and the contact radius a = √(R*δ) that the tangential slot and the multiple-contact
// floors use. Each policy names itself for scenes and `mcdem check`, and supplies what the run's
// set-up needs of it: the damping factor that gives a restitution, the stored energy, and the
// time-step bound (integrator/time_step.hpp).
#include "kernel/laws/hertz.hpp"
#include "kernel/laws/hooke.hpp"
#include "kernel/materials.hpp"
#include "needs.hpp"

#include <cmath>
#include <string_view>

namespace mcdem::model {

// What bounds the time step of a law (integrator/time_step.hpp): the Rayleigh time of the
// smallest grain, which sets the Hertz contact's stiffest oscillation, or the period of a spring
// whose stiffness does not depend on the material.
enum class TimeStepBasis { rayleigh_time, spring_period };

struct NormalResponse {
  double elastic_force;  // F_el ≥ 0, what the multiple-contact sums call the contact's force
  double stiffness;      // S_n = dF_el/dδ
  double contact_radius; // a = √(R*δ)
};

struct HertzNormal {
  static constexpr std::string_view name = "hertz";
  static constexpr Needs needs{};
  static constexpr TimeStepBasis time_step_basis = TimeStepBasis::rayleigh_time;

  static NormalResponse respond(const PairConstants& pair, double effective_radius,
                                double overlap) {
    const double sqrt_radius_overlap = std::sqrt(effective_radius * overlap);
    return {laws::Hertz::elastic_force(pair.effective_modulus, sqrt_radius_overlap, overlap),
            laws::Hertz::normal_stiffness(pair.effective_modulus, sqrt_radius_overlap),
            sqrt_radius_overlap};
  }
  static double damping_factor(double restitution) {
    return laws::Hertz::damping_factor(restitution);
  }
  static double elastic_energy(const PairConstants& pair, double effective_radius, double overlap) {
    return laws::Hertz::elastic_energy(pair.effective_modulus, effective_radius, overlap);
  }
};

struct HookeNormal {
  static constexpr std::string_view name = "hooke";
  static constexpr Needs needs{};
  static constexpr TimeStepBasis time_step_basis = TimeStepBasis::spring_period;

  static NormalResponse respond(const PairConstants& pair, double effective_radius,
                                double overlap) {
    return {laws::Hooke::elastic_force(pair.normal_stiffness, overlap), pair.normal_stiffness,
            std::sqrt(effective_radius * overlap)};
  }
  static double damping_factor(double restitution) {
    return laws::Hooke::damping_factor(restitution);
  }
  static double elastic_energy(const PairConstants& pair, double, double overlap) {
    return laws::Hooke::elastic_energy(pair.normal_stiffness, overlap);
  }
};

} // namespace mcdem::model
