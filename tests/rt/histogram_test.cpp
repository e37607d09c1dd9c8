// The latency histogram: bucket edges, percentiles never optimistic, summary, rendering.
#include <gtest/gtest.h>

#include <archangel/rt/histogram.hpp>

namespace archangel::rt {
namespace {

TEST(LatencyHistogram, BucketsAreContiguousAndGrowCoarser) {
  EXPECT_EQ(LatencyHistogram::bucket(0), 0u);
  EXPECT_EQ(LatencyHistogram::bucket(99), 0u);
  EXPECT_EQ(LatencyHistogram::bucket(100), 1u);
  EXPECT_EQ(LatencyHistogram::bucket(99'999), LatencyHistogram::kFine - 1);
  EXPECT_EQ(LatencyHistogram::bucket(100'000), LatencyHistogram::kFine);
  EXPECT_EQ(LatencyHistogram::bucket(999'999), LatencyHistogram::kFine + LatencyHistogram::kMedium - 1);
  EXPECT_EQ(LatencyHistogram::bucket(1'000'000), LatencyHistogram::kFine + LatencyHistogram::kMedium);
  EXPECT_EQ(LatencyHistogram::bucket(99'999'999), LatencyHistogram::kBuckets - 2);
  EXPECT_EQ(LatencyHistogram::bucket(100'000'000), LatencyHistogram::kBuckets - 1);
  EXPECT_EQ(LatencyHistogram::bucket(INT64_MAX), LatencyHistogram::kBuckets - 1);
  // Every value lies below its bucket's upper edge and at or above the previous bucket's.
  for (std::int64_t v : {0LL, 1LL, 99LL, 100LL, 150LL, 99'999LL, 100'000LL, 123'456LL, 999'999LL, 1'000'000LL,
                         5'432'100LL, 99'999'999LL}) {
    const auto b = LatencyHistogram::bucket(v);
    EXPECT_LT(v, LatencyHistogram::upper_edge(b)) << v;
    if (b > 0) {
      EXPECT_GE(v, LatencyHistogram::upper_edge(b - 1)) << v;
    }
  }
}

TEST(LatencyHistogram, PercentilesAreUpperEdgesClampedToTheMaximum) {
  LatencyHistogram h;
  EXPECT_EQ(h.summary().count, 0u);
  EXPECT_EQ(h.percentile(0.99), 0);
  for (int i = 1; i <= 1000; ++i) h.record(i * 1000);  // 1 us .. 1 ms, uniform
  const auto s = h.summary();
  EXPECT_EQ(s.count, 1000u);
  EXPECT_EQ(s.min_ns, 1000);
  EXPECT_EQ(s.max_ns, 1'000'000);
  EXPECT_DOUBLE_EQ(s.mean_ns, 500'500.0);
  EXPECT_EQ(s.p50_ns, 501'000);  // the 500th sample, 500 us, lies in [500, 501) us: reported as 501 us
  EXPECT_GE(s.p99_ns, 990'000);
  EXPECT_LE(s.p99_ns, 991'000);
  EXPECT_EQ(s.p999_ns, 1'000'000);  // clamped to the largest sample
  EXPECT_EQ(h.count_above(900'000), 100u);
  h.record(-5);  // a clock step backwards counts as 0
  EXPECT_EQ(h.summary().min_ns, 0);
}

TEST(LatencyHistogram, RendersOneRowPerOccupiedRange) {
  LatencyHistogram h;
  for (int i = 0; i < 90; ++i) h.record(3'000);
  for (int i = 0; i < 10; ++i) h.record(30'000'000);
  const std::string text = h.render(20);
  EXPECT_NE(text.find("90.00%"), std::string::npos) << text;
  EXPECT_NE(text.find("10.00%"), std::string::npos) << text;
  EXPECT_NE(text.find("####################"), std::string::npos) << text;
  h.reset();
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.render(), "");
}

TEST(FormatNs, PicksAReadableUnit) {
  EXPECT_EQ(format_ns(850), "850 ns");
  EXPECT_EQ(format_ns(12'345), "12.3 us");
  EXPECT_EQ(format_ns(2'500'000), "2.50 ms");
  EXPECT_EQ(format_ns(3'000'000'000), "3.00 s");
}

}  // namespace
}  // namespace archangel::rt
