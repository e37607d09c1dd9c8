// Frame published in shared memory -> command handed to the transport (issue: p50 <= 5 us,
// p99 <= 10 us), against its baseline in the same run: iceoryx alone (the same frame published ->
// taken by the subscriber).
//
// Two threads on different CPUs, SCHED_FIFO when allowed, an in-process iceoryx RouDi:
//   publisher thread: every --gap-us, stamps CLOCK_MONOTONIC into a WorldFrame and publishes it
//                     (1.6 KiB through iceoryx);
//   control thread:   polls its subscriber; for each new frame, either
//                       baseline - records now - stamp (iceoryx alone), or
//                       full     - runs the real control path: ShmVisionSource -> Controller::cycle
//                                  (engine, motion, command generator; goal scoring behaviours)
//                                  -> the robot's CommandQueue -> Sender::tick -> Transport::write,
//                                  which records now - stamp.
// Rounds alternate (baseline, full, baseline, ...) so drift hits both alike. With --compare-loan
// a third kind of round joins them: iceoryx alone again, but with the publisher loaning each chunk
// when it sends (as before BytePublisher::prepare), so what preparing the chunk saves is measured
// in the same run (reported as a ratio against the baseline). What this leaves out
// on purpose: the waits the configuration sets (the phase of the control period, the sender's
// interval); they are chosen, not costs of the path. Allocations on the control thread are
// counted over the whole measurement (expected 0).
//
// At the start of every round the same two threads spin for --probe-ms (support/cpu_probe.hpp)
// and record how often and how long their CPUs are taken from them; the report then gives what
// that costs: the share of samples that would take over 10 us, in the probed moments, even if a
// sample needed no more CPU than the fastest publish and the fastest control path.
//
//   build/release/bench/bench_frame_to_command [--rounds 10] [--samples 2000] [--gap-us 200]
//                                              [--probe-ms 100] [--compare-loan] [--no-fifo] [--json]
#include <algorithm>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/parse.hpp>
#include <archangel/config/system.hpp>
#include <archangel/drivers/command_generators.hpp>
#include <archangel/drivers/control_pc.hpp>
#include <archangel/rt/clock.hpp>
#include <archangel/rt/controller.hpp>
#include <archangel/rt/histogram.hpp>
#include <archangel/rt/process.hpp>
#include <archangel/rt/sender.hpp>
#include <archangel/shm/middleware.hpp>

#include "alloc_counter.hpp"
#include "support/cpu_probe.hpp"

using namespace archangel;

namespace {

// A spin-wait hint, so the polling loop leaves the shared cache lines and the other hardware thread
// alone between reads: PAUSE on x86-64, YIELD on arm64, nothing where there is none.
inline void cpu_relax() noexcept {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__) || defined(__arm__)
  asm volatile("yield" ::: "memory");
#endif
}

// The transport at the end of the path: records when the command reached it.
class StampTransport final : public rt::Transport {
 public:
  rt::WriteStatus write(const shm::Command&) noexcept override {
    if (stamp_ != 0) {
      const std::int64_t now = rt::monotonic_ns();
      histogram->record(now - stamp_);
      path->record(now - path_start_);
      stamp_ = 0;
      ++written;
    }
    return rt::WriteStatus::ok;
  }
  [[nodiscard]] const char* describe() const noexcept override { return "stamp"; }
  void expect(std::int64_t stamp, std::int64_t path_start) noexcept {
    stamp_ = stamp;
    path_start_ = path_start;
  }
  rt::LatencyHistogram* histogram = nullptr;
  rt::LatencyHistogram* path = nullptr;
  std::uint64_t written = 0;

 private:
  std::int64_t stamp_ = 0;
  std::int64_t path_start_ = 0;
};

