#pragma once
// Where a run's time goes. The thread that drives a simulation charges its wall-clock time to one
// stage at a time: a StageScope switches the stage and switches back when it ends, so nested
// stages (the multiple-contact sums inside the contact loop) are charged exclusively and the
// stages add up to the whole. Every parallel loop of kernel/parallel.hpp also notes its own wall
// time and when each thread finished its share, which tells a stage that waits at its barriers
// from one that works. That is a few clock reads per stage and per loop each step, none per
// grain, and nothing the physics reads.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

namespace mcdem {

enum class Stage : std::uint8_t {
  neighbour,      // the rebuild test and the rebuilds: cell grid, reorder, list, contact carry-over
  contact_forces, // the contact loop, grain–grain and grain–wall
  multi_contact,  // the multiple-contact model's induced-overlap sums
  integration,    // velocity Verlet's kicks and drift, and the stability check
  walls,          // moving the walls (the contact loop totals their loads)
  output,         // probes, frames and checkpoints
  other           // everything else: the energy check, the progress line, the driver
};
inline constexpr std::size_t stage_count = 7;

inline constexpr std::array<Stage, stage_count> all_stages{
    Stage::neighbour, Stage::contact_forces, Stage::multi_contact, Stage::integration,
    Stage::walls,     Stage::output,         Stage::other};

// As printed ("contact forces") and as a key of the run summary ("contact_forces").
inline std::string_view stage_label(Stage stage) {
  constexpr std::array<std::string_view, stage_count> labels{
      "neighbour", "contact forces", "multi-contact", "integration", "walls", "output", "other"};
  return labels[static_cast<std::size_t>(stage)];
}

inline std::string_view stage_key(Stage stage) {
  constexpr std::array<std::string_view, stage_count> keys{
      "neighbour", "contact_forces", "multi_contact", "integration", "walls", "output", "other"};
  return keys[static_cast<std::size_t>(stage)];
}

struct StageTime {
  double seconds = 0.0;  // wall-clock time charged to the stage
  double in_loops = 0.0; // of which inside parallel loops, on the driving thread
  // Over the stage's parallel loops: Σ of the time the last thread to finish its share took,
  // and Σ of the mean over the threads of that time, each from the loop's start.
  double slowest_thread = 0.0, mean_thread = 0.0;

  double outside_loops() const { return std::max(seconds - in_loops, 0.0); }
  // How much longer the loops took than they would have if every thread had finished at the
  // mean: the share of the loops' time spent waiting for the slowest thread. 0 without loops.
  double imbalance() const { return mean_thread > 0.0 ? slowest_thread / mean_thread - 1.0 : 0.0; }
};

using StageTimes = std::array<StageTime, stage_count>;

class StageClock {
public:
  using Clock = std::chrono::steady_clock;

  // The calling thread's clock: two simulations driven by two threads keep apart.
  static StageClock& of_this_thread() {
    static thread_local StageClock clock;
    return clock;
  }

  // Zero, charging `other` from now on.
  void restart() {
    times_ = StageTimes{};
    current_ = Stage::other;
    mark_ = Clock::now();
  }

  // Charges the time since the last switch to the current stage and returns that stage.
  Stage switch_to(Stage stage) {
    const Clock::time_point now = Clock::now();
    times_[index(current_)].seconds += seconds_between(mark_, now);
    mark_ = now;
    const Stage previous = current_;
    current_ = stage;
    return previous;
  }

  // The times so far, the current stage's included.
  StageTimes times() {
    switch_to(current_);
    return times_;
  }

  // For a parallel loop started now with at most `threads` threads; returns its start.
  Clock::time_point loop_started(std::size_t threads) {
    if (finish_.size() < threads) finish_.resize(threads);
    return Clock::now();
  }
  // Called by each thread of the loop when its share is done: its own slot only.
  void thread_finished(std::size_t thread, Clock::time_point start) {
    finish_[thread].seconds = seconds_between(start, Clock::now());
  }
  // Called by the driving thread after the loop's `team` threads have joined.
  void loop_finished(Clock::time_point start, std::size_t team) {
    StageTime& t = times_[index(current_)];
    t.in_loops += seconds_between(start, Clock::now());
    double slowest = 0.0, sum = 0.0;
    for (std::size_t k = 0; k < team; ++k) {
      slowest = std::max(slowest, finish_[k].seconds);
      sum += finish_[k].seconds;
    }
    t.slowest_thread += slowest;
    t.mean_thread += sum / static_cast<double>(team);
  }

private:
  static std::size_t index(Stage stage) { return static_cast<std::size_t>(stage); }
  static double seconds_between(Clock::time_point from, Clock::time_point to) {
    return std::chrono::duration<double>(to - from).count();
  }

  struct alignas(64) ThreadSlot { // one cache line per thread: no false sharing at the finish
    double seconds = 0.0;
  };

  StageTimes times_{};
  Stage current_ = Stage::other;
  Clock::time_point mark_ = Clock::now();
  std::vector<ThreadSlot> finish_;
};

// Charges the enclosing block to `stage`, then goes back to the stage it interrupted.
class StageScope {
public:
  explicit StageScope(Stage stage)
      : clock_(StageClock::of_this_thread()), previous_(clock_.switch_to(stage)) {}
  ~StageScope() { clock_.switch_to(previous_); }
  StageScope(const StageScope&) = delete;
  StageScope& operator=(const StageScope&) = delete;

private:
  StageClock& clock_;
  Stage previous_;
};

} // namespace mcdem
