// Stage two of the multiple-contact model, first half: the geometry of every candidate, the
// induced-displacement sums and (iterated) the sweeps to the fixed point. Items are grain-steps.
#include "bench/settled_packing.hpp"
#include "bench/stage_arguments.hpp"
#include "support/model_choices.hpp"

#include "kernel/model/normal.hpp"
#include "kernel/multi_contact_coupling.hpp"
#include "kernel/parallel.hpp"
#include "kernel/tuning.hpp"

namespace {

// The Boussinesq terms the double sums compute and the lanes they take, per grain, for the
// performance report's bound (bench/report.py, stage_needs): every source (a candidate that
// pushes) against every other candidate of its grain, and the lanes of the chunks of eight
// (four for a last chunk of at most four, kernel/tuning.hpp) that the sums run over a grain's
// row entries and walls.
struct SumWork {
  double terms = 0.0, lanes = 0.0;
};

SumWork sum_work(const mcdem::NeighborList& list, const mcdem::MultiContactRows& rows, double gap) {
  constexpr std::size_t width = mcdem::tuning::multi_contact_target_lanes,
                        half = mcdem::tuning::multi_contact_half_lanes;
  SumWork work;
  for (std::size_t i = 0; i < list.size(); ++i) {
    std::size_t candidates = 0, sources = 0;
    const auto count = [&](double overlap, double force) {
      candidates += overlap > -gap;
      sources += overlap > -gap && force > 0.0;
    };
    for (std::uint32_t s = list.offsets[i]; s < list.offsets[i + 1]; ++s)
      count(rows.overlap[s], rows.elastic_force[s]);
    for (std::uint32_t w = list.wall_offsets[i]; w < list.wall_offsets[i + 1]; ++w)
      count(rows.wall_overlap[w], rows.wall_elastic_force[w]);
    const std::size_t entries =
        list.offsets[i + 1] - list.offsets[i] + list.wall_offsets[i + 1] - list.wall_offsets[i];
    // Each chunk starts where the last ended, so the lanes are where the last chunk ends.
    std::size_t lanes = 0;
    while (lanes < entries)
      lanes += entries - lanes > half ? width : half;
    work.terms += static_cast<double>(sources * (candidates - 1));
    work.lanes += static_cast<double>(sources * lanes);
  }
  const auto grains = static_cast<double>(list.size());
  return {work.terms / grains, work.lanes / grains};
}

void multi_contact_stage(benchmark::State& state, mcdem::Coupling coupling,
                         mcdem::SumPrecision precision) {
  const auto grains = static_cast<std::size_t>(state.range(0));
  mcdem::set_thread_count(static_cast<int>(state.range(1)));
  mcdem::MultiContactSettings mc;
  mc.coupling = coupling;
  mc.precision = precision;
  mc.gap = mcdem::bench::benchmark_gap();
  mc.tolerance = 1e-6;
  const mcdem::Simulation sim = mcdem::bench::settled_simulation(
      grains, mcdem::support::model_with(true, true, false, true), mc);
  mcdem::MultiContactRows rows = sim.contact_state().multi;
  const mcdem::MultiContactInputs in{sim.particles(), sim.walls(), sim.materials(),
                                     sim.neighbor_list(), sim.domain()};
  mcdem::MultiContactReport report;
  const mcdem::MultiContactOverlaps overlaps =
      precision == mcdem::SumPrecision::mixed
          ? &mcdem::multi_contact_overlaps<mcdem::SumPrecision::mixed, mcdem::model::HertzNormal>
          : &mcdem::multi_contact_overlaps<mcdem::SumPrecision::double_precision,
                                           mcdem::model::HertzNormal>;
  for (auto _ : state) {
    overlaps(in, mc, rows, report);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * grains));
  state.counters["sweeps"] = report.sweeps;
  const SumWork work = sum_work(sim.neighbor_list(), rows, mc.gap);
  state.counters["terms_per_grain"] = work.terms;
  state.counters["lanes_per_grain"] = work.lanes;
}
constexpr auto in_double = mcdem::SumPrecision::double_precision;
constexpr auto mixed = mcdem::SumPrecision::mixed;
BENCHMARK_CAPTURE(multi_contact_stage, lagged, mcdem::Coupling::lagged, in_double)
    ->Apply(mcdem::bench::grains_and_threads);
BENCHMARK_CAPTURE(multi_contact_stage, iterated, mcdem::Coupling::iterated, in_double)
    ->Apply(mcdem::bench::grains_and_threads);
BENCHMARK_CAPTURE(multi_contact_stage, lagged_mixed, mcdem::Coupling::lagged, mixed)
    ->Apply(mcdem::bench::grains_and_threads);
BENCHMARK_CAPTURE(multi_contact_stage, iterated_mixed, mcdem::Coupling::iterated, mixed)
    ->Apply(mcdem::bench::grains_and_threads);

} // namespace
