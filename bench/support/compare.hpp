#pragma once
// Runs the registered Google Benchmarks and then prints, for each declared comparison, the ratio
// of a subject's time to its baseline's, both measured in this run (STYLE 13), plus any absolute
// bound a claim makes. Benchmarks report; they do not fail a build.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <unistd.h>
#include <map>
#include <string>
#include <vector>

namespace archangel::bench {

struct Ratio {
  std::string subject;
  std::string baseline;
  double max_ratio;  // the claim; <= 0: no claim, just report
};

struct Bound {
  std::string subject;
  double max_ns;  // the claim on the subject's mean real time per iteration
};

class CollectingReporter : public benchmark::ConsoleReporter {
 public:
  explicit CollectingReporter(bool colour)
      : benchmark::ConsoleReporter(colour ? benchmark::ConsoleReporter::OO_ColorTabular
                                          : benchmark::ConsoleReporter::OO_Tabular) {}
  // With --benchmark_repetitions the median of the repetitions is used, else the single run.
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs) {
      const double ns = r.GetAdjustedRealTime() * to_ns(r.time_unit);
      if (r.run_type == Run::RT_Iteration && r.iterations > 0) {
        ns_[r.run_name.str()] = ns;
      } else if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "median") {
        median_[r.run_name.str()] = ns;
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  [[nodiscard]] std::map<std::string, double> ns() const {
    auto all = ns_;
    for (const auto& [name, v] : median_) all[name] = v;
    return all;
  }

 private:
  static double to_ns(benchmark::TimeUnit u) {
    switch (u) {
      case benchmark::kNanosecond: return 1.0;
      case benchmark::kMicrosecond: return 1e3;
      case benchmark::kMillisecond: return 1e6;
      case benchmark::kSecond: return 1e9;
    }
    return 1.0;
  }
  std::map<std::string, double> ns_;
  std::map<std::string, double> median_;
};

// Colour as --benchmark_color says (auto: only on a terminal); a custom reporter has to be told.
inline bool want_colour(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--benchmark_color=", 0) == 0) {
      const std::string v = a.substr(18);
      if (v == "false" || v == "no" || v == "0") return false;
      if (v == "true" || v == "yes" || v == "1") return true;
    }
  }
  return isatty(STDOUT_FILENO) != 0;
}

inline int run_and_compare(int argc, char** argv, const std::vector<Ratio>& ratios, const std::vector<Bound>& bounds) {
  const bool colour = want_colour(argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  CollectingReporter reporter(colour);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const auto ns = reporter.ns();
  std::printf("\n%-58s %12s %12s %8s %8s\n", "comparison (same run)", "subject", "baseline", "ratio", "claim");
  for (const auto& r : ratios) {
    const auto s = ns.find(r.subject);
    const auto b = ns.find(r.baseline);
    if (s == ns.end() || b == ns.end()) continue;
    const double ratio = s->second / b->second;
    char claim[32] = "-";
    if (r.max_ratio > 0) std::snprintf(claim, sizeof claim, "%s %.2f", ratio <= r.max_ratio ? "<=" : "EXCEEDS", r.max_ratio);
    std::printf("%-58s %10.1fns %10.1fns %8.3f %8s\n", (r.subject + " / " + r.baseline).c_str(), s->second, b->second,
                ratio, claim);
  }
  for (const auto& bd : bounds) {
    const auto s = ns.find(bd.subject);
    if (s == ns.end()) continue;
    std::printf("%-58s %10.1fns %12s %8s %s %.0fns\n", bd.subject.c_str(), s->second, "", "",
                s->second <= bd.max_ns ? "<=" : "EXCEEDS", bd.max_ns);
  }
  benchmark::Shutdown();
  return 0;
}

}  // namespace archangel::bench
