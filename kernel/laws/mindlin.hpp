#pragma once
// Mindlin tangential spring with Coulomb limit, docs/model.md §2 (LIGGGHTS "tangential history").
// The spring ξ is the tangential displacement of grain a's contact point relative to b's,
// accumulated while the contact lasts; the force on a is −S_t ξ − γ_t v_t, capped at μ|F_n|.
#include "../vec3.hpp"

#include <cmath>

namespace mcdem::laws {

struct Mindlin {
  // S_t = 8 G* √(R*δ).
  static double tangential_stiffness(double effective_shear_modulus, double sqrt_radius_overlap) {
    return 8.0 * effective_shear_modulus * sqrt_radius_overlap;
  }

  // Turns the spring into the current tangent plane, keeping its length, so that a pair turning
  // rigidly keeps its stored force instead of losing the part along the new normal. Written with
  // selects, not branches, so that batches of contacts vectorise (kernel/contact_batch.hpp).
  static Vec3 rotate_into_tangent_plane(const Vec3& spring, const Vec3& normal) {
    const double length_squared = squared_norm(spring);
    const Vec3 projected = spring - dot(spring, normal) * normal;
    const double projected_squared = squared_norm(projected);
    const double scale = std::sqrt(length_squared / projected_squared);
    const auto pick = [&](double kept, double rotated) {
      return length_squared == 0.0 ? kept : projected_squared == 0.0 ? 0.0 : scale * rotated;
    };
    return {pick(spring.x, projected.x), pick(spring.y, projected.y), pick(spring.z, projected.z)};
  }

  struct Result {
    Vec3 force; // on a
    bool sliding;
  };

  // Advances the spring by v_t dt and returns the tangential force on a. When the trial force
  // exceeds μ|F_n| the force is scaled onto the Coulomb circle and the spring shortened so that
  // |S_t ξ| = μ|F_n|, as docs/model.md prescribes.
  static Result force(Vec3& spring, const Vec3& tangential_velocity, double stiffness,
                      double damping, double friction, double normal_force_magnitude, double dt) {
    spring += dt * tangential_velocity;
    const Vec3 trial = -stiffness * spring - damping * tangential_velocity;
    const double limit = friction * normal_force_magnitude;
    const double trial_squared = squared_norm(trial);
    const bool sliding = !(trial_squared <= limit * limit);
    // Multiplying by exactly 1 leaves a sticking contact's values unchanged to the bit.
    const double force_scale = sliding ? limit / std::sqrt(trial_squared) : 1.0;
    const double spring_force = stiffness * norm(spring);
    const double spring_scale = sliding && spring_force > limit ? limit / spring_force : 1.0;
    spring *= spring_scale;
    return {force_scale * trial, sliding};
  }
};

} // namespace mcdem::laws
