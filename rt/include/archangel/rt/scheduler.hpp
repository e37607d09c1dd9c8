#pragma once
// The monotonic periodic scheduler (STYLE 1; thesis 3.2.4): a loop that sleeps to absolute
// CLOCK_MONOTONIC release times, calls one noexcept step, records the wake-up latency (how late
// it woke after the release time) and the run time of every cycle, counts deadline misses, and on
// an overrun (the step ran past the next release) applies the configured policy:
//   skip   - stay on the original time grid: the releases already passed are skipped (counted);
//   resync - start a new grid one period after the late cycle ended.
//
// Threading: run() on the thread it schedules (which should already have its policy); stats are
// written by that thread only and readable from any thread while it runs.
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <type_traits>

#include "archangel/rt/clock.hpp"
#include "archangel/rt/histogram.hpp"

namespace archangel::rt {

enum class Overrun : std::uint8_t { skip, resync };

struct PeriodicConfig {
  std::int64_t period_ns = 10'000'000;
  std::int64_t deadline_ns = 0;  // a cycle must end this long after its release; 0: one period
  Overrun overrun = Overrun::skip;
  std::int64_t first_release_ns = 0;  // 0: one period after run() starts
};

struct LoopStats {
  std::atomic<std::uint64_t> cycles{0};
  std::atomic<std::uint64_t> deadline_misses{0};
  std::atomic<std::uint64_t> overruns{0};        // cycles that ran past the next release
  std::atomic<std::uint64_t> skipped_releases{0};  // releases given up by the skip policy
  std::atomic<std::uint64_t> resyncs{0};
  LatencyHistogram wakeup;   // wake time - release time
  LatencyHistogram runtime;  // end of the step - wake time
  // Cycles whose step said it had nothing to do (a bool step returning false): their wake-up is
  // kept apart, as the baseline of what the same thread's sleep alone costs (bench-loop).
  std::atomic<std::uint64_t> idle_cycles{0};
  LatencyHistogram idle_wakeup;

  void add(std::atomic<std::uint64_t>& c, std::uint64_t n = 1) noexcept {
    c.store(c.load(std::memory_order_relaxed) + n, std::memory_order_relaxed);
  }
};

// Step: `void step(std::int64_t release_ns, std::int64_t wake_ns) noexcept`, or the same returning
// bool, false meaning "this cycle did nothing" (counted apart, see LoopStats::idle_wakeup).
class PeriodicLoop {
 public:
  explicit PeriodicLoop(const PeriodicConfig& cfg) noexcept : cfg_(cfg) {
    if (cfg_.period_ns <= 0) cfg_.period_ns = 1;
    if (cfg_.deadline_ns <= 0 || cfg_.deadline_ns > cfg_.period_ns) cfg_.deadline_ns = cfg_.period_ns;
  }

  // Runs until `stop` is true (checked once per cycle, after the step). Never allocates.
  template <typename Step>
  void run(const std::atomic<bool>& stop, Step&& step) noexcept {
    std::int64_t release = cfg_.first_release_ns != 0 ? cfg_.first_release_ns : monotonic_ns() + cfg_.period_ns;
    while (!stop.load(std::memory_order_acquire)) {
      sleep_until(release);
      const std::int64_t wake = monotonic_ns();
      bool worked = true;
      if constexpr (std::is_same_v<decltype(step(release, wake)), bool>) {
        worked = step(release, wake);
      } else {
        step(release, wake);
      }
      const std::int64_t end = monotonic_ns();
      if (worked) {
        stats_.wakeup.record(wake - release);
        stats_.runtime.record(end - wake);
      } else {
        stats_.idle_wakeup.record(wake - release);
        stats_.add(stats_.idle_cycles);
      }
      stats_.add(stats_.cycles);
      if (end - release > cfg_.deadline_ns) stats_.add(stats_.deadline_misses);
      release = next_release(release, end);
    }
  }

  // The release after one at `release` whose step ended at `end` (public for tests).
  [[nodiscard]] std::int64_t next_release(std::int64_t release, std::int64_t end) noexcept {
    std::int64_t next = release + cfg_.period_ns;
    if (end <= next) return next;
    stats_.add(stats_.overruns);
    if (cfg_.overrun == Overrun::resync) {
      stats_.add(stats_.resyncs);
      return end + cfg_.period_ns;
    }
    // Skip every release that has already passed; the next one is the first after `end`.
    const std::int64_t missed = (end - next) / cfg_.period_ns + 1;
    stats_.add(stats_.skipped_releases, static_cast<std::uint64_t>(missed));
    return next + missed * cfg_.period_ns;
  }

  [[nodiscard]] const LoopStats& stats() const noexcept { return stats_; }
  [[nodiscard]] const PeriodicConfig& config() const noexcept { return cfg_; }

 private:
  PeriodicConfig cfg_;
  LoopStats stats_;
};

}  // namespace archangel::rt
