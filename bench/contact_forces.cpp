// Stage two of the classical model: the Hertz–Mindlin forces of every contact, each grain
// summing its own row. Items are grain-steps; the counter gives contacts per grain.
#include "settled_packing.hpp"
#include "stage_arguments.hpp"

#include "kernel/effect_registry.hpp"
#include "kernel/parallel.hpp"

#include <variant>

namespace {

void classical_contact_forces(benchmark::State& state) {
  const auto grains = static_cast<std::size_t>(state.range(0));
  mcdem::set_thread_count(static_cast<int>(state.range(1)));
  const mcdem::EffectFlags effects{true, true, false, false};
  const mcdem::Simulation sim = mcdem::bench::settled_simulation(grains, effects);
  mcdem::Particles particles = sim.particles();
  std::vector<mcdem::Wall> walls = sim.walls();
  mcdem::ContactState contacts = sim.contact_state();
  const mcdem::ForceSettings settings{{}, sim.dt(), {}};
  auto loop = mcdem::select_contact_forces(effects);
  for (auto _ : state) {
    std::visit(
        [&](auto& forces) {
          forces.evaluate(particles, walls, sim.materials(), sim.neighbor_list(), contacts,
                          settings);
        },
        loop);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * grains));
  state.counters["contacts_per_grain"] =
      2.0 * static_cast<double>(sim.contact_count()) / static_cast<double>(grains);
}
BENCHMARK(classical_contact_forces)->Apply(mcdem::bench::grains_and_threads);

} // namespace
