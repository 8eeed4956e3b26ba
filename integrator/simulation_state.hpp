#pragma once
// Everything a Simulation holds that its SimulationSetup does not determine: what a checkpoint
// must keep so that a restored run continues bit for bit as if it had never stopped. Nothing
// here is re-derived on restore, because a rebuild at another step would reorder the grains and
// reassociate the springs differently.
#include "kernel/contact_forces.hpp"
#include "kernel/contact_state.hpp"
#include "kernel/neighbor_list.hpp"
#include "kernel/particles.hpp"

#include <cstdint>
#include <vector>

namespace mcdem {

// The parts of a Wall that change during a run; name, normal, material and motion come from
// the setup.
struct WallState {
  Vec3 point, velocity, force, torque;
};

struct SimulationState {
  Particles particles; // in the current memory order, forces of the last evaluation included
  std::vector<WallState> walls;
  double time = 0.0;
  std::uint64_t step = 0;
  std::uint64_t rebuilds = 0;
  NeighborList neighbor_list;
  ContactState contacts;
  ContactReport report;
  AlignedVector<double> x_at_rebuild, y_at_rebuild, z_at_rebuild;
  std::vector<Vec3> wall_points_at_rebuild;
  double multi_contact_gap = 0.0; // grows during a run with MultiContactSettings::grow_gap
  // A deforming cell: the rebuild test compares the grains with their positions at the last
  // rebuild carried by the cell's deformation since (the cell is a function of time alone).
  std::uint64_t step_at_rebuild = 0;
  bool rebuild_pending = false;
};

} // namespace mcdem
