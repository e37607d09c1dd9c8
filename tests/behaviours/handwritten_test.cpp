// The benchmark's hand-written goal-scoring baseline decides exactly as the engine does, so the
// engine-versus-C++ comparison in bench/bm_engine.cpp measures the same work: on frames recorded
// from the simulator, every cycle's decision (intent and cycle report) is the engine's.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>

#include "handwritten_goal_scoring.hpp"
#include "reference_engine.hpp"
#include "support/recorded.hpp"
#include "test_paths.hpp"

namespace archangel::bench {
namespace {

// Every cycle's decision of the engine and of the baseline on `rec`, both starting afresh where a
// game starts; and what the frames made them do.
struct Replayed {
  std::size_t kicks = 0;
  std::size_t transitions = 0;
  std::size_t drawn = 0;
};
Replayed replay_both(const Recorded& rec, const std::string& what) {
  Replayed r;
  behaviours::RobotContext ctx;
  std::string why;
  if (!behaviours::make_context(rec.table, rec.cfg, rec.cfg.robots[0], ctx, why)) {
    ADD_FAILURE() << what << ": " << why;
    return r;
  }
  behaviours::EngineState state(rec.table);
  behaviours::Decision engine;
  behaviours::Decision hand;
  auto baseline = std::make_unique<HandWrittenGoalScoring>(rec.table, ctx);
  for (std::size_t i = 0; i < rec.frames.size(); ++i) {
    if (rec.starts_game(i)) {
      state.reset();
      baseline = std::make_unique<HandWrittenGoalScoring>(rec.table, ctx);
    }
    behaviours::step(rec.table, ctx, rec.frames[i], rec.times[i], state, engine);
    baseline->step(rec.frames[i], rec.times[i], hand);
    const std::string diff = test::decision_difference(engine, hand);
    if (!diff.empty()) {
      ADD_FAILURE() << what << ", cycle " << i << ": " << diff;
      return r;
    }
    r.kicks += engine.intent.kick != behaviours::KickType::none ? 1 : 0;
    r.transitions += engine.transitions;
    r.drawn += engine.draw_count;
  }
  return r;
}

TEST(HandWrittenBaseline, MakesTheEngineDecisionsOnRecordedFrames) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const auto rec = record(test::source_dir(), "goal_scoring", 120, seed);
    ASSERT_GT(rec.frames.size(), 10'000u);
    const Replayed r = replay_both(rec, "seed " + std::to_string(seed));
    // The frames exercise every behaviour and state change, not just the approach.
    EXPECT_GT(r.kicks, 100u);
    EXPECT_GT(r.transitions, 100u);
    EXPECT_GT(r.drawn, 100u);
  }
}

// The benchmark's own frames (bench/bm_engine.cpp: 10 s from each of six games, later and later
// in each), replayed as it replays them.
TEST(HandWrittenBaseline, MakesTheEngineDecisionsOnTheBenchmarksFrames) {
  const auto rec = record_games(test::source_dir(), "goal_scoring", 6, 10);
  ASSERT_GT(rec.frames.size(), 5'900u);
  ASSERT_EQ(std::count(rec.game_starts.begin(), rec.game_starts.end(), 1), 6);
  for (std::size_t i = 1; i < rec.times.size(); ++i) ASSERT_GT(rec.times[i], rec.times[i - 1]) << i;
  const Replayed r = replay_both(rec, "the benchmark's frames");
  EXPECT_GT(r.kicks, 50u);
  EXPECT_GT(r.transitions, 50u);
}

}  // namespace
}  // namespace archangel::bench