struct Args {
  int rounds = 10;
  int samples = 2000;
  int gap_us = 200;
  int probe_ms = 100;  // per round
  bool json = false;
  bool fifo = true;
  bool compare_loan = false;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    const auto next = [&] {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", s.c_str());
        std::exit(2);
      }
      return std::atoi(argv[++i]);
    };
    if (s == "--rounds") {
      a.rounds = next();
    } else if (s == "--samples") {
      a.samples = next();
    } else if (s == "--gap-us") {
      a.gap_us = next();
    } else if (s == "--probe-ms") {
      a.probe_ms = next();
    } else if (s == "--json") {
      a.json = true;
    } else if (s == "--compare-loan") {
      a.compare_loan = true;
    } else if (s == "--no-fifo") {
      a.fifo = false;
    } else {
      std::fprintf(stderr,
                   "usage: %s [--rounds N] [--samples N] [--gap-us N] [--probe-ms N] [--compare-loan] [--no-fifo] "
                   "[--json]\n",
                   argv[0]);
      std::exit(2);
    }
  }
  if (a.rounds < 1 || a.samples < 1 || a.gap_us < 10 || a.probe_ms < 0) {
    std::fprintf(stderr, "rounds and samples must be positive, gap at least 10 us, probe time not negative\n");
    std::exit(2);
  }
  return a;
}

// A frame of the goal-scoring scene: the robot behind the ball, lined up with their goal.
shm::WorldFrame scene() {
  shm::WorldFrame f;
  f.ball.found = 1;
  f.ball.x = 1500;
  f.ball.y = 760;
  f.blue[0].found = 1;
  f.blue[0].x = 700;
  f.blue[0].y = 760;
  return f;
}

