#pragma once
// The particle fields a slot's law reads beyond the contact geometry. The contact model is the
// union of its slots' needs, and the batch loaders copy or gather exactly those fields, so that
// a law that is off costs no load.
namespace mcdem::model {

struct Needs {
  bool velocity = false; // relative velocity at the contact
  bool spin = false;     // angular velocities
  bool mass = false;     // the effective mass m*

  constexpr Needs operator|(const Needs& o) const {
    return {velocity || o.velocity, spin || o.spin, mass || o.mass};
  }
};

} // namespace mcdem::model
