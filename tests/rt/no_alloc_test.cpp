// The control cycle allocates nothing: engine step, motion (potential fields and the path
// planner), command generation and command sequencing, counted over 10 000 cycles of every
// challenge in the lockstep simulator (STYLE 12). The perceptual filter (Eigen, fixed-size) is
// counted too.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <memory>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/parse.hpp>
#include <archangel/config/system.hpp>
#include <archangel/drivers/command_generators.hpp>
#include <archangel/drivers/perception.hpp>
#include <archangel/drivers/sim/simulator.hpp>
#include <archangel/rt/clock.hpp>
#include <archangel/rt/controller.hpp>
#include <archangel/rt/runtime.hpp>
#include <archangel/rt/sequencer.hpp>

#include "alloc_counter.hpp"
#include "test_paths.hpp"

namespace archangel::rt {
namespace {

using test::AllocationCounter;
using test::CountAllocations;

class NoAllocation : public ::testing::TestWithParam<std::string> {};

TEST_P(NoAllocation, TenThousandControlCyclesAllocateNothing) {
  config::Diagnostics diags;
  auto cfg = config::load_config(test::source_dir() + "/config/challenges/" + GetParam() + ".xml", diags);
  ASSERT_TRUE(cfg);
  auto table = behaviours::compile(behaviours::load_behaviour_set(cfg->behaviour_paths, diags), diags);
  ASSERT_TRUE(table);
  drivers::sim::Simulator sim(*cfg);
  drivers::PerceptualFilter filter(cfg->perception);
  Controller controller(*table, static_cast<std::int64_t>(cfg->control.vision_timeout_us) * 1000, 10'000'000);
  std::vector<std::unique_ptr<CommandGenerator>> generators;
  std::vector<CommandSequencer> sequencers;
  ASSERT_NO_THROW(drivers::add_robots(*cfg, *table, controller, generators));
  for (const auto& rc : cfg->robots) {
    sequencers.emplace_back(SequencerConfig{rc.link.sequencing, 500'000'000, 1'000'000'000});
  }
  drivers::RawDetection detection;
  shm::WorldFrame frame;
  std::uint64_t cycles = 0;
  std::uint64_t control_allocations = 0;
  std::uint64_t perception_allocations = 0;
  AllocationCounter::reset();
  const std::int64_t period = static_cast<std::int64_t>(cfg->control.period_us) * 1000;
  std::int64_t next_cycle = 0;
  bool have = false;
  while (cycles < 10'000) {
    const std::int64_t now = sim.now_ns();
    {
      CountAllocations armed;
      while (sim.poll_vision(detection)) {
        filter.add(detection);
        have = true;
      }
      frame = filter.frame(now);
    }
    perception_allocations = AllocationCounter::count();
    if (now >= next_cycle) {
      next_cycle += period;
      CountAllocations armed;
      controller.cycle(have ? &frame : nullptr, now);
      for (std::size_t i = 0; i < controller.robot_count(); ++i) {
        sequencers[i].push(controller.robot(i).command, now);
        shm::Command out;
        if (sequencers[i].next(now, out)) sim.command(i, out);
      }
      ++cycles;
    }
    control_allocations = AllocationCounter::count() - perception_allocations;
    sim.step();
  }
  EXPECT_EQ(AllocationCounter::count(), 0u) << GetParam() << ": " << control_allocations << " in the control cycle, "
                                             << perception_allocations << " in perception";
  EXPECT_EQ(controller.cycles(), 10'000u);
  EXPECT_LT(controller.stale_cycles(), 10u);  // the engine really ran
}

INSTANTIATE_TEST_SUITE_P(EveryChallenge, NoAllocation,
                         ::testing::Values("racetrack", "treasure_hunt", "treasure_hunt_tank", "obstacle_run",
                                           "goal_scoring", "goal_scoring_keeper", "goal_scoring_ssl", "passing"));

// The real threads: the control thread (engine, motion, generators, queue pushes, cycle reports)
// and the sender threads (queue drains, sequencers, transport writes, the final stops) allocate
// nothing once their loops run, counted over several thousand cycles at 1 kHz, with the reports
// carrying their frames as for a recording, and across two behaviour reloads swapped in at cycle
// boundaries. The frames are the passing challenge's own, recorded in lockstep first and replayed
// as fresh vision.
class ReplayVision final : public VisionSource {
 public:
  explicit ReplayVision(std::vector<shm::WorldFrame> frames) : frames_(std::move(frames)) {}
  bool latest(shm::WorldFrame& out) noexcept override {
    out = frames_[i_];
    out.capture_time_ns = monotonic_ns() - 10'000'000;
    if (++i_ == frames_.size()) i_ = 0;
    return true;
  }

 private:
  std::vector<shm::WorldFrame> frames_;
  std::size_t i_ = 0;
};

class CountingTransport final : public Transport {
 public:
  WriteStatus write(const shm::Command& c) noexcept override {
    writes.fetch_add(1, std::memory_order_relaxed);
    if (c.kind == shm::CommandKind::stop) stops.fetch_add(1, std::memory_order_relaxed);
    return WriteStatus::ok;
  }
  [[nodiscard]] const char* describe() const noexcept override { return "counting"; }
  std::atomic<std::uint64_t> writes{0};
  std::atomic<std::uint64_t> stops{0};
};

TEST(NoAllocationInRealThreads, ControlAndSenderThreadsAllocateNothingOverThousandsOfCycles) {
  config::Diagnostics diags;
  auto cfg = config::load_config(test::source_dir() + "/config/challenges/passing.xml", diags);
  ASSERT_TRUE(cfg);
  auto table = behaviours::compile(behaviours::load_behaviour_set(cfg->behaviour_paths, diags), diags);
  ASSERT_TRUE(table);
  // Record the challenge's frames (lockstep), then replay them.
  std::vector<shm::WorldFrame> frames;
  {
    drivers::sim::Simulator sim(*cfg);
    drivers::PerceptualFilter filter(cfg->perception);
    drivers::RawDetection detection;
    while (frames.size() < 2000) {
      while (sim.poll_vision(detection)) filter.add(detection);
      if (sim.now_ns() % 10'000'000 == 0) frames.push_back(filter.frame(sim.now_ns()));
      sim.step();
    }
  }
  ReplayVision vision(frames);
  Controller controller(*table, 200'000'000, 10'000'000);
  std::vector<std::unique_ptr<CommandGenerator>> generators;
  std::vector<std::unique_ptr<CountingTransport>> transports;
  std::vector<RobotLink> links;
  ASSERT_NO_THROW(drivers::add_robots(*cfg, *table, controller, generators));
  for (std::size_t i = 0; i < cfg->robots.size(); ++i) {
    transports.push_back(std::make_unique<CountingTransport>());
    links.push_back({transports.back().get(), SequencerConfig{2, 500'000'000, 1'000'000'000}, "tower", 3'000'000});
  }
  ASSERT_GE(links.size(), 2u);  // the passing drill: two robots on one sender
  RuntimeConfig rc;
  rc.control = {1'000'000, 0, Overrun::skip, 0};
  rc.fifo_allowed = false;
  rc.attach_frames = true;  // as `archangel run --record` runs it
  rc.on_rt_thread_start = [] { AllocationCounter::arm(); };
  rc.on_rt_thread_stop = [] { AllocationCounter::disarm(); };
  AllocationCounter::reset();
  Runtime rt(controller, vision, links, rc);
  (void)rt.start();
  auto report = std::make_unique<CycleReport>();
  auto frame = std::make_unique<shm::WorldFrame>();
  std::uint64_t reports = 0;
  std::uint64_t carried = 0;
  // Two reloads on the way (as SIGHUP makes the daemon do): built here, swapped in by the control
  // thread at a cycle boundary, the replaced set taken back and freed here.
  std::uint32_t offered = 0;
  std::uint32_t taken_back = 0;
  std::uint8_t last_generation = 0;
  std::uint64_t generation_changes = 0;
  while (rt.control_stats().cycles.load() < 4000) {
    while (rt.pop_report(*report, frame.get())) {  // this (non-RT) thread is not counted
      ++reports;
      if (report->header.frame_attached != 0) ++carried;
      if (report->header.behaviours_generation != last_generation) ++generation_changes;
      last_generation = report->header.behaviours_generation;
    }
    if (auto old = controller.retired()) ++taken_back;
    const std::uint64_t cycles = rt.control_stats().cycles.load();
    if (offered < 2 && cycles >= 1500 + 1000 * offered && taken_back == offered) {
      auto swap = drivers::behaviour_swap(*cfg, std::make_unique<behaviours::Table>(*table));
      ASSERT_TRUE(controller.offer(swap));
      ++offered;
    }
    sleep_until(monotonic_ns() + 2'000'000);
  }
  rt.stop_and_join();
  if (auto old = controller.retired()) ++taken_back;
  EXPECT_EQ(offered, 2u);
  EXPECT_EQ(taken_back, 2u);
  EXPECT_EQ(controller.generation(), 2u);
  EXPECT_EQ(generation_changes, 2u) << "the reports say which behaviours decided them";
  EXPECT_EQ(carried, reports) << "every cycle's frame is a new one (its capture time), so every report carries it";
  EXPECT_EQ(AllocationCounter::count(), 0u);
  EXPECT_GE(rt.control_stats().cycles.load(), 4000u);
  EXPECT_LT(controller.stale_cycles(), 10u);  // the engine really ran
  EXPECT_GT(reports, 1000u);
  for (const auto& t : transports) {
    EXPECT_GT(t->writes.load(), 1000u);  // every 3 ms for 4 s
    EXPECT_GE(t->stops.load(), 1u);      // the final stop (counted too)
  }
}

// The zero above means something only if the counter sees allocations: new, containers, malloc.
void* volatile sink = nullptr;

TEST(AllocationCounter, CountsWhatItShould) {
  AllocationCounter::reset();
  {
    CountAllocations armed;
    auto p = std::make_unique<int>(3);
    sink = p.get();
    std::vector<int> v(10);
    sink = v.data();
    void* m = std::malloc(16);
    sink = m;
    std::free(sink);
  }
  EXPECT_EQ(AllocationCounter::count(), 3u);
  auto q = std::make_unique<int>(4);  // not armed
  sink = q.get();
  EXPECT_EQ(AllocationCounter::count(), 3u);
}

}  // namespace
}  // namespace archangel::rt
