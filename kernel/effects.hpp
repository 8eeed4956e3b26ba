#pragma once
// The optional physics of a contact, each a policy with a null version. The contact loop asks
// `if constexpr (Effects::friction)` and the like, so an effect that is off loads no field,
// allocates no history and takes no branch (MODEL.md §2 and §4 for the physics).
#include <string>

namespace mcdem {

namespace effects {
struct NoDamping {
  static constexpr bool enabled = false;
};
struct ViscousDamping { // reads velocities
  static constexpr bool enabled = true;
};
struct NoFriction {
  static constexpr bool enabled = false;
  static constexpr int history_doubles = 0;
};
struct MindlinFriction { // reads velocities and spins; keeps a spring per contact
  static constexpr bool enabled = true;
  static constexpr int history_doubles = 3;
};
struct NoRolling {
  static constexpr bool enabled = false;
};
struct ConstantTorqueRolling { // reads spins
  static constexpr bool enabled = true;
};
struct NoMultiContact {
  static constexpr bool enabled = false;
};
struct MultiContact { // keeps geometry, force and induced sums per candidate contact
  static constexpr bool enabled = true;
};
} // namespace effects

template <class DampingPolicy, class FrictionPolicy, class RollingPolicy, class MultiContactPolicy>
struct EffectSet {
  static constexpr bool damping = DampingPolicy::enabled;
  static constexpr bool friction = FrictionPolicy::enabled;
  static constexpr bool rolling = RollingPolicy::enabled;
  static constexpr bool multi_contact = MultiContactPolicy::enabled;
  static constexpr bool reads_velocity = damping || friction;
  static constexpr bool reads_spin = friction || rolling;
  static constexpr int history_doubles = FrictionPolicy::history_doubles;
};

// What a scene asks for, as plain flags: the run-time side of the EffectSet above.
struct EffectFlags {
  bool damping = true;
  bool friction = true;
  bool rolling = false;
  bool multi_contact = false;

  std::string describe() const;
  bool operator==(const EffectFlags&) const = default;
};

} // namespace mcdem
