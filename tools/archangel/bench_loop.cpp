// `archangel bench-loop`: the decision cycle's latency as the control PC runs it. The control
// thread runs at the given period with the real engine, motion and command generators on frames
// recorded from a challenge (replayed as fresh vision), its commands going through the queues to
// sender threads; it prints wake-up latency and run time (min, mean, p50, p99, p99.9, max),
// deadline misses and a histogram. With --baseline the same control thread alternates, half a
// second at a time, between its real cycle and an empty one that only sleeps to the same absolute
// deadlines (what cyclictest measures); both wake-up distributions come from the same thread,
// policy and run, so their p99 ratio is the cost of the work on the loop's timing.
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include <archangel/behaviours/dump.hpp>
#include <archangel/behaviours/motion.hpp>
#include <archangel/drivers/command_generators.hpp>
#include <archangel/drivers/sim/challenge.hpp>
#include <archangel/rt/clock.hpp>
#include <archangel/rt/process.hpp>
#include <archangel/rt/runtime.hpp>
#include <archangel/rt/signals.hpp>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "options.hpp"
#include "paths.hpp"

namespace archangel::cli {

namespace {

struct BenchArgs {
  std::uint32_t period_us = 1000;
  double seconds = 60;
  std::string challenge = "goal_scoring";
  std::vector<std::string> behaviours;  // instead of the challenge's shipped ones
  std::string config_dir;
  int priority = 80;
  int cpu = -1;
  bool baseline = false;
  bool json = false;
  bool histogram = false;
  std::string histogram_us;  // file for the per-microsecond wake-up histogram
};

// Recorded frames, replayed in a loop, each as if just captured (10 ms ago).
class ReplayVision final : public rt::VisionSource {
 public:
  explicit ReplayVision(std::vector<shm::WorldFrame> frames) : frames_(std::move(frames)) {}
  bool latest(shm::WorldFrame& out) noexcept override {
    out = frames_[i_];
    out.capture_time_ns = rt::monotonic_ns() - 10'000'000;
    if (++i_ == frames_.size()) i_ = 0;
    return true;
  }

 private:
  std::vector<shm::WorldFrame> frames_;
  std::size_t i_ = 0;
};

// A link that takes every command and goes nowhere (the latency of a real link is not measured).
class NullTransport final : public rt::Transport {
 public:
  rt::WriteStatus write(const shm::Command&) noexcept override { return rt::WriteStatus::ok; }
  [[nodiscard]] const char* describe() const noexcept override { return "null"; }
};

nlohmann::json to_json(const rt::HistogramSummary& s) {
  return {{"count", s.count},   {"min_ns", s.min_ns}, {"mean_ns", s.mean_ns}, {"p50_ns", s.p50_ns},
          {"p90_ns", s.p90_ns}, {"p99_ns", s.p99_ns}, {"p999_ns", s.p999_ns}, {"max_ns", s.max_ns}};
}

std::string line(const char* what, const rt::HistogramSummary& s) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-16s min %9s  mean %9s  p50 %9s  p99 %9s  p99.9 %9s  max %9s\n", what,
                rt::format_ns(s.min_ns).c_str(), rt::format_ns(static_cast<std::int64_t>(s.mean_ns)).c_str(),
                rt::format_ns(s.p50_ns).c_str(), rt::format_ns(s.p99_ns).c_str(), rt::format_ns(s.p999_ns).c_str(),
                rt::format_ns(s.max_ns).c_str());
  return buf;
}

// Sleeps on the main thread until `seconds` have passed or a signal came; true: a signal.
bool wait_for(double seconds, rt::Runtime* drain) {
  const std::int64_t end = rt::monotonic_ns() + static_cast<std::int64_t>(seconds * 1e9);
  auto report = std::make_unique<rt::CycleReport>();
  while (rt::monotonic_ns() < end) {
    if (drain != nullptr) {
      while (drain->pop_report(*report)) {
      }
    }
    if (rt::ShutdownSignals::wait(20'000'000) != 0) return true;
  }
  return false;
}

