// The benchmark's hand-written goal-scoring baseline decides exactly as the engine does, so the
// engine-versus-C++ comparison in bench/bm_engine.cpp measures the same work: on frames recorded
// from the simulator, every cycle's decision (intent and cycle report) is the engine's.
#include <gtest/gtest.h>

#include <cstring>
#include <sstream>

#include "handwritten_goal_scoring.hpp"
#include "support/recorded.hpp"
#include "test_paths.hpp"

namespace archangel::bench {
namespace {

// What differs between two decisions, or "" (the engine's own counters of evaluated tests and
// positions are not part of the comparison; arrays compare up to their counts).
std::string difference(const behaviours::Decision& a, const behaviours::Decision& b) {
  std::ostringstream why;
  if (std::memcmp(&a.intent, &b.intent, sizeof a.intent) != 0) why << " intent";
  if (a.self_found != b.self_found) why << " self_found";
  if (a.path_length != b.path_length) why << " path_length";
  if (a.candidate_count != b.candidate_count) why << " candidate_count";
  if (a.draw_count != b.draw_count) why << " draw_count";
  if (a.marked_count != b.marked_count) why << " marked_count";
  if (a.transitions != b.transitions) why << " transitions " << int{a.transitions} << "/" << int{b.transitions};
  if (a.truncated != b.truncated) why << " truncated";
  for (std::size_t i = 0; i < a.path_length && i < b.path_length; ++i) {
    if (a.path[i] != b.path[i]) why << " path[" << i << "]";
    if (a.state[i] != b.state[i]) why << " state[" << i << "]";
  }
  for (std::size_t i = 0; i < a.candidate_count && i < b.candidate_count; ++i) {
    if (std::memcmp(&a.candidates[i], &b.candidates[i], sizeof a.candidates[i]) != 0) why << " candidate[" << i << "]";
  }
  for (std::size_t i = 0; i < a.draw_count && i < b.draw_count; ++i) {
    if (std::memcmp(&a.draw[i], &b.draw[i], sizeof a.draw[i]) != 0) why << " draw[" << i << "]";
  }
  for (std::size_t i = 0; i < a.marked_count && i < b.marked_count; ++i) {
    if (a.marked[i] != b.marked[i]) why << " marked[" << i << "]";
  }
  return why.str();
}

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
      const std::string diff = difference(engine, hand);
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
