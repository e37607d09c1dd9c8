#pragma once
// What the machine itself takes from a thread that never gives up its CPU: a SCHED_FIFO thread
// spins on CLOCK_MONOTONIC and records every gap between two readings longer than a threshold
// (an interrupt, or on a virtual machine the host running something else on that vCPU). From the
// gaps: how often and for how long the CPU is taken away, and what that does to a latency
// measured across two such CPUs — the share of moments at which even a sample needing only a
// little CPU time on each would take longer than a bound. hwlatdetect and cyclictest measure the
// same thing in other ways; this one runs inside the benchmark, between its rounds, so it sees
// the same minutes as the samples (a virtual machine's share changes within seconds).
//
// Threading: run() on the probing thread; the rest afterwards, on any thread. run() allocates
// nothing while it spins (the gap buffer is reserved in the constructor); the analysis does.
#include <algorithm>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <archangel/rt/clock.hpp>

namespace archangel::bench {

class CpuProbe {
 public:
  explicit CpuProbe(std::int64_t threshold_ns = 1000, std::size_t max_gaps = 1U << 20, std::size_t max_runs = 1024)
      : threshold_ns_(threshold_ns) {
    starts_.reserve(max_gaps);
    lengths_.reserve(max_gaps);
    runs_.reserve(max_runs);
  }

  // Spins for `duration_ns` on the calling thread, adding to what earlier runs recorded (so
  // short runs between a benchmark's rounds probe the same minutes as the rounds).
  void run(std::int64_t duration_ns) noexcept {
    const bool keep = runs_.size() < runs_.capacity();  // past its room a run is spun, not recorded
    const std::int64_t begin = rt::monotonic_ns();
    const std::int64_t end = begin + duration_ns;
    std::int64_t previous = begin;
    while (previous < end) {
      const std::int64_t now = rt::monotonic_ns();
      if (keep && now - previous > threshold_ns_ && starts_.size() < starts_.capacity()) {
        starts_.push_back(previous);
        lengths_.push_back(now - previous);
      }
      previous = now;
    }
    if (keep) runs_.push_back({begin, previous});
  }

  // A probe made of runs and gaps recorded elsewhere (and for tests): runs as {begin, end}, in
  // order; gaps sorted, apart, inside the runs.
  static CpuProbe from_gaps(const std::vector<std::pair<std::int64_t, std::int64_t>>& runs,
                            std::vector<std::int64_t> starts, std::vector<std::int64_t> lengths) {
    CpuProbe p(1000, 0, runs.size());
    for (const auto& [begin, end] : runs) p.runs_.push_back({begin, end});
    p.starts_ = std::move(starts);
    p.lengths_ = std::move(lengths);
    return p;
  }

  [[nodiscard]] double seconds() const noexcept {
    std::int64_t ns = 0;
    for (const auto& r : runs_) ns += r.end - r.begin;
    return static_cast<double>(ns) * 1e-9;
  }
  // Gaps longer than `ns`, per second.
  [[nodiscard]] double rate_over(std::int64_t ns) const noexcept {
    const auto n = std::count_if(lengths_.begin(), lengths_.end(), [&](std::int64_t l) { return l > ns; });
    return seconds() > 0 ? static_cast<double>(n) / seconds() : 0;
  }
  // The share of the time the thread did not run.
  [[nodiscard]] double lost_fraction() const noexcept {
    std::int64_t lost = 0;
    for (const auto l : lengths_) lost += l;
    return seconds() > 0 ? static_cast<double>(lost) * 1e-9 / seconds() : 0;
  }
  [[nodiscard]] std::int64_t median_over(std::int64_t ns) const {
    std::vector<std::int64_t> v;
    for (const auto l : lengths_) {
      if (l > ns) v.push_back(l);
    }
    if (v.empty()) return 0;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  }

  // Whether the probing thread was running at `t` (inside a run and not in a gap).
  [[nodiscard]] bool running_at(std::int64_t t) const noexcept {
    if (!covers(t, t + 1)) return false;
    const auto k = static_cast<std::size_t>(std::upper_bound(starts_.begin(), starts_.end(), t) - starts_.begin());
    return k == 0 || t >= starts_[k - 1] + lengths_[k - 1];
  }
  // Whether one run covers [from, to).
  [[nodiscard]] bool covers(std::int64_t from, std::int64_t to) const noexcept {
    return std::any_of(runs_.begin(), runs_.end(), [&](const Run& r) { return r.begin <= from && to <= r.end; });
  }

  // When work needing `work_ns` of this CPU, ready at `t`, is done: `t + work_ns` plus the time
  // the CPU was taken away meanwhile.
  [[nodiscard]] std::int64_t finish(std::int64_t t, std::int64_t work_ns) const noexcept {
    auto k = static_cast<std::size_t>(std::upper_bound(starts_.begin(), starts_.end(), t) - starts_.begin());
    if (k > 0 && starts_[k - 1] + lengths_[k - 1] > t) --k;  // t is inside gap k
    std::int64_t at = t;
    std::int64_t left = work_ns;
    for (; k < starts_.size() && at + left > starts_[k]; ++k) {
      if (at < starts_[k]) left -= starts_[k] - at;  // runs until the gap
      at = starts_[k] + lengths_[k];
    }
    return at + left;
  }

  // The share of start moments, every `step_ns` while `first` runs, at which a sample needing
  // `first_ns` of `first`'s CPU and then `second_ns` of `second`'s (a frame published on one CPU
  // and handled on the other) is not done within `bound_ns`. Only moments both probes cover
  // (with room for the sample to finish) count: the two must have run at the same times.
  [[nodiscard]] static double fraction_over(const CpuProbe& first, std::int64_t first_ns, const CpuProbe& second,
                                            std::int64_t second_ns, std::int64_t bound_ns,
                                            std::int64_t step_ns = 250) {
    const std::int64_t room = 4 * bound_ns;
    std::int64_t hit = 0;
    std::int64_t total = 0;
    for (const auto& r : first.runs_) {
      for (std::int64_t t = r.begin; t + room < r.end; t += step_ns) {
        if (!second.covers(t, t + room) || !first.running_at(t)) continue;
        ++total;
        if (second.finish(first.finish(t, first_ns), second_ns) - t > bound_ns) ++hit;
      }
    }
    return total > 0 ? static_cast<double>(hit) / static_cast<double>(total) : 0;
  }

 private:
  struct Run {
    std::int64_t begin;
    std::int64_t end;
  };
  std::int64_t threshold_ns_;
  std::vector<Run> runs_;
  std::vector<std::int64_t> starts_;
  std::vector<std::int64_t> lengths_;
};

// Interrupts the guest kernel delivered to each CPU so far (/proc/interrupts, all sources): read
// before and after a probe, the difference says how many of the probe's gaps the kernel saw.
inline std::vector<std::uint64_t> interrupts_per_cpu() {
  std::vector<std::uint64_t> out;
  std::ifstream in("/proc/interrupts");
  std::string line;
  if (!std::getline(in, line)) return out;
  std::istringstream header(line);
  std::string word;
  while (header >> word) out.push_back(0);  // CPU0 CPU1 ...
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string label;
    row >> label;
    for (auto& n : out) {
      std::uint64_t v = 0;
      if (!(row >> v)) break;
      n += v;
    }
  }
  return out;
}

}  // namespace archangel::bench
