#pragma once
// Sets the engine's thread count for one scope and restores it afterwards, so a test that runs
// at 1, 2, 3 and 4 threads leaves the next test as it found it. Within the scope every loop runs
// in parallel whatever its length, so small test scenes exercise the threaded paths. The scope
// checks that a parallel loop got the team it asked for: under OMP_THREAD_LIMIT, or inside
// another parallel region, a test about threads would otherwise pass on one thread.
#include "kernel/parallel.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace mcdem::test_threads {

class ScopedThreadCount {
public:
  explicit ScopedThreadCount(int threads)
      : previous_(thread_count()), previous_minimum_(minimum_parallel_count()) {
    set_thread_count(threads);
    set_minimum_parallel_count(0);
#ifdef _OPENMP
    std::atomic<int> team{0};
    parallel_for(static_cast<std::size_t>(4 * threads), [&](std::size_t) {
      const int here = omp_get_num_threads();
      int seen = team.load();
      while (seen < here && !team.compare_exchange_weak(seen, here)) {
      }
    });
    team_ = team.load();
    EXPECT_EQ(team_, threads) << "a parallel loop ran on " << team_ << " threads, not " << threads;
#endif
  }
  // The threads a parallel loop of the scope runs on.
  int team() const {
    return team_;
  }
  ~ScopedThreadCount() {
    set_thread_count(previous_);
    set_minimum_parallel_count(previous_minimum_);
  }
  ScopedThreadCount(const ScopedThreadCount&) = delete;
  ScopedThreadCount& operator=(const ScopedThreadCount&) = delete;

private:
  int previous_;
  std::size_t previous_minimum_;
  int team_ = 1;
};

inline constexpr int thread_counts[] = {1, 2, 3, 4};

} // namespace mcdem::test_threads
