// What one core of the machine it runs on can do at most, for the bound the contact stage is
// compared with (docs/performance.md): streaming bandwidth from memory (a triad on arrays far
// larger than the caches), and the rates of vectorised double multiply-adds (no fused multiply-add:
// the engine is built with -ffp-contract=off), square roots and divisions on data in L1.
#include <benchmark/benchmark.h>

#include "kernel/aligned_vector.hpp"

#include <cmath>

namespace {

void memory_triad(benchmark::State& state) {
  const std::size_t n = 32u << 20; // 3 arrays of 256 MiB
  mcdem::AlignedVector<double> a(n, 1.0), b(n, 2.0), c(n, 3.0);
  for (auto _ : state) {
    double* __restrict pa = a.data();
    const double* __restrict pb = b.data();
    const double* __restrict pc = c.data();
    for (std::size_t i = 0; i < n; ++i)
      pa[i] = pb[i] + 0.5 * pc[i];
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * 3 * n * sizeof(double)));
}
BENCHMARK(memory_triad)->Unit(benchmark::kMillisecond)->UseRealTime();

// Each kernel runs 8 independent chains over a 4 KiB block, so latency is hidden and the rate is
// the pipes' throughput. Items are operations (a multiply-add counts as two flops, one item).
constexpr std::size_t block = 512;

void multiply_add(benchmark::State& state) {
  mcdem::AlignedVector<double> x(block, 1.0);
  for (auto _ : state) {
    double* __restrict p = x.data();
    for (int repeat = 0; repeat < 64; ++repeat)
      for (std::size_t i = 0; i < block; ++i)
        p[i] = p[i] * 0.999999 + 1e-7;
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * 64 * block));
}
BENCHMARK(multiply_add);

// q[i] += op(p[i]) over the block, 64 times: the throughput of one vectorised operation.
template <class Operation> void accumulate(benchmark::State& state, Operation op) {
  mcdem::AlignedVector<double> x(block, 2.0), y(block, 0.0);
  for (auto _ : state) {
    const double* __restrict p = x.data();
    double* __restrict q = y.data();
    for (int repeat = 0; repeat < 64; ++repeat)
      for (std::size_t i = 0; i < block; ++i)
        q[i] += op(p[i]);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * 64 * block));
}

void square_root(benchmark::State& state) {
  accumulate(state, [](double v) { return std::sqrt(v); });
}
BENCHMARK(square_root);

void division(benchmark::State& state) {
  accumulate(state, [](double v) { return 1.0 / v; });
}
BENCHMARK(division);

} // namespace
