// The control cycle allocates nothing: engine step, motion (potential fields and the path
// planner), command generation and command sequencing, counted over 10 000 cycles of every
// challenge in the lockstep simulator (STYLE 12). The perceptual filter (Eigen, fixed-size) is
// counted too.
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/parse.hpp>
#include <archangel/config/system.hpp>
#include <archangel/drivers/command_generators.hpp>
#include <archangel/drivers/perception.hpp>
#include <archangel/drivers/sim/simulator.hpp>
#include <archangel/rt/controller.hpp>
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
  for (const auto& rc : cfg->robots) {
    behaviours::RobotContext ctx;
    std::string why;
    ASSERT_TRUE(behaviours::make_context(*table, *cfg, rc, ctx, why)) << why;
    const auto* kind = cfg->kind(rc.kind);
    generators.push_back(drivers::make_command_generator(*kind));
    controller.add_robot(rc.name, ctx, behaviours::motion_params(*kind, cfg->field), *generators.back());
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
                                           "goal_scoring", "goal_scoring_keeper", "passing"));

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
