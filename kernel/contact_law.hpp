#pragma once
// The force of one contact, written once for grain–grain and grain–wall contacts and for the
// classical and the multiple-contact model: the caller supplies the overlap the law sees
// (δ_L or δ_eff) and the geometry, in canonical order (a is the lower index, or the grain when b
// is a wall), so the two sides of a pair run this very code on the very same inputs and get
// forces that are exact negatives of each other.
#include "effects.hpp"
#include "laws/hertz.hpp"
#include "laws/mindlin.hpp"
#include "laws/rolling_resistance.hpp"
#include "laws/viscous_damping.hpp"
#include "materials.hpp"
#include "vec3.hpp"

#include <cmath>

namespace mcdem {

struct ContactGeometry {
  Vec3 normal;    // unit, from a towards b
  double overlap; // δ the force law sees, > 0
  double lever_a; // from a's centre to the contact point, along +normal
  double lever_b; // from b's centre to the contact point, along −normal (0 for a wall)
};

struct BodyMotion {
  Vec3 velocity;
  Vec3 spin;
};

struct ContactForce {
  Vec3 force_on_a;          // normal plus tangential
  Vec3 tangential_on_a;     // for the torques: a gets lever_a n × F_t, b gets lever_b n × F_t
  Vec3 rolling_torque_on_a; // b gets the opposite
  double elastic_normal_force;
};

template <class Effects>
inline ContactForce contact_force(const ContactGeometry& g, const BodyMotion& a,
                                  const BodyMotion& b, double effective_radius,
                                  double effective_mass, const PairConstants& pair, Vec3& spring,
                                  double dt) {
  const double sqrt_radius_overlap = std::sqrt(effective_radius * g.overlap);
  const double elastic =
      laws::Hertz::elastic_force(pair.effective_modulus, sqrt_radius_overlap, g.overlap);
  ContactForce out{};
  out.elastic_normal_force = elastic;

  // Velocity of a's material at the contact point relative to b's.
  Vec3 relative_velocity{};
  if constexpr (Effects::reads_velocity) {
    relative_velocity = a.velocity - b.velocity;
    if constexpr (Effects::friction) {
      relative_velocity += cross(a.spin, g.lever_a * g.normal);
      relative_velocity += cross(b.spin, g.lever_b * g.normal);
    }
  }
  const double approach_speed = dot(relative_velocity, g.normal); // −v_n of MODEL.md, > 0 closing

  // MODEL.md §2: F_n = −(k_n δ − γ_n v_n) n on a.
  double normal_magnitude = elastic;
  double damping_coefficient = 0.0;
  if constexpr (Effects::damping) {
    const double stiffness =
        laws::Hertz::normal_stiffness(pair.effective_modulus, sqrt_radius_overlap);
    damping_coefficient =
        laws::ViscousDamping::coefficient(pair.damping_factor, stiffness, effective_mass);
    normal_magnitude += damping_coefficient * approach_speed;
  }
  out.force_on_a = -normal_magnitude * g.normal;

  if constexpr (Effects::friction) {
    const Vec3 tangential_velocity = relative_velocity - approach_speed * g.normal;
    spring = laws::Mindlin::rotate_into_tangent_plane(spring, g.normal);
    const double stiffness =
        laws::Mindlin::tangential_stiffness(pair.effective_shear_modulus, sqrt_radius_overlap);
    double tangential_damping = 0.0;
    if constexpr (Effects::damping)
      tangential_damping =
          laws::ViscousDamping::coefficient(pair.damping_factor, stiffness, effective_mass);
    const Vec3 tangential =
        laws::Mindlin::force(spring, tangential_velocity, stiffness, tangential_damping,
                             pair.friction, std::abs(normal_magnitude), dt)
            .force;
    // Component by component: a whole-struct copy here stops GCC vectorising contact batches.
    out.tangential_on_a.x = tangential.x;
    out.tangential_on_a.y = tangential.y;
    out.tangential_on_a.z = tangential.z;
    out.force_on_a += tangential;
  } else {
    (void)spring;
    (void)dt;
  }

  if constexpr (Effects::rolling) {
    out.rolling_torque_on_a =
        laws::RollingResistance::torque(a.spin - b.spin, g.normal, pair.rolling_friction,
                                        effective_radius, std::abs(normal_magnitude));
  }
  return out;
}

} // namespace mcdem
