// The whole step (kick, drift, neighbour check and rebuilds, forces, kick) on the settled
// packing: particle-steps per second, and bytes of memory per grain and per contact; held by
// walls, and for the classical model also in a periodic cell.
#include "bench/settled_packing.hpp"
#include "bench/stage_arguments.hpp"
#include "support/model_choices.hpp"

#include "kernel/parallel.hpp"

namespace {

void step(benchmark::State& state, mcdem::ModelChoice effects, bool periodic) {
  const auto grains = static_cast<std::size_t>(state.range(0));
  mcdem::set_thread_count(static_cast<int>(state.range(1)));
  mcdem::MultiContactSettings mc;
  mc.gap = mcdem::bench::benchmark_gap();
  mcdem::Simulation sim = mcdem::bench::settled_simulation(grains, effects, mc, periodic);
  for (auto _ : state)
    sim.step();
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * grains));
  const double bytes = static_cast<double>(sim.memory().total());
  state.counters["bytes_per_grain"] = bytes / static_cast<double>(grains);
  state.counters["bytes_per_contact"] = bytes / static_cast<double>(sim.contact_count());
  state.counters["rebuilds"] = static_cast<double>(sim.rebuild_count());
  // Whose count the contact loop's compaction scales with: beside the contacts, to compare
  // packings whose rows differ (a walled one's surface grains have fewer partners).
  state.counters["list_entries_per_grain"] =
      static_cast<double>(sim.neighbor_list().partners.size()) / static_cast<double>(grains);
  state.counters["contacts_per_grain"] =
      static_cast<double>(sim.contact_count()) / static_cast<double>(grains);
}
BENCHMARK_CAPTURE(step, hertz_mindlin, mcdem::support::model_with(true, true, false, false), false)
    ->Apply(mcdem::bench::grains_and_threads);
BENCHMARK_CAPTURE(step, multi_contact_lagged, mcdem::support::model_with(true, true, false, true),
                  false)
    ->Apply(mcdem::bench::grains_and_threads);
// The same recipe packed in a periodic cell: what the nearest image and the wrapping cost, against
// step/hertz_mindlin (whose walls hold about 4 % fewer list entries at 10⁵ grains).
BENCHMARK_CAPTURE(step, hertz_mindlin_periodic,
                  mcdem::support::model_with(true, true, false, false), true)
    ->Apply(mcdem::bench::grains_and_threads);

} // namespace
