#pragma once
// Sets the engine's thread count for one scope and restores it afterwards, so a test that runs
// at 1, 2 and 4 threads leaves the next test as it found it.
#include "kernel/parallel.hpp"

namespace mcdem::test_threads {

class ScopedThreadCount {
public:
  explicit ScopedThreadCount(int threads) : previous_(thread_count()) { set_thread_count(threads); }
  ~ScopedThreadCount() { set_thread_count(previous_); }
  ScopedThreadCount(const ScopedThreadCount&) = delete;
  ScopedThreadCount& operator=(const ScopedThreadCount&) = delete;

private:
  int previous_;
};

inline constexpr int thread_counts[] = {1, 2, 4};

} // namespace mcdem::test_threads
