// Resident memory per grain of a run: the peak the process reached (getrusage) above what it
// held before the packing was made, divided by the grain count, next to the engine's own count
// of its arrays (Simulation::memory()). The run goes on until the neighbour list has been rebuilt
// twice after the start, so the peak includes a rebuild's transient arrays (the carried pairs
// beside the new list and springs, docs/architecture.md "Memory"). It also prints how long the
// steps took, rebuilds included: where large arrays come from (tuning::mapped_array_bytes) trades
// the one against the other.
//
//   memory_per_grain [grains] [threads] [most steps]
//
// The packing is the jittered lattice of the tests (support/random_packing.hpp) at a spacing of
// one mean diameter: its grains push apart from small overlaps, so the list is rebuilt within a
// few dozen steps. mcdem pack's settled packings have a similar number of list entries per grain
// (the program prints it).
#include "kernel/parallel.hpp"
#include "kernel/peak_resident.hpp"
#include "support/random_packing.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>

using namespace mcdem;

int main(int argc, char** argv) {
  const std::size_t grains = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 1000000;
  if (argc > 2) set_thread_count(std::atoi(argv[2]));
  const std::uint64_t most_steps = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 400;
  const auto before = static_cast<double>(peak_resident_bytes());

  support::PackingOptions packing;
  packing.grain_count = grains;
  packing.spacing = 1.0;
  packing.seed = 1;
  support::PackingScene scene;
  SimulationSetup setup = support::packing_setup(packing, scene);
  setup.record_first_evaluation = false; // as `mcdem run` without contact fields in its frames
  const auto after_setup = static_cast<double>(peak_resident_bytes());
  Simulation sim(std::move(setup));
  const auto after_start = static_cast<double>(peak_resident_bytes());
  const std::uint64_t start_rebuilds = sim.rebuild_count();
  std::uint64_t steps = 0;
  const auto started = std::chrono::steady_clock::now();
  while (sim.rebuild_count() < start_rebuilds + 2 && steps < most_steps)
    sim.step(), ++steps;
  const std::chrono::duration<double> stepping = std::chrono::steady_clock::now() - started;
  const auto peak = static_cast<double>(peak_resident_bytes());

  const double n = static_cast<double>(sim.particles().size());
  const MemoryUse m = sim.memory();
  std::printf("grains %zu, threads %d, steps %llu, rebuilds after the start %llu\n",
              sim.particles().size(), thread_count(), static_cast<unsigned long long>(steps),
              static_cast<unsigned long long>(sim.rebuild_count() - start_rebuilds));
  std::printf("list entries per grain %.2f, contacts per grain %.2f\n",
              static_cast<double>(sim.neighbor_list().partners.size()) / n,
              2.0 * static_cast<double>(sim.contact_count()) / n);
  std::printf("engine arrays [B/grain]: particles %.1f, neighbour list %.1f, contact state %.1f, "
              "cell grid %.1f, total %.1f\n",
              m.particles / n, m.neighbor_list / n, m.contact_state / n, m.cell_grid / n,
              m.total() / n);
  std::printf("peak resident above the start [B/grain]: the set-up made %.1f, the simulation "
              "made %.1f, the run %.1f\n",
              (after_setup - before) / n, (after_start - before) / n, (peak - before) / n);
  std::printf("peak resident of the process %.1f MB\n", peak / 1e6);
  std::printf("the steps took %.3f s, rebuilds included\n", stepping.count());
  return 0;
}
