#pragma once
// Brings frictionless spheres inside fixed walls to rest at a minimum of their Hertz contact
// energy, U = Σ √R* δ^{5/2} up to the material's factor (8/15) E*, with FIRE, the "fast inertial
// relaxation engine" (Bitzek et al., Phys. Rev. Lett. 97, 170201, 2006, with the FIRE 2.0
// corrections of Guénolé et al., Comput. Mater. Sci. 175, 109584, 2020): damped dynamics that
// mixes the velocity towards the force and lengthens its step while the energy keeps falling.
// For a static packing this converges far sooner than inertial DEM, whose step must resolve the
// contact oscillation and whose damping removes energy only at a restitution-given rate.
//
// The forces are the engine's: its contact loop (kernel/contact_loop.hpp) with the Hertz normal
// law and no damping, friction or rolling, on one material for grains and walls. E* is then the
// same for every contact and drops out of the minimum: the positions found are the static
// equilibrium of any Hertz material. Each grain gets a fictitious mass proportional to its
// radius, which makes every grain's contact frequency the same (Hertz stiffness grows like r at
// a given δ/r), so a small grain does not set the step of all. The result is the same for any
// thread count: the loop's forces are, and the sums over the grains run in grain order.
#include "kernel/domain.hpp"
#include "kernel/materials.hpp"
#include "kernel/particles.hpp"
#include "kernel/walls.hpp"

#include <cstdint>
#include <vector>

namespace mcdem {

struct RelaxationSettings {
  // Converged when the root mean square of the grains' net forces is below this fraction of
  // the mean contact force.
  double force_tolerance = 1e-4;
  // Converged, as a loose packing, when no contact overlaps by more than this fraction of
  // r_i + r_j: there is nothing left to balance.
  double loose_overlap = 1e-7;
  std::uint64_t max_iterations = 200000;
  double skin = 0.0; // [m] neighbour-list margin; rebuilt when a grain has moved half of it
};

struct RelaxationReport {
  std::uint64_t iterations = 0;
  std::uint64_t rebuilds = 0;
  double residual = 0.0; // last rms net force over the mean contact force (0 when loose)
  bool converged = false;
  bool loose = false; // converged with no overlap left
  // Of the last evaluation, as packing/packing_measures defines them, so that a caller
  // need not build another neighbour list to know them.
  double coordination = 0.0; // grain contacts per grain
  double mean_overlap = 0.0; // δ / r̄ over touching pairs
};

// Moves the grains, which with the walls are all of material 0, `material` (velocities are used as
// FIRE's and left at zero, forces left as the last evaluation's, memory reordered along a
// space-filling curve at the start).
// In a periodic domain the grains interact through its faces and are wrapped back into it at
// each list rebuild (no image counts: a packing has no history to unwrap).
RelaxationReport relax_overlaps(Particles& particles, const std::vector<Wall>& walls,
                                const Material& material, const RelaxationSettings& settings,
                                const Domain& domain = {});

} // namespace mcdem
