// Neighbour update, second half: the Verlet rows from the cell grid, the reorder of the grains
// along the space-filling curve that precedes it, and the contact history carried from the old
// list to the new one after it.
#include "bench/settled_packing.hpp"
#include "bench/stage_arguments.hpp"
#include "support/model_choices.hpp"

#include "kernel/neighbor_list.hpp"
#include "kernel/parallel.hpp"
#include "kernel/space_filling_order.hpp"

#include <numeric>

namespace {

void neighbor_list_build(benchmark::State& state) {
  const auto grains = static_cast<std::size_t>(state.range(0));
  mcdem::set_thread_count(static_cast<int>(state.range(1)));
  const mcdem::Simulation sim = mcdem::bench::settled_simulation(
      grains, mcdem::support::model_with(true, true, false, false));
  mcdem::CellGrid grid;
  std::size_t entries = 0;
  for (auto _ : state) {
    const auto list = mcdem::build_neighbor_list(sim.particles(), sim.walls(), sim.skin(), grid);
    entries = list.partners.size();
    benchmark::DoNotOptimize(entries);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * grains));
  state.counters["entries_per_grain"] = static_cast<double>(entries) / static_cast<double>(grains);
}
BENCHMARK(neighbor_list_build)->Apply(mcdem::bench::grains_and_threads);

void space_filling_reorder(benchmark::State& state) {
  const auto grains = static_cast<std::size_t>(state.range(0));
  mcdem::set_thread_count(static_cast<int>(state.range(1)));
  const mcdem::Simulation sim = mcdem::bench::settled_simulation(
      grains, mcdem::support::model_with(true, true, false, false));
  mcdem::Particles particles = sim.particles();
  for (auto _ : state) {
    const auto order = mcdem::space_filling_order(particles);
    particles.permute(order);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * grains));
}
BENCHMARK(space_filling_reorder)->Apply(mcdem::bench::grains_and_threads);

// What a rebuild does with the contact state around the new list: takes out the pairs that
// carry a spring (ContactState::release), then lays the state out for the new list and gives
// every pair found in both its spring (ContactState::rebuild). The new list is the old one and
// the order the identity, as for a settled packing whose grains have barely moved; the copy of
// the state that each call starts from is made outside the timing.
void contact_history_carry(benchmark::State& state) {
  const auto grains = static_cast<std::size_t>(state.range(0));
  mcdem::set_thread_count(static_cast<int>(state.range(1)));
  const mcdem::Simulation sim = mcdem::bench::settled_simulation(
      grains, mcdem::support::model_with(true, true, false, false));
  const mcdem::NeighborList& list = sim.neighbor_list();
  const mcdem::ContactHistory& kept = sim.selected_model().history;
  mcdem::AlignedVector<std::uint32_t> identity(grains);
  std::iota(identity.begin(), identity.end(), 0u);
  mcdem::ContactState carried;
  mcdem::NeighborList old_list;
  for (auto _ : state) {
    state.PauseTiming();
    carried = sim.contact_state();
    old_list = list;
    state.ResumeTiming();
    carried.rebuild(carried.release(std::move(old_list), kept), list, identity, kept);
    benchmark::DoNotOptimize(carried.grain_springs.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * grains));
}
BENCHMARK(contact_history_carry)->Apply(mcdem::bench::grains_and_threads);

} // namespace
