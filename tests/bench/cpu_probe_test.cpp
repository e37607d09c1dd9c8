// The machine probe of bench_frame_to_command (bench/support/cpu_probe.hpp): when work is done
// across the gaps a CPU was taken away, and the floor it puts under a two-CPU latency.
#include <gtest/gtest.h>
#include <unistd.h>

#include "support/cpu_probe.hpp"

namespace archangel::bench {
namespace {

constexpr std::int64_t kUs = 1000;

TEST(CpuProbe, WorkIsDoneAcrossTheGaps) {
  const auto p = CpuProbe::from_gaps({{0, 200 * kUs}}, {50 * kUs, 80 * kUs}, {20 * kUs, 5 * kUs});
  EXPECT_EQ(p.finish(0, 3 * kUs), 3 * kUs);                     // no gap on the way
  EXPECT_EQ(p.finish(47 * kUs, 3 * kUs), 50 * kUs);             // done as the gap starts
  EXPECT_EQ(p.finish(49 * kUs, 3 * kUs), 72 * kUs);             // 1 us before, 2 us after the gap
  EXPECT_EQ(p.finish(60 * kUs, 3 * kUs), 73 * kUs);             // ready inside the gap
  EXPECT_EQ(p.finish(69 * kUs, 12 * kUs), 87 * kUs);            // from inside one gap across the next
  EXPECT_EQ(p.finish(100 * kUs, 0), 100 * kUs);
  EXPECT_TRUE(p.running_at(49 * kUs));
  EXPECT_FALSE(p.running_at(50 * kUs));
  EXPECT_FALSE(p.running_at(69 * kUs));
  EXPECT_TRUE(p.running_at(70 * kUs));
  EXPECT_FALSE(p.running_at(200 * kUs));  // after the probe
  EXPECT_NEAR(p.lost_fraction(), 25.0 / 200.0, 1e-9);
  EXPECT_NEAR(p.rate_over(10 * kUs), 1 / 200e-6, 1e-6);  // one gap over 10 us in 200 us
  EXPECT_EQ(p.median_over(1 * kUs), 20 * kUs);
}

TEST(CpuProbe, FloorOfASampleCrossingTwoCpus) {
  // CPU 0 never taken away; CPU 1 taken away for 20 us at 50 us. A sample needs 1 us of each.
  // It takes over 10 us when started in (48, 61) us: 51 of the 640 moments 250 ns apart in
  // [0, 160) us (the last 4 bounds are left for samples to finish).
  const auto cpu0 = CpuProbe::from_gaps({{0, 200 * kUs}}, {}, {});
  const auto cpu1 = CpuProbe::from_gaps({{0, 200 * kUs}}, {50 * kUs}, {20 * kUs});
  EXPECT_DOUBLE_EQ(CpuProbe::fraction_over(cpu0, kUs, cpu1, kUs, 10 * kUs), 51.0 / 640.0);
  // With nothing taken away, nothing is over; work longer than the bound always is.
  EXPECT_DOUBLE_EQ(CpuProbe::fraction_over(cpu0, kUs, cpu0, kUs, 10 * kUs), 0.0);
  EXPECT_DOUBLE_EQ(CpuProbe::fraction_over(cpu0, 6 * kUs, cpu0, 5 * kUs, 10 * kUs), 1.0);
}

TEST(CpuProbe, CpusTakenTogetherOnlyCountWhileTheFirstRuns) {
  // Both CPUs taken away at the same moment: no sample starts inside the gap, so only those
  // started in (48, 50) us are caught by it: 7 of the 560 moments CPU 0 runs.
  const auto cpu0 = CpuProbe::from_gaps({{0, 200 * kUs}}, {50 * kUs}, {20 * kUs});
  const auto cpu1 = CpuProbe::from_gaps({{0, 200 * kUs}}, {50 * kUs}, {20 * kUs});
  EXPECT_DOUBLE_EQ(CpuProbe::fraction_over(cpu0, kUs, cpu1, kUs, 10 * kUs), 7.0 / 560.0);
}

TEST(CpuProbe, OnlyMomentsBothProbesCoverCount) {
  // Probed in two runs each, [0, 100) and [200, 300) us, the second probe's second run only from
  // 250 us, so the moments of [200, 250) us are not compared; a sample needs 40 us of room. CPU 1
  // is taken away for 20 us at 50 us and at 255 us. First run: t in [0, 60) us, 240 moments, over
  // in (48, 60): 47. Second run: t in [250, 260), 40 moments, over in (253, 260): 27.
  const auto cpu0 = CpuProbe::from_gaps({{0, 100 * kUs}, {200 * kUs, 300 * kUs}}, {}, {});
  const auto cpu1 =
      CpuProbe::from_gaps({{0, 100 * kUs}, {250 * kUs, 300 * kUs}}, {50 * kUs, 255 * kUs}, {20 * kUs, 20 * kUs});
  EXPECT_NEAR(cpu1.seconds(), 150e-6, 1e-12);
  EXPECT_NEAR(cpu1.lost_fraction(), 40.0 / 150.0, 1e-9);
  EXPECT_FALSE(cpu1.running_at(150 * kUs));  // between the runs
  EXPECT_TRUE(cpu1.covers(250 * kUs, 290 * kUs));
  EXPECT_FALSE(cpu1.covers(240 * kUs, 260 * kUs));
  EXPECT_DOUBLE_EQ(CpuProbe::fraction_over(cpu0, kUs, cpu1, kUs, 10 * kUs), 74.0 / 280.0);
}

TEST(CpuProbe, RunsOnTheCallingThread) {
  CpuProbe p;
  p.run(20'000'000);
  EXPECT_GE(p.seconds(), 0.02);
  EXPECT_LT(p.lost_fraction(), 1.0);
  EXPECT_GE(p.lost_fraction(), 0.0);
}

TEST(CpuProbe, InterruptCountsPerCpu) {
  const auto n = interrupts_per_cpu();
  if (n.empty()) GTEST_SKIP() << "/proc/interrupts is not readable here (a container that masks it)";
  ASSERT_EQ(n.size(), static_cast<std::size_t>(sysconf(_SC_NPROCESSORS_ONLN)));
  std::uint64_t total = 0;
  for (const auto v : n) total += v;
  EXPECT_GT(total, 0U);  // the timer tick at least
}

}  // namespace
}  // namespace archangel::bench
