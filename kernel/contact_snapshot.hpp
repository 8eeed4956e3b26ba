#pragma once
// The contact network at one instant, for output: each touching pair once and each grain–wall
// contact, with the forces of the run's own contact law, and the per-grain stress tensor built
// from them. The engine keeps no per-contact force, so they are evaluated again here from the
// stored state, without advancing it.
#include "contact_state.hpp"
#include "effects.hpp"
#include "materials.hpp"
#include "neighbor_list.hpp"
#include "particles.hpp"
#include "walls.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace mcdem {

struct GrainContactRecord {
  std::uint32_t a = 0, b = 0;     // memory indices, a < b
  Vec3 point;                     // middle of the overlap along the centre line
  Vec3 normal_force;              // on a (b gets the opposite), damping included
  Vec3 tangential_force;          // on a
  double overlap = 0.0;           // δ_L
  double effective_overlap = 0.0; // δ the law saw: δ_eff with the multiple-contact model, else δ_L
};

struct WallContactRecord {
  std::uint32_t grain = 0, wall = 0;
  Vec3 point;
  Vec3 normal_force; // on the grain
  Vec3 tangential_force;
  double overlap = 0.0;
  double effective_overlap = 0.0;
};

// Row-major σ_kl = (1/V) Σ_c s_c,k F_c,l: the lever s_c points from the centre to the contact
// and F_c is the force on the grain, so a grain squeezed by its contacts has a negative trace
// (tension positive, the sign of continuum mechanics).
using StressTensor = std::array<double, 9>;

struct ContactSnapshot {
  std::vector<GrainContactRecord> grain_contacts; // in memory order of a, then of b
  std::vector<WallContactRecord> wall_contacts;   // in memory order of the grain
  std::vector<StressTensor> stress;               // per grain in memory order, if asked for
};

struct SnapshotInputs {
  const Particles& particles;
  const std::vector<Wall>& walls;
  const MaterialTable& materials;
  const NeighborList& list;
  const ContactState& state;
  const EffectFlags& effects;
  // The forces of a step were evaluated before its closing half kick; the velocities they saw
  // are recovered by undoing that kick (dt/2 after a step, 0 before the first).
  double kick_to_undo = 0.0;
};

// Forces equal the engine's to rounding, except for sliding contacts with tangential damping,
// whose direction is recomputed from the spring the Coulomb cap left (README.md, "Contact forces").
ContactSnapshot take_contact_snapshot(const SnapshotInputs& in, bool contacts, bool stress);

} // namespace mcdem
