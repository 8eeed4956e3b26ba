#pragma once
// The one place that knows about OpenMP. Every parallel loop in the engine gives each index to
// exactly one thread and lets it write only what that index owns, so results never depend on the
// thread count or the schedule. Each loop is timed for the stage breakdown (stage_timer.hpp).
#include "kernel/stage_timer.hpp"
#include "kernel/tuning.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace mcdem {

inline void set_thread_count(int threads) {
#ifdef _OPENMP
  if (threads > 0) omp_set_num_threads(threads);
#else
  (void)threads;
#endif
}

// Loops over fewer indices than this run on the calling thread (kernel/tuning.hpp). Results are
// the same either way.
inline std::size_t& minimum_parallel_count() {
  static std::size_t count = tuning::minimum_parallel_count;
  return count;
}
inline void set_minimum_parallel_count(std::size_t count) {
  minimum_parallel_count() = count;
}

inline int thread_count() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

// Notes one parallel loop's time and when each of its threads finished on the driving thread's
// StageClock. A loop inside another parallel region belongs to that region and is not timed.
class LoopTimer {
public:
  LoopTimer() {
#ifdef _OPENMP
    if (omp_get_level() > 0) return;
#endif
    clock_ = &StageClock::of_this_thread();
    start_ = clock_->loop_started(static_cast<std::size_t>(thread_count()));
  }
  ~LoopTimer() {
    if (clock_) clock_->loop_finished(start_, team_);
  }
  LoopTimer(const LoopTimer&) = delete;
  LoopTimer& operator=(const LoopTimer&) = delete;

  // By each thread of the loop once its share is done.
  void thread_finished() {
    if (!clock_) return;
#ifdef _OPENMP
    const auto thread = static_cast<std::size_t>(omp_get_thread_num());
    if (thread == 0) team_ = static_cast<std::size_t>(omp_get_num_threads());
#else
    const std::size_t thread = 0;
#endif
    clock_->thread_finished(thread, start_);
  }

private:
  StageClock* clock_ = nullptr;
  StageClock::Clock::time_point start_;
  std::size_t team_ = 1;
};

// An exception may not leave an OpenMP region, where it would end the program, nor an iteration
// of a worksharing loop: one thrown by a loop's body (std::bad_alloc when memory runs out) is
// caught in its iteration, the first kept, and rethrown once the loop has ended. The other
// iterations still run; each writes only what its index owns. The critical section is on that
// failure path alone, and a body that cannot throw compiles to the loop it was.
class LoopFailure {
public:
  template <class Work> void guard(Work&& work) noexcept {
    try {
      work();
    } catch (...) {
#pragma omp critical(mcdem_loop_failure)
      if (!first_) first_ = std::current_exception();
    }
  }
  void rethrow() const {
    if (first_) std::rethrow_exception(first_);
  }

private:
  std::exception_ptr first_;
};

template <class Body> void parallel_for(std::size_t count, Body&& body) {
  const auto n = static_cast<long long>(count);
  [[maybe_unused]] const bool parallel = count >= minimum_parallel_count();
  LoopFailure failure;
  {
    LoopTimer timer;
#pragma omp parallel if (parallel)
    {
#pragma omp for schedule(static) nowait
      for (long long index = 0; index < n; ++index)
        failure.guard([&] { body(static_cast<std::size_t>(index)); });
      timer.thread_finished();
    }
  }
  failure.rethrow();
}

// Ranges of this many indices give each thread one range of [0, count): for a stage whose ranges
// each keep a running state (a prefix sum, a histogram, a count), or whose loop over a range
// vectorises. Below minimum_parallel_count there is one range. Where the cuts fall follows the
// thread count, so such a stage must give the same result for any cut (integer counts, a stable
// order, each index on its own).
inline std::size_t range_per_thread(std::size_t count) {
  const std::size_t ranges =
      count >= minimum_parallel_count() ? static_cast<std::size_t>(thread_count()) : 1;
  return count == 0 ? 1 : (count + ranges - 1) / ranges;
}

// The largest value of f(index): max is exact and order-free, so the reduction is deterministic.
template <class Value> double parallel_max(std::size_t count, Value&& value) {
  const auto n = static_cast<long long>(count);
  double largest = 0.0;
  [[maybe_unused]] const bool parallel = count >= minimum_parallel_count();
  LoopFailure failure;
  {
    LoopTimer timer;
#pragma omp parallel if (parallel)
    {
#pragma omp for schedule(static) reduction(max : largest) nowait
      for (long long index = 0; index < n; ++index) {
        double v = 0.0;
        failure.guard([&] { v = value(static_cast<std::size_t>(index)); });
        if (v > largest) largest = v;
      }
      timer.thread_finished();
    }
  }
  failure.rethrow();
  return largest;
}

