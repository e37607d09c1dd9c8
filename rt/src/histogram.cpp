#include "archangel/rt/histogram.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace archangel::rt {

std::int64_t LatencyHistogram::percentile(double q) const noexcept {
  const std::uint64_t n = count();
  if (n == 0) return 0;
  q = std::clamp(q, 0.0, 1.0);
  // The smallest bucket whose cumulative count reaches ceil(q * n) (at least the first sample).
  const auto want = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(n))));
  std::uint64_t seen = 0;
  const std::int64_t max = max_.load(std::memory_order_relaxed);
  for (std::size_t b = 0; b < kBuckets; ++b) {
    seen += buckets_[b].load(std::memory_order_relaxed);
    if (seen >= want) return std::min(upper_edge(b), max);
  }
  return max;
}

std::vector<std::uint64_t> LatencyHistogram::per_microsecond(std::size_t max_us) const {
  std::vector<std::uint64_t> out(max_us + 1, 0);
  for (std::size_t b = 0; b < kBuckets; ++b) {
    const std::uint64_t c = buckets_[b].load(std::memory_order_relaxed);
    if (c == 0) continue;
    // A bucket within one microsecond goes to that microsecond; a wider one to its last.
    const std::int64_t edge = upper_edge(b);
    const auto us = edge == INT64_MAX ? max_us : static_cast<std::size_t>((edge - 1) / 1000);
    out[std::min(us, max_us)] += c;
  }
  return out;
}

std::uint64_t LatencyHistogram::count_above(std::int64_t ns) const noexcept {
  std::uint64_t n = 0;
  for (std::size_t b = bucket(ns) + 1; b < kBuckets; ++b) n += buckets_[b].load(std::memory_order_relaxed);
  return n;
}

HistogramSummary LatencyHistogram::summary() const noexcept {
  HistogramSummary s;
  s.count = count();
  if (s.count == 0) return s;
  s.min_ns = min_.load(std::memory_order_relaxed);
  s.max_ns = max_.load(std::memory_order_relaxed);
  s.mean_ns = static_cast<double>(sum_.load(std::memory_order_relaxed)) / static_cast<double>(s.count);
  s.p50_ns = percentile(0.50);
  s.p90_ns = percentile(0.90);
  s.p99_ns = percentile(0.99);
  s.p999_ns = percentile(0.999);
  return s;
}

void LatencyHistogram::reset() noexcept {
  for (auto& b : buckets_) b.store(0, std::memory_order_relaxed);
  count_.store(0, std::memory_order_relaxed);
  min_.store(0, std::memory_order_relaxed);
  max_.store(0, std::memory_order_relaxed);
  sum_.store(0, std::memory_order_relaxed);
}

std::string format_ns(std::int64_t ns) {
  char buf[32];
  const double v = static_cast<double>(ns);
  if (ns < 1000) {
    std::snprintf(buf, sizeof buf, "%lld ns", static_cast<long long>(ns));
  } else if (ns < 1'000'000) {
    std::snprintf(buf, sizeof buf, "%.1f us", v / 1e3);
  } else if (ns < 1'000'000'000) {
    std::snprintf(buf, sizeof buf, "%.2f ms", v / 1e6);
  } else {
    std::snprintf(buf, sizeof buf, "%.2f s", v / 1e9);
  }
  return buf;
}

std::string LatencyHistogram::render(int width) const {
  // Rows: 1-2-5 steps from 1 us; each row counts the samples below its edge and above the last.
  static constexpr std::int64_t kEdges[] = {1'000,     2'000,      5'000,      10'000,     20'000,     50'000,
                                            100'000,   200'000,    500'000,    1'000'000,  2'000'000,  5'000'000,
                                            10'000'000, 20'000'000, 50'000'000, 100'000'000, INT64_MAX};
  std::uint64_t rows[std::size(kEdges)] = {};
  for (std::size_t b = 0; b < kBuckets; ++b) {
    const std::uint64_t c = buckets_[b].load(std::memory_order_relaxed);
    if (c == 0) continue;
    const std::int64_t edge = upper_edge(b);
    std::size_t r = 0;
    while (r + 1 < std::size(kEdges) && edge > kEdges[r]) ++r;
    rows[r] += c;
  }
  const std::uint64_t total = count();
  std::uint64_t biggest = 1;
  for (auto r : rows) biggest = std::max(biggest, r);
  std::string out;
  std::int64_t lo = 0;
  for (std::size_t r = 0; r < std::size(kEdges); ++r) {
    if (rows[r] != 0) {
      char label[64];
      std::snprintf(label, sizeof label, "%10s .. %-10s", format_ns(lo).c_str(),
                    kEdges[r] == INT64_MAX ? "more" : format_ns(kEdges[r]).c_str());
      const int bar = static_cast<int>(static_cast<double>(rows[r]) / static_cast<double>(biggest) * width + 0.5);
      char tail[64];
      std::snprintf(tail, sizeof tail, " %10llu  %6.2f%%\n", static_cast<unsigned long long>(rows[r]),
                    total == 0 ? 0.0 : 100.0 * static_cast<double>(rows[r]) / static_cast<double>(total));
      out += label;
      out += ' ';
      out += std::string(static_cast<std::size_t>(std::max(bar, 1)), '#');
      out += std::string(static_cast<std::size_t>(width - std::max(bar, 1)), ' ');
      out += tail;
    }
    lo = kEdges[r];
  }
  return out;
}

}  // namespace archangel::rt
