#pragma once
// A fixed-size latency histogram: one writer (the thread it measures) records without locks or
// allocation; any thread may read a summary while it runs (relaxed atomics: a reader may see a
// sample in `count` a moment before its bucket, never a torn value).
//
// Buckets: 100 ns wide below 100 us, 1 us wide to 1 ms, 100 us wide to 100 ms, one overflow
// bucket above. A percentile is reported as the upper edge of its bucket (so never optimistic),
// clamped to the largest sample seen.
#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

namespace archangel::rt {

struct HistogramSummary {
  std::uint64_t count = 0;
  std::int64_t min_ns = 0;
  std::int64_t max_ns = 0;
  double mean_ns = 0;
  std::int64_t p50_ns = 0;
  std::int64_t p90_ns = 0;
  std::int64_t p99_ns = 0;
  std::int64_t p999_ns = 0;
};

class LatencyHistogram {
 public:
  static constexpr std::size_t kFine = 1000;    // [0, 100 us) by 100 ns
  static constexpr std::size_t kMedium = 900;   // [100 us, 1 ms) by 1 us
  static constexpr std::size_t kCoarse = 990;   // [1 ms, 100 ms) by 100 us
  static constexpr std::size_t kBuckets = kFine + kMedium + kCoarse + 1;

  // The writer thread only. Negative values count as 0.
  void record(std::int64_t ns) noexcept {
    if (ns < 0) ns = 0;
    const std::size_t b = bucket(ns);
    buckets_[b].store(buckets_[b].load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    const auto n = count_.load(std::memory_order_relaxed);
    if (n == 0 || ns < min_.load(std::memory_order_relaxed)) min_.store(ns, std::memory_order_relaxed);
    if (ns > max_.load(std::memory_order_relaxed)) max_.store(ns, std::memory_order_relaxed);
    sum_.store(sum_.load(std::memory_order_relaxed) + ns, std::memory_order_relaxed);
    count_.store(n + 1, std::memory_order_release);
  }

  // Any thread.
  [[nodiscard]] HistogramSummary summary() const noexcept;
  [[nodiscard]] std::uint64_t count() const noexcept { return count_.load(std::memory_order_acquire); }
  // The value below which a share `q` (0..1) of the samples lie.
  [[nodiscard]] std::int64_t percentile(double q) const noexcept;
  // Samples above `ns` (bucket resolution).
  [[nodiscard]] std::uint64_t count_above(std::int64_t ns) const noexcept;
  // Samples per whole microsecond, [k, k+1) us for k < max_us, everything above in the last bin
  // (cyclictest -h's layout). Buckets wider than 1 us count at their upper edge.
  [[nodiscard]] std::vector<std::uint64_t> per_microsecond(std::size_t max_us) const;
  // A text histogram: one line per decade-ish range with a bar (for bench-loop and status).
  [[nodiscard]] std::string render(int width = 50) const;
  // Only while no thread records.
  void reset() noexcept;

  [[nodiscard]] static constexpr std::size_t bucket(std::int64_t ns) noexcept {
    if (ns < 100'000) return static_cast<std::size_t>(ns / 100);
    if (ns < 1'000'000) return kFine + static_cast<std::size_t>((ns - 100'000) / 1000);
    if (ns < 100'000'000) return kFine + kMedium + static_cast<std::size_t>((ns - 1'000'000) / 100'000);
    return kBuckets - 1;
  }
  // The exclusive upper edge of bucket `b` (the overflow bucket: INT64_MAX).
  [[nodiscard]] static constexpr std::int64_t upper_edge(std::size_t b) noexcept {
    if (b < kFine) return static_cast<std::int64_t>(b + 1) * 100;
    if (b < kFine + kMedium) return 100'000 + static_cast<std::int64_t>(b - kFine + 1) * 1000;
    if (b < kBuckets - 1) return 1'000'000 + static_cast<std::int64_t>(b - kFine - kMedium + 1) * 100'000;
    return INT64_MAX;
  }

 private:
  std::array<std::atomic<std::uint64_t>, kBuckets> buckets_{};
  std::atomic<std::uint64_t> count_{0};
  std::atomic<std::int64_t> min_{0};
  std::atomic<std::int64_t> max_{0};
  std::atomic<std::int64_t> sum_{0};
};

// "12.3 us" style, for messages.
[[nodiscard]] std::string format_ns(std::int64_t ns);

}  // namespace archangel::rt
