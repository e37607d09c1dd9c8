// The monotonic scheduler: both overrun policies exactly (pure arithmetic), then the real loop's
// period accuracy against the clock and deadline-miss detection with an injected slow step.
// Timing bounds are statistical and tolerant: this is a shared 2-core machine, not an RT kernel.
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <vector>

#include <archangel/rt/clock.hpp>
#include <archangel/rt/process.hpp>
#include <archangel/rt/scheduler.hpp>

namespace archangel::rt {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(PeriodicLoop, OnTimeCyclesKeepTheGrid) {
  PeriodicLoop loop({10 * kMs, 0, Overrun::skip, 0});
  EXPECT_EQ(loop.next_release(100 * kMs, 105 * kMs), 110 * kMs);
  EXPECT_EQ(loop.next_release(110 * kMs, 120 * kMs), 120 * kMs);  // ending exactly on the release is on time
  EXPECT_EQ(loop.stats().overruns.load(), 0u);
}

TEST(PeriodicLoop, SkipStaysOnTheGridAndCountsTheReleasesMissed) {
  PeriodicLoop loop({10 * kMs, 0, Overrun::skip, 0});
  // Released at 100, ended at 135: 110, 120 and 130 have passed; the next is 140.
  EXPECT_EQ(loop.next_release(100 * kMs, 135 * kMs), 140 * kMs);
  EXPECT_EQ(loop.stats().overruns.load(), 1u);
  EXPECT_EQ(loop.stats().skipped_releases.load(), 3u);
  EXPECT_EQ(loop.next_release(100 * kMs, 111 * kMs), 120 * kMs);
  EXPECT_EQ(loop.stats().skipped_releases.load(), 4u);
  EXPECT_EQ(loop.stats().resyncs.load(), 0u);
}

TEST(PeriodicLoop, ResyncStartsANewGridAfterTheLateCycle) {
  PeriodicLoop loop({10 * kMs, 0, Overrun::resync, 0});
  EXPECT_EQ(loop.next_release(100 * kMs, 135 * kMs), 145 * kMs);
  EXPECT_EQ(loop.stats().overruns.load(), 1u);
  EXPECT_EQ(loop.stats().resyncs.load(), 1u);
  EXPECT_EQ(loop.stats().skipped_releases.load(), 0u);
}

TEST(PeriodicLoop, DeadlineIsAtMostOnePeriod) {
  EXPECT_EQ(PeriodicLoop({10 * kMs, 0, Overrun::skip, 0}).config().deadline_ns, 10 * kMs);
  EXPECT_EQ(PeriodicLoop({10 * kMs, 25 * kMs, Overrun::skip, 0}).config().deadline_ns, 10 * kMs);
  EXPECT_EQ(PeriodicLoop({10 * kMs, 4 * kMs, Overrun::skip, 0}).config().deadline_ns, 4 * kMs);
}

// The loop runs as the control thread does, SCHED_FIFO, where the test may (root): a loaded machine's
// other processes then cannot hold it off its releases. Without root it runs SCHED_OTHER, and the
// bounds on time below are a loaded machine's to break.
TEST(PeriodicLoop, RunsAtItsPeriodAgainstTheClock) {
  PeriodicLoop loop({2 * kMs, 0, Overrun::skip, 0});
  std::atomic<bool> stop{false};
  std::vector<std::int64_t> releases;
  std::vector<std::int64_t> wakes;
  releases.reserve(300);
  wakes.reserve(300);
  std::uint64_t skipped = 0;  // releases skipped before the last cycle (its own overrun would come after)
  std::int64_t t0 = 0;
  std::int64_t elapsed = 0;
  RtThread thread;
  (void)thread.start({"archangel-loop", 10, -1}, geteuid() == 0, [&] {
    t0 = monotonic_ns();
    loop.run(stop, [&](std::int64_t release, std::int64_t wake) noexcept {
      releases.push_back(release);
      wakes.push_back(wake);
      if (releases.size() == 250) {
        skipped = loop.stats().skipped_releases.load();
        stop.store(true);
      }
    });
    elapsed = monotonic_ns() - t0;
  });
  thread.join();
  ASSERT_EQ(releases.size(), 250u);
  EXPECT_EQ(loop.stats().cycles.load(), 250u);
  // Releases lie exactly on the grid (no drift: absolute deadlines), unless a cycle was skipped.
  EXPECT_EQ(releases.back() - releases.front(), (249 + static_cast<std::int64_t>(skipped)) * 2 * kMs);
  for (std::size_t i = 0; i < wakes.size(); ++i) EXPECT_GE(wakes[i], releases[i]);  // never early
  // 250 cycles of 2 ms take about 0.5 s: within 20 % even on a loaded machine.
  EXPECT_GT(elapsed, 480 * kMs);
  EXPECT_LT(elapsed, 600 * kMs);
  // Typical wake-up latency is well below a period (generous: CI machines are shared).
  EXPECT_LT(loop.stats().wakeup.percentile(0.5), 1 * kMs);
  EXPECT_EQ(loop.stats().wakeup.count(), 250u);
}

TEST(PeriodicLoop, ASlowStepIsADeadlineMissAndAnOverrun) {
  for (const Overrun policy : {Overrun::skip, Overrun::resync}) {
    PeriodicLoop loop({2 * kMs, 1 * kMs, policy, 0});
    std::atomic<bool> stop{false};
    std::vector<std::int64_t> releases;
    releases.reserve(64);
    int n = 0;
    loop.run(stop, [&](std::int64_t release, std::int64_t) noexcept {
      releases.push_back(release);
      ++n;
      if (n % 10 == 0) sleep_until(monotonic_ns() + 5 * kMs);  // 2.5 periods: overruns, misses its deadline
      if (n == 40) stop.store(true);
    });
    const auto& s = loop.stats();
    EXPECT_GE(s.deadline_misses.load(), 4u);  // every slow step; a late wake-up may add more
    EXPECT_GE(s.overruns.load(), 4u);
    EXPECT_GE(s.runtime.percentile(1.0), 5 * kMs);
    if (policy == Overrun::skip) {
      EXPECT_GE(s.skipped_releases.load(), 8u);  // at least two releases passed during each slow step
      for (std::size_t i = 1; i < releases.size(); ++i) {
        EXPECT_EQ((releases[i] - releases[0]) % (2 * kMs), 0) << "off the grid at cycle " << i;
      }
    } else {
      EXPECT_GE(s.resyncs.load(), 4u);
      EXPECT_EQ(s.skipped_releases.load(), 0u);
      // After the slow 10th step the next release is one period after it ended, not on the old grid.
      EXPECT_GE(releases[10] - releases[9], 7 * kMs);
    }
  }
}

}  // namespace
}  // namespace archangel::rt
