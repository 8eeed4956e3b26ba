// Neighbour update, first half: the counting sort of grains into cells.
#include "bench/settled_packing.hpp"
#include "bench/stage_arguments.hpp"
#include "support/model_choices.hpp"

#include "kernel/cell_grid.hpp"
#include "kernel/parallel.hpp"

namespace {

void cell_grid_build(benchmark::State& state) {
  const auto grains = static_cast<std::size_t>(state.range(0));
  mcdem::set_thread_count(static_cast<int>(state.range(1)));
  const mcdem::Simulation sim = mcdem::bench::settled_simulation(
      grains, mcdem::support::model_with(true, true, false, false));
  mcdem::CellGrid grid;
  const double cell = 2.0 * 1.2e-3 + sim.skin();
  for (auto _ : state) {
    grid.build(sim.particles(), cell);
    benchmark::DoNotOptimize(grid);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * grains));
  // What the neighbour rows test per grain: every grain of its cell's 27-cell stencil (the
  // report's count of the rows' arithmetic, docs/performance.md).
  double candidates = 0.0;
  for (std::size_t c = 0; c < grid.cell_count(); ++c) {
    std::uint32_t stencil = 0;
    grid.for_each_run_around_cell(
        c, [&](std::uint32_t first, std::uint32_t last) { stencil += last - first; });
    candidates += static_cast<double>(stencil) * (grid.cell_start(c + 1) - grid.cell_start(c));
  }
  state.counters["candidates_per_grain"] = candidates / static_cast<double>(grains);
}
BENCHMARK(cell_grid_build)->Apply(mcdem::bench::grains_and_threads);

} // namespace