void print(const char* name, const rt::HistogramSummary& s) {
  std::printf("%-26s n %7llu  min %6.2f  p50 %6.2f  p99 %6.2f  p99.9 %7.2f  max %8.2f us\n", name,
              static_cast<unsigned long long>(s.count), static_cast<double>(s.min_ns) * 1e-3,
              static_cast<double>(s.p50_ns) * 1e-3, static_cast<double>(s.p99_ns) * 1e-3,
              static_cast<double>(s.p999_ns) * 1e-3, static_cast<double>(s.max_ns) * 1e-3);
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse(argc, argv);
  const std::string src = ARCHANGEL_SOURCE_DIR;
  config::Diagnostics diags;
  auto cfg = config::load_config(src + "/config/challenges/goal_scoring.xml", diags);
  if (!cfg) {
    config::write_diagnostics(std::cerr, diags, config::DiagnosticFormat::gcc);
    return 1;
  }
  const auto set = behaviours::load_behaviour_set(cfg->behaviour_paths, diags);
  const auto table = behaviours::compile(set, diags, {});
  if (!table) {
    config::write_diagnostics(std::cerr, diags, config::DiagnosticFormat::gcc);
    return 1;
  }

  rt::RealtimeReport rt_report = rt::prepare_process({});
  if (!args.fifo) rt_report.fifo_allowed = false;
  for (const auto& w : rt_report.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  std::unique_ptr<shm::Middleware> mw;
  try {
    mw = std::make_unique<shm::Middleware>(shm::MiddlewareConfig{shm::RouDi::in_process, "bench_frame_to_command"});
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }

  // The control side, as the runtime builds it.
  std::vector<std::unique_ptr<rt::CommandGenerator>> generators;
  std::unique_ptr<rt::Controller> made;
  try {
    made = drivers::make_controller(*cfg, *table, generators);  // the scenario's one robot
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  rt::Controller& controller = *made;
  auto queue = std::make_unique<rt::RobotCommandQueue>();
  StampTransport transport;
  rt::Sender sender("bench", 1'000'000, {{0, queue.get(), &transport, rt::SequencerConfig{}}});
  drivers::ShmVisionSource source;
  shm::Publisher<shm::WorldFrame> publisher(shm::kWorldFrameTopic);

  auto baseline = std::make_unique<rt::LatencyHistogram>();
  auto full = std::make_unique<rt::LatencyHistogram>();
  auto path = std::make_unique<rt::LatencyHistogram>();
  auto hop = std::make_unique<rt::LatencyHistogram>();
  auto loaning = std::make_unique<rt::LatencyHistogram>();  // --compare-loan: iceoryx alone, loan at send
  transport.histogram = full.get();
  transport.path = path.get();
  std::atomic<std::uint64_t> consumed{0};
  enum Mode : int { kBaseline, kFull, kLoaning };
  const int kinds = args.compare_loan ? 3 : 2;  // kinds of round, in turn
  std::atomic<int> mode{kBaseline};
  std::atomic<bool> done{false};
  std::uint64_t allocations = 0;
  std::int64_t publish_min = INT64_MAX;  // stamp -> send() returned, the publisher's fastest

  // The machine's share, probed between the rounds: at each round's start both threads spin for
  // --probe-ms and record the gaps (support/cpu_probe.hpp); the publisher reads the kernel's
  // interrupt counts around each probe.
  const std::int64_t probe_ns = static_cast<std::int64_t>(args.probe_ms) * 1'000'000;
  bench::CpuProbe probe_ctl;
  bench::CpuProbe probe_pub;
  std::atomic<int> probe_go{0};    // round + 1 whose probe the control thread is to run
  std::atomic<int> probe_done{0};  // round + 1 whose probe it has run
  std::vector<std::uint64_t> irq_total;
  const auto irq_rate = [&](std::size_t cpu) {
    if (cpu >= irq_total.size() || probe_pub.seconds() <= 0) return 0.0;
    return static_cast<double>(irq_total[cpu]) / probe_pub.seconds();
  };

  rt::RtThread control;
  rt::RtThread pub;
  const auto w1 = control.start({"bench-ctl", 80, 1}, rt_report.fifo_allowed, [&] {
    auto frame = std::make_unique<shm::WorldFrame>();
    std::uint64_t last = 0;
    test::AllocationCounter::arm();
    while (!done.load(std::memory_order_acquire)) {
      if (const int go = probe_go.load(std::memory_order_acquire); go != probe_done.load(std::memory_order_relaxed)) {
        probe_ctl.run(probe_ns);
        probe_done.store(go, std::memory_order_release);
        continue;
      }
      if (!source.latest(*frame) || frame->frame_number == last) {  // poll, gently on the shared lines
        cpu_relax();
        continue;
      }
      last = frame->frame_number;
      const std::int64_t stamp = frame->capture_time_ns;
      if (const int m = mode.load(std::memory_order_relaxed); m != kFull) {
        (m == kBaseline ? baseline : loaning)->record(rt::monotonic_ns() - stamp);
      } else {
        const std::int64_t now = rt::monotonic_ns();
        hop->record(now - stamp);
        (void)controller.cycle(frame.get(), now);
        queue->push(controller.robot(0).command);
        transport.expect(stamp, now);
        sender.tick(now);
      }
      consumed.store(last, std::memory_order_release);
    }
    test::AllocationCounter::disarm();
    allocations = test::AllocationCounter::count();
  });
  std::vector<std::string> w2;
  w2 = pub.start({"bench-pub", 70, 0}, rt_report.fifo_allowed, [&] {
    shm::WorldFrame f = scene();
    std::uint64_t seq = 0;
    for (int round = 0; round < kinds * args.rounds; ++round) {
      if (probe_ns > 0) {  // between rounds: the reads of /proc allocate, the probe does not
        const auto before = bench::interrupts_per_cpu();
        probe_go.store(round + 1, std::memory_order_release);
        probe_pub.run(probe_ns);
        while (probe_done.load(std::memory_order_acquire) != round + 1) {
        }
        const auto after = bench::interrupts_per_cpu();
        irq_total.resize(std::min(before.size(), after.size()));
        for (std::size_t c = 0; c < irq_total.size(); ++c) irq_total[c] += after[c] - before[c];
      }
      const int m = round % kinds;
      mode.store(m, std::memory_order_relaxed);
      for (int i = 0; i < args.samples; ++i) {
        // Spin through the gap rather than sleep: a wake-up's cold caches and C-state exit would be
        // the publisher's cost, not the path's.
        const std::int64_t until = rt::monotonic_ns() + args.gap_us * 1000LL;
        while (rt::monotonic_ns() < until) {
        }
        f.frame_number = ++seq;
        f.capture_time_ns = rt::monotonic_ns();
        // publish() in its parts, so the publisher's fastest time to hand a frame over does not
        // include loaning the next chunk, which it does after the frame is on its way.
        // In a --compare-loan round nothing is prepared, so every send but the round's first loans
        // (and so does the first send of the round after it: 2 samples in 2000 per round).
        if (!publisher.send(f)) continue;
        if (m != kLoaning) {
          publish_min = std::min(publish_min, rt::monotonic_ns() - f.capture_time_ns);
          (void)publisher.prepare();
        }
        // The next frame only after this one was handled, so samples do not overlap.
        const std::int64_t give_up = rt::monotonic_ns() + 100'000'000;
        while (consumed.load(std::memory_order_acquire) < seq && rt::monotonic_ns() < give_up) {
        }
      }
    }
    done.store(true, std::memory_order_release);
  });
  for (const auto& w : w1) std::fprintf(stderr, "warning: %s\n", w.c_str());
  for (const auto& w : w2) std::fprintf(stderr, "warning: %s\n", w.c_str());
  pub.join();
  control.join();

  const auto b = baseline->summary();
  const auto f = full->summary();
  const double r50 = b.p50_ns > 0 ? static_cast<double>(f.p50_ns) / static_cast<double>(b.p50_ns) : 0;
  const double r99 = b.p99_ns > 0 ? static_cast<double>(f.p99_ns) / static_cast<double>(b.p99_ns) : 0;
  const auto l = loaning->summary();  // --compare-loan
  const double l50 = l.p50_ns > 0 ? static_cast<double>(b.p50_ns) / static_cast<double>(l.p50_ns) : 0;
  const double l99 = l.p99_ns > 0 ? static_cast<double>(b.p99_ns) / static_cast<double>(l.p99_ns) : 0;
  // The floor the machine set in the probed moments: the share of samples over 10 us for a
  // sample that needs no more than the fastest publish on CPU 0 and then the fastest control path
  // on CPU 1 (taking the frame from iceoryx and the cache lines crossing left out).
  constexpr std::int64_t kBound = 10'000;
  const auto path_summary = path->summary();
  const bool have_floor = probe_ns > 0 && publish_min != INT64_MAX && path_summary.count > 0;  // something published
  const double floor =
      have_floor ? bench::CpuProbe::fraction_over(probe_pub, publish_min, probe_ctl, path_summary.min_ns, kBound) : 0;
  if (args.json) {
    std::printf(
        "{\"baseline\":{\"count\":%llu,\"p50_ns\":%lld,\"p99_ns\":%lld,\"p999_ns\":%lld,\"max_ns\":%lld},"
        "\"full\":{\"count\":%llu,\"p50_ns\":%lld,\"p99_ns\":%lld,\"p999_ns\":%lld,\"max_ns\":%lld},"
        "\"ratio_p50\":%.3f,\"ratio_p99\":%.3f,\"allocations\":%llu,\"fifo\":%s,"
        "\"probe\":{\"seconds\":%.2f,\"lost_cpu0\":%.4f,\"lost_cpu1\":%.4f,\"over_10us_per_s_cpu0\":%.1f,"
        "\"over_10us_per_s_cpu1\":%.1f,\"interrupts_per_s_cpu0\":%.1f,\"interrupts_per_s_cpu1\":%.1f,"
        "\"fraction_over_10us\":%.4f}",
        static_cast<unsigned long long>(b.count), static_cast<long long>(b.p50_ns), static_cast<long long>(b.p99_ns),
        static_cast<long long>(b.p999_ns), static_cast<long long>(b.max_ns), static_cast<unsigned long long>(f.count),
        static_cast<long long>(f.p50_ns), static_cast<long long>(f.p99_ns), static_cast<long long>(f.p999_ns),
        static_cast<long long>(f.max_ns), r50, r99, static_cast<unsigned long long>(allocations),
        rt_report.fifo_allowed ? "true" : "false", probe_ctl.seconds(), probe_pub.lost_fraction(),
        probe_ctl.lost_fraction(), probe_pub.rate_over(kBound), probe_ctl.rate_over(kBound), irq_rate(0), irq_rate(1),
        floor);
    if (args.compare_loan) {
      std::printf(",\"loaning\":{\"count\":%llu,\"p50_ns\":%lld,\"p99_ns\":%lld,\"p999_ns\":%lld,\"max_ns\":%lld},"
                  "\"prepared_over_loaning_p50\":%.3f,\"prepared_over_loaning_p99\":%.3f",
                  static_cast<unsigned long long>(l.count), static_cast<long long>(l.p50_ns),
                  static_cast<long long>(l.p99_ns), static_cast<long long>(l.p999_ns), static_cast<long long>(l.max_ns),
                  l50, l99);
    }
    std::printf("}\n");
    return 0;
  }
  std::printf("frame published in shared memory -> command handed to the transport (%d rounds x %d samples each, "
              "%s)\n",
              args.rounds, args.samples, rt_report.fifo_allowed ? "SCHED_FIFO, control on CPU 1, publisher on CPU 0"
                                                                : "best effort");
  print("iceoryx alone (baseline)", b);
  if (args.compare_loan) print("iceoryx alone, loan at send", l);
  print("frame -> command", f);
  print("  of which the iceoryx hop", hop->summary());
  print("  of which the control path", path_summary);
  std::printf("ratio p50 %.2f, p99 %.2f; the path adds p50 %.2f us; claims: p50 <= 5 us %s, p99 <= 10 us %s\n", r50,
              r99, static_cast<double>(f.p50_ns - b.p50_ns) * 1e-3, f.p50_ns <= 5000 ? "met" : "NOT met",
              f.p99_ns <= 10000 ? "met" : "NOT met");
  if (args.compare_loan) {
    std::printf("iceoryx alone, the prepared chunk against a loan at each send: p50 %.2f vs %.2f us (ratio %.2f), "
                "p99 %.2f vs %.2f us (ratio %.2f)\n",
                static_cast<double>(b.p50_ns) * 1e-3, static_cast<double>(l.p50_ns) * 1e-3, l50,
                static_cast<double>(b.p99_ns) * 1e-3, static_cast<double>(l.p99_ns) * 1e-3, l99);
  }
  std::printf("allocations on the control thread: %llu\n", static_cast<unsigned long long>(allocations));
  if (probe_ns > 0) {
    std::printf("the machine, probed %.1f s between the rounds (a thread spinning at the same priority on each CPU):\n",
                probe_ctl.seconds());
    const auto line = [&](int cpu, const bench::CpuProbe& p) {
      std::printf("  CPU %d: %.1f %% of the time taken away; %.0f times/s for over 10 us (median %.1f us); ", cpu,
                  100 * p.lost_fraction(), p.rate_over(kBound), static_cast<double>(p.median_over(kBound)) * 1e-3);
      if (static_cast<std::size_t>(cpu) < irq_total.size()) {
        std::printf("the kernel delivered %.0f interrupts/s there meanwhile\n", irq_rate(static_cast<std::size_t>(cpu)));
      } else {
        std::printf("interrupt counts unknown (/proc/interrupts not readable)\n");
      }
    };
    line(0, probe_pub);
    line(1, probe_ctl);
    if (have_floor) {
      std::printf("  floor: a sample needing only %.2f us of CPU 0 (the fastest publish) and then %.2f us of CPU 1 "
                  "(the fastest control path) takes over 10 us at %.2f %% of the probed moments%s\n",
                  static_cast<double>(publish_min) * 1e-3, static_cast<double>(path_summary.min_ns) * 1e-3, 100 * floor,
                  floor >= 0.01 ? ": by this estimate, p99 <= 10 us is out of reach in these minutes" : "");
    }
    const auto share = [&](const rt::LatencyHistogram& h) {
      return h.count() > 0 ? 100.0 * static_cast<double>(h.count_above(kBound)) / static_cast<double>(h.count()) : 0.0;
    };
    const double measured = share(*full);
    std::printf("  measured over 10 us: %.2f %% of frame -> command samples, %.2f %% of iceoryx-alone samples%s\n",
                measured, share(*baseline),
                have_floor && measured < 100 * floor
                    ? " (below the floor: the spinning probe was interrupted more often than the samples were, so "
                      "the floor overstates what the machine took from them)"
                    : "");
  }
  return 0;
}
