// The stage clock: nested stages are charged exclusively, so the stages add up to the time
// that passed and no more; a parallel loop notes its time and the thread that finished last.
#include "kernel/parallel.hpp"
#include "kernel/stage_timer.hpp"
#include "support/thread_count.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <iterator>
#include <thread>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace mcdem;
using namespace std::chrono_literals;

namespace {

double seconds_between(StageClock::Clock::time_point from, StageClock::Clock::time_point to) {
  return std::chrono::duration<double>(to - from).count();
}

const StageTime& of(const StageTimes& times, Stage stage) {
  return times[static_cast<std::size_t>(stage)];
}

} // namespace

TEST(StageClock, NestedStagesAreChargedOnceAndAddUpToTheTimeThatPassed) {
  StageClock& clock = StageClock::of_this_thread();
  const auto before = StageClock::Clock::now();
  clock.restart();
  const auto started = StageClock::Clock::now();
  {
    const StageScope forces(Stage::contact_forces);
    std::this_thread::sleep_for(10ms);
    {
      const StageScope sums(Stage::multi_contact);
      std::this_thread::sleep_for(20ms);
    }
    std::this_thread::sleep_for(10ms);
  }
  const auto ending = StageClock::Clock::now();
  const StageTimes times = clock.times();
  const auto after = StageClock::Clock::now();
  double sum = 0.0;
  for (const StageTime& t : times)
    sum += t.seconds;
  // Charged twice, the 20 ms of the inner stage would push the sum past the time that passed.
  EXPECT_LE(sum, seconds_between(before, after));
  EXPECT_GE(sum, seconds_between(started, ending));
  // A sleep lasts at least as long as asked.
  EXPECT_GE(of(times, Stage::contact_forces).seconds, 0.020);
  EXPECT_GE(of(times, Stage::multi_contact).seconds, 0.020);
  for (Stage idle : {Stage::neighbour, Stage::integration, Stage::walls, Stage::output})
    EXPECT_EQ(of(times, idle).seconds, 0.0) << stage_key(idle);
  EXPECT_EQ(of(times, Stage::multi_contact).in_loops, 0.0); // no parallel loop ran in it
}

TEST(StageClock, AParallelLoopNotesItsTimeAndTheThreadThatFinishedLast) {
  const test_threads::ScopedThreadCount two(2);
  StageClock& clock = StageClock::of_this_thread();
  clock.restart();
  // When each thread's share ended, seen from inside the loop: a thread the scheduler starts
  // late on a busy machine finishes late, and the imbalance the clock reports must be that of
  // the shares as they ran, not that of a machine where both start at once.
  std::vector<StageClock::Clock::time_point> ended(static_cast<std::size_t>(two.team()));
  const auto before = StageClock::Clock::now();
  {
    const StageScope stage(Stage::integration);
    // Static schedule: index 0 is the first thread's, which alone sleeps.
    parallel_for(64, [&](std::size_t index) {
      if (index == 0) std::this_thread::sleep_for(100ms);
#ifdef _OPENMP
      ended[static_cast<std::size_t>(omp_get_thread_num())] = StageClock::Clock::now();
#else
      ended[0] = StageClock::Clock::now();
#endif
    });
  }
  const StageTime t = of(clock.times(), Stage::integration);
  EXPECT_GE(t.in_loops, 0.100);
  EXPECT_LE(t.in_loops, t.seconds);
  EXPECT_GE(t.slowest_thread, 0.100);
  EXPECT_LE(t.slowest_thread, t.in_loops);
  double slowest = 0.0, sum = 0.0;
  for (const auto& end : ended) {
    const double share = std::chrono::duration<double>(end - before).count();
    slowest = std::max(slowest, share), sum += share;
  }
  const double mean = sum / static_cast<double>(ended.size());
  // The clock's start and each thread's stamp lie within microseconds of ours, unless a thread
  // is preempted in that window; 2 ms on each of the slowest (over 100 ms) and the mean (over
  // 50 ms) moves slowest/mean by at most (2 + 2·2)/50 = 0.12.
  EXPECT_NEAR(t.imbalance(), slowest / mean - 1.0, 0.12)
      << "slowest " << slowest << " s, mean " << mean << " s";
  EXPECT_NEAR(t.slowest_thread, slowest, 0.002);
}

TEST(StageClock, ALoopInsideAParallelLoopIsNotTimedAgain) {
  const test_threads::ScopedThreadCount two(2);
  StageClock& clock = StageClock::of_this_thread();
  clock.restart();
  {
    const StageScope stage(Stage::neighbour);
    parallel_for(2, [](std::size_t) {
      parallel_for(2, [](std::size_t) { std::this_thread::sleep_for(20ms); });
    });
  }
  const StageTime t = of(clock.times(), Stage::neighbour);
  // Timed again, the inner loops would add their 40 ms to the outer loop's time.
  EXPECT_GE(t.in_loops, 0.040);
  EXPECT_LE(t.in_loops, t.seconds);
}

// Each kind of parallel loop counts as time in loops, not as time outside them: untimed, the wall
// totals (parallel_for_ranges) had read as all serial.
TEST(StageClock, EveryKindOfParallelLoopIsTimed) {
  const test_threads::ScopedThreadCount two(2);
  const auto nap = [] { std::this_thread::sleep_for(20ms); };
  const std::function<void()> loops[] = {
      [&] { parallel_for(2, [&](std::size_t) { nap(); }); },
      [&] { parallel_for_ranges(2, 1, [&](std::size_t, std::size_t) { nap(); }); },
      [&] { parallel_max(2, [&](std::size_t) { return nap(), 0.0; }); },
      [&] { parallel_tally(2, [&](std::size_t, Tally&) { nap(); }); }};
  for (std::size_t k = 0; k < std::size(loops); ++k) {
    StageClock& clock = StageClock::of_this_thread();
    clock.restart();
    {
      const StageScope stage(Stage::walls);
      loops[k]();
    }
    EXPECT_GE(of(clock.times(), Stage::walls).in_loops, 0.020) << "loop kind " << k;
  }
}