int run_bench(const BenchArgs& a) {
  rt::ShutdownSignals::block();
  LoadedChallenge loaded;
  if (const int rc = load_challenge("archangel bench-loop", a.challenge, a.config_dir, a.behaviours, std::nullopt, loaded);
      rc != kExitOk) {
    return rc;
  }
  const rt::RealtimeReport report = rt::prepare_process({});
  for (const auto& w : report.warnings) std::cerr << "archangel bench-loop: warning: " << w << "\n";
  if (report.fifo_allowed && a.priority > report.fifo_max_priority) {
    std::cerr << "archangel bench-loop: priority " << a.priority << " is above what this process may use ("
              << report.fifo_max_priority << ")\n";
    return kExitUsage;
  }

  // 20 s of the challenge in lockstep: the frames the engine decides on.
  std::vector<shm::WorldFrame> frames;
  drivers::sim::RunOptions record;
  record.seconds = 20;
  record.on_cycle = [&](double, const shm::WorldFrame& f, const rt::Controller&, const drivers::sim::Simulator&) {
    frames.push_back(f);
  };
  (void)drivers::sim::run_challenge(loaded.cfg, loaded.table, record);
  if (frames.empty()) {
    std::cerr << "archangel bench-loop: the challenge produced no frames\n";
    return kExitInput;
  }

  const std::int64_t period = static_cast<std::int64_t>(a.period_us) * 1000;
  const rt::ThreadPolicy policy{"archangel-ctl", a.priority, a.cpu};
  nlohmann::json out{{"challenge", a.challenge},
                     {"behaviours", a.behaviours.empty() ? nlohmann::json("shipped") : nlohmann::json(a.behaviours)},
                     {"behaviours_hash", behaviours::hex64(loaded.table.source_hash)},
                     {"period_us", a.period_us},
                     {"seconds", a.seconds},
                     {"priority", a.priority},
                     {"cpu", a.cpu},
                     {"sched_fifo", report.fifo_allowed},
                     {"memory_locked", report.memory_locked}};
  // What the figures were measured on: a laptop's are not a control PC's (docs/deployment.md section 2).
  const rt::MachineFacts machine = rt::read_machine(a.cpu);
  const auto said = [](const std::string& v) { return v.empty() ? nlohmann::json() : nlohmann::json(v); };
  out["machine"] = {{"kernel", said(machine.kernel)},
                    {"preemption", said(machine.preemption)},
                    {"preempt_rt", machine.preempt_rt},
                    {"isolated_cpus", said(machine.isolated)},
                    {"nohz_full", said(machine.nohz_full)},
                    {"cpuidle", said(machine.cpuidle)},
                    {"governor", said(machine.governor)},
                    {"interrupts_on_cpus", said(machine.irq_default)},
                    {"smt_siblings", said(machine.smt_siblings)},
                    {"unlike_a_control_pc", rt::machine_shortfalls(machine, a.cpu, "--cpu")}};
  std::string text = "machine: " + rt::describe_machine(machine, a.cpu, "--cpu") + "\n";
  std::vector<std::string> warnings;

  ReplayVision vision(frames);
  NullTransport null;
  const auto& cfg = loaded.cfg;
  std::vector<std::unique_ptr<rt::CommandGenerator>> generators;
  std::unique_ptr<rt::Controller> made;
  try {
    made = drivers::make_controller(cfg, loaded.table, generators);  // as the daemon runs it
  } catch (const std::runtime_error& e) {
    std::cerr << "archangel bench-loop: " << e.what() << "\n";
    return kExitInput;
  }
  rt::Controller& controller = *made;
  std::vector<rt::RobotLink> links;
  for (const auto& rc : cfg.robots) {
    links.push_back({&null, rt::SequencerConfig{rc.link.sequencing, 500'000'000, 1'000'000'000}, rc.link.sender,
                     static_cast<std::int64_t>(rc.link.interval_us) * 1000});
  }
  rt::RuntimeConfig rcfg;
  rcfg.control = {period, 0, rt::Overrun::skip, 0};
  rcfg.control_thread = policy;
  rcfg.sender_priority = std::max(1, a.priority - 10);
  rcfg.fifo_allowed = report.fifo_allowed;
  std::atomic<bool> idle{false};
  if (a.baseline) rcfg.idle = &idle;
  auto runtime = std::make_unique<rt::Runtime>(controller, vision, links, rcfg);
  const auto more = runtime->start();
  warnings.insert(warnings.end(), more.begin(), more.end());
  for (const auto& w : warnings) std::cerr << "archangel bench-loop: warning: " << w << "\n";
  bool signalled = false;
  if (a.baseline) {
    // Alternate work and idle half-seconds, for `seconds` of each.
    const int halves = std::max(2, static_cast<int>(a.seconds * 2));
    for (int h = 0; h < 2 * halves && !signalled; ++h) {
      idle.store(h % 2 == 1, std::memory_order_relaxed);
      signalled = wait_for(0.5, runtime.get());
    }
  } else {
    signalled = wait_for(a.seconds, runtime.get());
  }
  runtime->stop_and_join();
  const auto& s = runtime->control_stats();
  const auto wake = s.wakeup.summary();
  const auto run = s.runtime.summary();
  out["cycles"] = s.cycles.load();
  out["deadline_misses"] = s.deadline_misses.load();
  out["overruns"] = s.overruns.load();
  out["wakeup"] = to_json(wake);
  out["runtime"] = to_json(run);
  out["robots"] = controller.robot_count();
  out["interrupted"] = signalled;
  std::string set = a.challenge;
  if (!a.behaviours.empty()) {
    set += " with";
    for (const auto& b : a.behaviours) set += " " + b;
  }
  char head[256];  // the set's paths, of any length, go before it
  std::snprintf(head, sizeof head, ", %zu robots, period %s): %llu cycles, %llu deadline misses, %llu overruns\n",
                controller.robot_count(), rt::format_ns(period).c_str(),
                static_cast<unsigned long long>(s.cycles.load()),
                static_cast<unsigned long long>(s.deadline_misses.load()),
                static_cast<unsigned long long>(s.overruns.load()));
  text += "control loop (" + set + head + line("  wake-up latency", wake) + line("  run time", run);
  // The run time's tail is mostly the path planner's grid searches: how many there were.
  std::uint64_t replans = 0;
  for (std::size_t i = 0; i < controller.robot_count(); ++i) replans += controller.robot(i).replans.load();
  out["replans"] = replans;
  text += "  path replans (grid searches): " + std::to_string(replans) + "\n";
  const auto base = s.idle_wakeup.summary();
  if (a.baseline) {
    out["baseline"] = {{"cycles", s.idle_cycles.load()}, {"wakeup", to_json(base)}};
    text += "baseline (the same thread, cycles that only sleep, like cyclictest): " +
            std::to_string(s.idle_cycles.load()) + " cycles\n" + line("  wake-up latency", base);
  }
  if (a.baseline && base.p99_ns > 0) {
    const double ratio = static_cast<double>(wake.p99_ns) / static_cast<double>(base.p99_ns);
    out["p99_ratio_to_baseline"] = ratio;
    char r[128];
    std::snprintf(r, sizeof r, "wake-up p99 / baseline p99: %.2f (goal <= 1.10)\n", ratio);
    text += r;
  }
  if (a.histogram) text += "wake-up latency histogram:\n" + s.wakeup.render() + "run time histogram:\n" + s.runtime.render();
  if (!a.histogram_us.empty()) {
    // cyclictest -h's format: "<us> <count>" from 0 to the last bin (everything above goes there).
    std::ofstream h(a.histogram_us);
    const auto bins = s.wakeup.per_microsecond(10'000);
    for (std::size_t us = 0; us < bins.size(); ++us) h << us << ' ' << bins[us] << '\n';
    if (!h) {
      std::cerr << "archangel bench-loop: cannot write " << a.histogram_us << "\n";
      return kExitInput;
    }
  }
  if (a.json) {
    std::cout << out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  } else {
    std::cout << text;
  }
  return kExitOk;
}

}  // namespace

void add_bench_loop(CLI::App& app, Runner& run) {
  auto a = std::make_shared<BenchArgs>();
  auto* cmd = app.add_subcommand("bench-loop", "measure the control loop's wake-up latency and run time at a period");
  cmd->add_option("--period-us", a->period_us, "control period in microseconds")
      ->capture_default_str()
      ->check(CLI::Range(100, 1'000'000));
  cmd->add_option("--seconds", a->seconds, "how long to run the loop (with --baseline: as long again idle)")
      ->capture_default_str()
      ->check(positive_seconds());
  cmd->add_option("--challenge", a->challenge, "whose behaviours and frames to run")->capture_default_str();
  cmd->add_option("--behaviours", a->behaviours,
                  "behaviour files or directories to run instead of the challenge's (on frames they make it produce)");
  cmd->add_option("--config-dir", a->config_dir, "where config/challenges lives (default: found from the binary)")
      ->check(existing_directory());
  cmd->add_option("--priority", a->priority, "SCHED_FIFO priority of the control thread")
      ->capture_default_str()
      ->check(CLI::Range(1, 99));
  cmd->add_option("--cpu", a->cpu, "pin the control thread to this CPU (-1: none)")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](std::string& s) -> std::string {
            // A measurement pinned nowhere is not the one asked for: refused, not warned about.
            const long cpus = ::sysconf(_SC_NPROCESSORS_CONF);
            int v = 0;
            const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
            if (ec == std::errc{} && end == s.data() + s.size() && v >= -1 && v < cpus) return {};
            return "'" + s + "' is not -1 or a CPU of this machine (0 to " + std::to_string(cpus - 1) + ")";
          },
          "CPU"));
  cmd->add_flag("--baseline", a->baseline,
                "alternate with empty cycles that only sleep (what cyclictest measures) and compare the p99s");
  cmd->add_flag("--histogram", a->histogram, "print the latency histograms");
  cmd->add_option("--histogram-us", a->histogram_us,
                  "write the wake-up histogram per microsecond to FILE, as cyclictest -h 10000 lays it out");
  cmd->add_flag("--json", a->json, "print the results as JSON");
  cmd->callback([a, &run] { run = [a] { return run_bench(*a); }; });
}

}  // namespace archangel::cli
