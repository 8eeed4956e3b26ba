#pragma once
// The packing every benchmark measures on: a dense, settled polydisperse packing from the
// generator of `mcdem pack` (packing/packing_generator), the state a quasi-static compression
// leaves behind. Made once per grain count and kept for the run.
#include "integrator/simulation.hpp"

#include <cstddef>

namespace mcdem::bench {

// A set-up on the settled packing: grains at rest at their settled positions, the given
// effects, restitution 0.5, friction 0.5 and rolling friction 0.05; held by six walls, or with
// `periodic` the same recipe packed in a periodic cell.
SimulationSetup settled_setup(std::size_t grain_count, const ModelChoice& effects,
                              const MultiContactSettings& multi_contact = {},
                              bool periodic = false);

// A simulation on that set-up, advanced a few steps so springs and lagged forces are warm.
Simulation settled_simulation(std::size_t grain_count, const ModelChoice& effects,
                              const MultiContactSettings& multi_contact = {},
                              bool periodic = false);

// The gap of the multiple-contact model the benchmarks use: 0.05 r̄, the scene default.
double benchmark_gap();

} // namespace mcdem::bench
