// parallel_count against the closed form: the multiples of 7 below n are ⌈n/7⌉, whatever the
// thread count and however the indices are cut into ranges (fewer than one a thread, none, an
// uneven last range), and an index is never counted twice or left out.
#include "kernel/parallel.hpp"
#include "support/thread_count.hpp"

#include <gtest/gtest.h>

#include <cstdint>

using namespace mcdem;

TEST(ParallelCount, CountsEachIndexOnceForAnyThreadCountAndLength) {
  for (const int threads : test_threads::thread_counts) {
    const test_threads::ScopedThreadCount scoped(threads);
    for (const std::size_t n : {0u, 1u, 3u, 7u, 1000u, 100003u}) {
      const std::uint64_t multiples_of_7 = (n + 6) / 7;
      EXPECT_EQ(parallel_count(n, [](std::size_t i) { return i % 7 == 0; }), multiples_of_7)
          << n << " indices, " << threads << " threads";
      EXPECT_EQ(parallel_count(n, [](std::size_t) { return true; }), n)
          << n << " indices, " << threads << " threads";
    }
  }
}
