#pragma once
// The bulk measures of a periodic cell (docs/user-guide.md, "Probes"): its shape, volume and
// solid fraction, its stress from the contacts' virial and the grains' motion, the pressure,
// and the coordination with and without rattlers, for the probes and the summary.
#include "integrator/simulation.hpp"

#include <array>

namespace mcdem::io {

struct CellMeasures {
  Vec3 length;
  double xy = 0.0, xz = 0.0, yz = 0.0;
  double volume = 0.0, solid_fraction = 0.0;
  // Symmetric part, tension positive like the grains' stress: xx, yy, zz, xy, xz, yz [Pa].
  std::array<double, 6> stress{};
  double pressure = 0.0;                  // −tr σ / 3, positive in compression [Pa]
  double coordination = 0.0;              // 2 × touching grain pairs / grains
  double rattler_free_coordination = 0.0; // the same once rattlers are taken out
  std::size_t rattlers = 0;
};

// From the last evaluation's virial, which the caller asked the simulation for (measure_virial),
// and the contact state.
CellMeasures measure_cell(const Simulation& simulation);

} // namespace mcdem::io
