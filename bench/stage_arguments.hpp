#pragma once
// The grid every stage benchmark runs on: grain counts × thread counts. MCDEM_BENCH_MAX_GRAINS
// (default 100000) caps the counts, so the million-grain rows run only when asked for.
#include <benchmark/benchmark.h>

#include <cstdlib>

namespace mcdem::bench {

inline void grains_and_threads(benchmark::internal::Benchmark* b) {
  const char* cap_text = std::getenv("MCDEM_BENCH_MAX_GRAINS");
  const long cap = cap_text ? std::atol(cap_text) : 100000;
  for (long grains : {10000L, 100000L, 1000000L})
    if (grains <= cap)
      for (long threads : {1L, 2L})
        b->Args({grains, threads});
  b->ArgNames({"grains", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();
}

} // namespace mcdem::bench