// Σ f(index) summed in fixed blocks and then over the blocks in order: the same bits for any
// thread count, unlike an OpenMP reduction whose grouping follows the threads. `Values` sums an
// array of K terms per index in one pass.
template <std::size_t K, class Values>
std::array<double, K> deterministic_sums(std::size_t count, Values&& values) {
  constexpr std::size_t block = 1024;
  const std::size_t blocks = (count + block - 1) / block;
  std::vector<std::array<double, K>> partial(blocks);
  parallel_for(blocks, [&](std::size_t b) {
    std::array<double, K> sum{};
    const std::size_t end = b * block + block < count ? b * block + block : count;
    for (std::size_t index = b * block; index < end; ++index) {
      const std::array<double, K> terms = values(index);
      for (std::size_t k = 0; k < K; ++k)
        sum[k] += terms[k];
    }
    partial[b] = sum;
  });
  std::array<double, K> total{};
  for (const std::array<double, K>& sum : partial)
    for (std::size_t k = 0; k < K; ++k)
      total[k] += sum[k];
  return total;
}

template <class Value> double deterministic_sum(std::size_t count, Value&& value) {
  return deterministic_sums<1>(count, [&](std::size_t i) { return std::array{value(i)}; })[0];
}

// Counters and maxima gathered by a parallel loop. Each thread fills its own slot and the slots
// are merged afterwards; integer sums and maxima do not depend on the order of merging.
struct Tally {
  std::array<std::uint64_t, 4> counts{};
  std::array<double, 2> maxima{};

  // A non-finite value is recorded as +∞ (see note_maximum) and survives every merge.
  void note_maximum(std::size_t slot, double value) {
    if (!(value <= maxima[slot])) maxima[slot] = std::isnan(value) ? HUGE_VAL : value;
  }

  void merge(const Tally& other) {
    for (std::size_t k = 0; k < counts.size(); ++k)
      counts[k] += other.counts[k];
    for (std::size_t k = 0; k < maxima.size(); ++k)
      if (other.maxima[k] > maxima[k]) maxima[k] = other.maxima[k];
  }
};

// parallel_tally over [0, count) cut into ranges of `range` indices: body(first, last, tally).
// The cut is fixed, so a body whose result per index does not depend on the range gives the same
// result for any thread count; whether to go parallel is judged on count, not on the ranges.
template <class Body>
Tally parallel_tally_ranges(std::size_t count, std::size_t range, Body&& body) {
  struct alignas(64) Slot {
    Tally tally;
  };
  std::vector<Slot> slots(static_cast<std::size_t>(thread_count()));
  const auto ranges = static_cast<long long>((count + range - 1) / range);
  [[maybe_unused]] const bool parallel = count >= minimum_parallel_count();
  LoopFailure failure;
  {
    LoopTimer timer;
#pragma omp parallel if (parallel)
    {
#ifdef _OPENMP
      Tally& mine = slots[static_cast<std::size_t>(omp_get_thread_num())].tally;
#else
      Tally& mine = slots[0].tally;
#endif
#pragma omp for schedule(static) nowait
      for (long long r = 0; r < ranges; ++r) {
        const std::size_t first = static_cast<std::size_t>(r) * range;
        failure.guard([&] { body(first, first + range < count ? first + range : count, mine); });
      }
      timer.thread_finished();
    }
  }
  failure.rethrow();
  Tally total;
  for (const auto& slot : slots)
    total.merge(slot.tally);
  return total;
}

// How many indices satisfy `holds`, each thread counting one range in a plain loop: an integer
// sum vectorises where parallel_max's floating-point maximum stays scalar (GCC may not reorder
// it without -ffinite-math-only), which for a test on every grain each step is the difference.
template <class Predicate> std::uint64_t parallel_count(std::size_t count, Predicate&& holds) {
  return parallel_tally_ranges(count, range_per_thread(count),
                               [&](std::size_t first, std::size_t last, Tally& t) {
                                 std::uint64_t in_range = 0;
                                 for (std::size_t index = first; index < last; ++index)
                                   in_range += holds(index) ? 1 : 0;
                                 t.counts[0] += in_range;
                               })
      .counts[0];
}

// body(index, tally) for every index of [0, count): ranges of one index.
template <class Body> Tally parallel_tally(std::size_t count, Body&& body) {
  return parallel_tally_ranges(count, 1,
                               [&](std::size_t first, std::size_t, Tally& t) { body(first, t); });
}

// body(first, last) for [0, count) cut into ranges of `range` indices, in parallel.
template <class Body> void parallel_for_ranges(std::size_t count, std::size_t range, Body&& body) {
  const auto ranges = static_cast<long long>((count + range - 1) / range);
  [[maybe_unused]] const bool parallel = count >= minimum_parallel_count();
  LoopFailure failure;
  {
    LoopTimer timer;
#pragma omp parallel if (parallel)
    {
#pragma omp for schedule(static) nowait
      for (long long r = 0; r < ranges; ++r) {
        const std::size_t first = static_cast<std::size_t>(r) * range;
        failure.guard([&] { body(first, first + range < count ? first + range : count); });
      }
      timer.thread_finished();
    }
  }
  failure.rethrow();
}

} // namespace mcdem
