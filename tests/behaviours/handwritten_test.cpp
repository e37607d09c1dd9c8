// The benchmark's hand-written goal-scoring baseline decides exactly as the engine does, so the
// engine-versus-C++ comparison in bench/bm_engine.cpp measures the same work: on frames recorded
// from the simulator, every cycle's decision (intent and cycle report) is the engine's.
#include <gtest/gtest.h>

#include "handwritten_goal_scoring.hpp"
#include "reference_engine.hpp"
#include "support/recorded.hpp"
#include "test_paths.hpp"

namespace archangel::bench {
namespace {

TEST(HandWrittenBaseline, MakesTheEngineDecisionsOnRecordedFrames) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const auto rec = record(test::source_dir(), "goal_scoring", 120, seed);
    ASSERT_GT(rec.frames.size(), 10'000u);
    behaviours::RobotContext ctx;
    std::string why;
    ASSERT_TRUE(behaviours::make_context(rec.table, rec.cfg, rec.cfg.robots[0], ctx, why)) << why;
    behaviours::EngineState state(rec.table);
    behaviours::Decision engine;
    behaviours::Decision hand;
    HandWrittenGoalScoring baseline(rec.table, ctx);
    std::size_t kicks = 0;
    std::size_t transitions = 0;
    std::size_t drawn = 0;
    for (std::size_t i = 0; i < rec.frames.size(); ++i) {
      behaviours::step(rec.table, ctx, rec.frames[i], rec.times[i], state, engine);
      baseline.step(rec.frames[i], rec.times[i], hand);
      const std::string diff = test::decision_difference(engine, hand);
      ASSERT_EQ(diff, "") << "seed " << seed << ", cycle " << i;
      kicks += engine.intent.kick != behaviours::KickType::none ? 1 : 0;
      transitions += engine.transitions;
      drawn += engine.draw_count;
    }
    // The frames exercise every behaviour and state change, not just the approach.
    EXPECT_GT(kicks, 100u);
    EXPECT_GT(transitions, 100u);
    EXPECT_GT(drawn, 100u);
  }
}

}  // namespace
}  // namespace archangel::bench
