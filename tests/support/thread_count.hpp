#pragma once
// Sets the engine's thread count for one scope and restores it afterwards, so a test that runs
// at 1, 2 and 4 threads leaves the next test as it found it. Within the scope every loop runs
// in parallel whatever its length, so small test scenes exercise the threaded paths.
#include "kernel/parallel.hpp"

namespace mcdem::test_threads {

class ScopedThreadCount {
public:
  explicit ScopedThreadCount(int threads)
      : previous_(thread_count()), previous_minimum_(minimum_parallel_count()) {
    set_thread_count(threads);
    set_minimum_parallel_count(0);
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
};

inline constexpr int thread_counts[] = {1, 2, 4};

} // namespace mcdem::test_threads
