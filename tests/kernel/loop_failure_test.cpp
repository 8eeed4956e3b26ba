// An exception thrown inside a parallel loop (std::bad_alloc when memory runs out) reaches the
// caller after the loop instead of ending the program in std::terminate, which is what OpenMP
// does with one that leaves a parallel region; the other indices are still done.
#include "kernel/parallel.hpp"
#include "support/thread_count.hpp"

#include <gtest/gtest.h>

#include <new>
#include <stdexcept>
#include <vector>

using namespace mcdem;

namespace {

constexpr std::size_t count = 1000;
constexpr std::size_t failing = 617; // on a thread other than the first at 2, 3 and 4 threads

} // namespace

TEST(LoopFailure, AThrowingBodyReachesTheCallerAndTheOtherIndicesAreDone) {
  for (const int threads : test_threads::thread_counts) {
    const test_threads::ScopedThreadCount scoped(threads);
    std::vector<int> done(count, 0);
    EXPECT_THROW(parallel_for(count,
                              [&](std::size_t i) {
                                if (i == failing) throw std::bad_alloc();
                                done[i] = 1;
                              }),
                 std::bad_alloc)
        << threads << " threads";
    for (std::size_t i = 0; i < count; ++i)
      EXPECT_EQ(done[i], i == failing ? 0 : 1) << "index " << i << ", " << threads << " threads";
  }
}

TEST(LoopFailure, EveryKindOfLoopPassesItsExceptionOn) {
  for (const int threads : test_threads::thread_counts) {
    const test_threads::ScopedThreadCount scoped(threads);
    EXPECT_THROW(parallel_max(count,
                              [](std::size_t i) -> double {
                                if (i == failing) throw std::bad_alloc();
                                return static_cast<double>(i);
                              }),
                 std::bad_alloc);
    EXPECT_THROW(parallel_tally(count,
                                [](std::size_t i, Tally& t) {
                                  if (i == failing) throw std::runtime_error("tally");
                                  ++t.counts[0];
                                }),
                 std::runtime_error);
    EXPECT_THROW(parallel_for_ranges(count, 100,
                                     [](std::size_t first, std::size_t last) {
                                       if (first <= failing && failing < last)
                                         throw std::bad_alloc();
                                     }),
                 std::bad_alloc);
    EXPECT_THROW(parallel_count(count,
                                [](std::size_t i) {
                                  if (i == failing) throw std::bad_alloc();
                                  return true;
                                }),
                 std::bad_alloc);
    // A loop that does not throw after one that did gives its full result.
    EXPECT_EQ(parallel_max(count, [](std::size_t i) { return static_cast<double>(i); }),
              static_cast<double>(count - 1));
  }
}
