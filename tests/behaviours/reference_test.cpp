// The engine against the plain reading of docs/behaviour-language.md (tests/support/
// reference_engine.hpp: no memo, no compiled programs): every decision of every robot of every
// shipped challenge, on frames recorded from the simulator; every behaviour of the library as the
// root, on random scenes; and a set made to reach what the library does not (a parent whose
// applicability is its children's, closestTarget through it, mark_complete followed in the same
// cycle by tests of the moved target, one behaviour in two lists, ties (the later-listed wins),
// more candidates and drawing than the report holds, maximum state times).
#include <gtest/gtest.h>

#include <limits>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/parse.hpp>

#include "random_scene.hpp"
#include "reference_engine.hpp"
#include "support/recorded.hpp"
#include "tables.hpp"
#include "test_paths.hpp"

namespace archangel::test {
namespace {

// What a comparison went through, so a test can ask that it was not trivial.
struct Coverage {
  std::size_t transitions = 0;
  std::size_t marked = 0;
  std::size_t truncated = 0;
  std::set<std::uint32_t> behaviours_run;
  std::set<std::uint32_t> states_run;
};

// Where a comparison moves the engine's memo stamp counter: at a cycle, to that many stamps before
// its wrap (0: the next stamp wraps).
struct StampWrap {
  std::size_t at_cycle = 0;
  std::uint32_t stamps_left = 0;
};

// Runs the engine and the reference side by side; the first cycle whose decisions differ fails.
template <typename NextFrame>
void compare(const behaviours::Table& table, const behaviours::RobotContext& ctx, std::size_t cycles,
             NextFrame&& next_frame, Coverage& cov, const std::string& what,
             std::optional<StampWrap> wrap = std::nullopt) {
  behaviours::EngineState state(table);
  bool wrapped = false;
  ReferenceEngine reference(table);
  behaviours::Decision engine;
  behaviours::Decision expected;
  shm::WorldFrame f;
  std::int64_t now = 0;
  for (std::size_t i = 0; i < cycles; ++i) {
    next_frame(i, f, now);
    if (wrap && i == wrap->at_cycle) state.set_stamp_for_testing(std::numeric_limits<std::uint32_t>::max() - wrap->stamps_left);
    const std::uint32_t stamp_before = state.stamp();
    behaviours::step(table, ctx, f, now, state, engine);
    wrapped = wrapped || state.stamp() < stamp_before;
    reference.step(ctx, f, now, expected);
    const std::string diff = decision_difference(engine, expected);
    ASSERT_EQ(diff, "") << what << ", cycle " << i;
    cov.transitions += engine.transitions;
    cov.marked += engine.marked_count;
    cov.truncated += engine.truncated;
    for (std::size_t k = 0; k < engine.path_length; ++k) {
      cov.behaviours_run.insert(engine.path[k]);
      if (engine.state[k] != behaviours::kNoIndex) cov.states_run.insert(engine.state[k]);
    }
  }
  if (wrap) {
    EXPECT_TRUE(wrapped) << what << ": the stamp did not wrap";
  }
}

behaviours::RobotContext field_context() {
  const config::SystemConfig cfg;
  behaviours::RobotContext ctx;
  behaviours::set_field(cfg.field, ctx);
  behaviours::set_kind(config::RobotKindConfig{}, ctx);
  behaviours::set_reach(cfg.field, 90, ctx);
  return ctx;
}

// Random scenes, a cycle every `period_ns` (long enough for minimum times to pass now and then).
auto scenes(std::uint64_t seed, std::int64_t period_ns) {
  return [scene = RandomScene(seed), period_ns](std::size_t i, shm::WorldFrame& f, std::int64_t& now) mutable {
    scene.fill(f);
    now = static_cast<std::int64_t>(i) * period_ns;
  };
}

// Every robot of a recorded challenge, the engine against the reference on the recording's frames
// at their times (with `wrap`, the engine's memo stamp moved as it says).
void every_robot(const bench::Recorded& rec, Coverage& cov, const std::string& what,
                 std::optional<StampWrap> wrap = std::nullopt) {
  const auto replay = [&rec](std::size_t i, shm::WorldFrame& f, std::int64_t& now) {
    f = rec.frames[i];
    now = rec.times[i];
  };
  for (const auto& robot : rec.cfg.robots) {
    behaviours::RobotContext ctx;
    std::string why;
    ASSERT_TRUE(behaviours::make_context(rec.table, rec.cfg, robot, ctx, why)) << why;
    compare(rec.table, ctx, rec.frames.size(), replay, cov, what + ", robot " + robot.name, wrap);
  }
}

class EveryChallenge : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryChallenge, EveryRobotDecidesAsTheDocumentSaysOnRecordedFrames) {
  const auto rec = bench::record(source_dir(), GetParam(), 90, 2);
  ASSERT_GT(rec.frames.size(), 1000u);
  Coverage cov;
  every_robot(rec, cov, GetParam());
  // The frames took each robot through its behaviours or states, not only the first.
  EXPECT_GE(cov.behaviours_run.size() + cov.states_run.size(), 3u);
  EXPECT_GE(cov.transitions, 5u);
}

// A control PC that runs for weeks: the memo stamps (a cycle's, a mark_complete's) wrap after
// 2^32, and no memo may be taken for the new round's: not one of the old round, not one never
// written (its key is 0, which a stamp of 0 would match). The same frames against the reference
// (which has no memo), the stamp moved to wrap at the first cycle, and to 20 stamps before the
// wrap after 500 cycles. With the engine's reset at the wrap taken out, these still pass (what the
// shipped sets remember is written again every cycle) and the corners' test below fails at its
// first cycle (a memo never written has the key 0, which stamp 0 matches).
TEST_P(EveryChallenge, AMemoStampThatWrapsChangesNoDecision) {
  const auto rec = bench::record(source_dir(), GetParam(), 30, 3);
  ASSERT_GT(rec.frames.size(), 600u);
  Coverage cov;
  for (const StampWrap wrap : {StampWrap{0, 0}, StampWrap{500, 20}}) {
    every_robot(rec, cov, GetParam() + ", wrap at cycle " + std::to_string(wrap.at_cycle), wrap);
  }
}

INSTANTIATE_TEST_SUITE_P(Shipped, EveryChallenge,
                         ::testing::Values("racetrack", "treasure_hunt", "treasure_hunt_tank", "obstacle_run",
                                           "goal_scoring", "goal_scoring_keeper", "goal_scoring_ssl", "passing"));

TEST(ReferenceEngine, EveryLibraryBehaviourAsRootAndNoRootOnRandomScenes) {
  config::Diagnostics d;
  const std::vector<std::string> paths{library_dir()};
  const auto table = behaviours::compile(behaviours::load_behaviour_set(paths, d), d);
  ASSERT_TRUE(table);
  behaviours::RobotContext ctx = field_context();
  Coverage cov;
  std::vector<std::uint32_t> roots{behaviours::kNoIndex};
  for (std::uint32_t b = 0; b < table->behaviours.size(); ++b) roots.push_back(b);
  for (const auto root : roots) {
    ctx.root = root;
    for (const std::int64_t period : {16'666'667, 150'000'000}) {
      compare(*table, ctx, 400, scenes(root * 7 + 1, period), cov,
              "root " + std::string(table->behaviour_name(root)) + ", period " + std::to_string(period));
    }
  }
  EXPECT_EQ(cov.behaviours_run.size(), table->behaviours.size());
  EXPECT_GE(cov.states_run.size(), table->states.size() / 2);
}

// Constructs the library does not use, or not together.
const std::vector<std::string> kCorners = {
    R"(<behaviour name="top">
  <init><target_list ofType="obstacle" src="World::videoObjects" sortBy="distanceDescending"/></init>
  <behaviour_list>
    <behaviour_ref name="visit"/>
    <behaviour_ref name="shared"/>
    <behaviour_ref name="twin1"/>
    <behaviour_ref name="twin2"/>
    <behaviour_ref name="either"/>
  </behaviour_list>
  <applicability/>
  <execute useBehaviourList="true"/>
</behaviour>)",
    R"(<behaviour name="either" minExecMicroSecs="100000">
  <draw_env><pen colour="red"/><line x1="0" y1="0" x2="10" y2="10"/><rect x="1" y="2" width="3" height="4"/></draw_env>
  <behaviour_list>
    <behaviour_ref name="visit"/>
    <behaviour_ref name="shared"/>
  </behaviour_list>
  <reward value="0.7"/>
  <applicability/>
  <execute useBehaviourList="true"/>
</behaviour>)",
    R"(<behaviour name="visit">
  <reward value="0.7"/>
  <applicability value="0.1">
    <condition>
      <robot within="900"><reference_position reference="closestTarget"/><add value="0.4"/></robot>
    </condition>
    <condition>
      <ball fartherThan="300"><relative_ref_focus_position reference="closestTarget" offsetPos="midway" focusPoint="World::self"/><add value="0.2"/></ball>
    </condition>
  </applicability>
  <execute initialState="go">
    <state name="go" maxExecMicroSecs="400000">
      <draw_env><pen colour="green"/><rect x="5" y="5" width="10" height="10"/></draw_env>
      <goto within="30"><relative_ref_focus_position reference="closestTarget" offsetPos="-120" focusPoint="World::self"/></goto>
      <next_state name="mark">
        <condition><robot within="250"><reference_position reference="closestTarget"/></robot></condition>
      </next_state>
      <trigger_set>
        <trigger_next_state targetName="spin">
          <condition><ball isFound="false"/></condition>
          <condition><robot><within_rect x="0" y="0" width="200" height="200"/></robot></condition>
        </trigger_next_state>
      </trigger_set>
    </state>
    <state name="mark">
      <mark_complete target="closestTarget"/>
      <goto><reference_position reference="closestTarget"/></goto>
      <next_state name="go">
        <condition><robot fartherThan="100"><reference_position reference="closestTarget"/></robot></condition>
        <condition><robot within="100000"><reference_position reference="closestTarget"/></robot></condition>
      </next_state>
    </state>
    <state name="spin" minExecMicroSecs="50000">
      <kick type="spinKickLeft"/>
      <turn direction="awayFrom"><reference_position reference="World::closestRobot"/></turn>
      <next_state name="go"><condition met="true"/></next_state>
    </state>
  </execute>
</behaviour>)",
    R"(<behaviour name="shared">
  <reward value="0.7"/>
  <applicability value="0.5">
    <condition>
      <shot_on_goal checkFacingGoal="false" probability="0.2"><subtract value="0.3"/></shot_on_goal>
      <ball><not_within_rect x="100" y="100" width="2000" height="1000"/></ball>
    </condition>
  </applicability>
  <execute>
    <goto><relative_abs_focus_position reference="World::closestObstacle" offsetPos="farInFront" focusPoint.x="1370" focusPoint.y="760"/></goto>
    <turn direction="towards"><reference_position reference="World::ball"/></turn>
  </execute>
</behaviour>)",
    R"(<behaviour name="twin1">
  <reward value="0.5"/>
  <applicability value="0.3">
    <condition><ball isFound="true"><within_rect x="0" y="0" width="1370" height="1520"/><add value="0.2"/></ball></condition>
  </applicability>
  <execute><kick type="forward"/></execute>
</behaviour>)",
    R"(<behaviour name="twin2">
  <reward value="0.5"/>
  <applicability value="0.3">
    <condition><ball><within_rect x="1370" y="0" width="1370" height="1520"/><add value="0.2"/></ball></condition>
  </applicability>
  <execute><goto><absolute_position x="300" y="300" orientation="90"/></goto></execute>
</behaviour>)",
    // A second root with its own list (of robots) over the same children, and an FSA that marks
    // every other cycle before it selects among children whose applicability it takes.
    R"(<behaviour name="top2">
  <init><target_list ofType="robot" src="World::videoObjects" sortBy="unsorted" updatable="true"/></init>
  <behaviour_list>
    <behaviour_ref name="visit"/>
    <behaviour_ref name="shared"/>
  </behaviour_list>
  <applicability/>
  <execute initialState="look" useBehaviourList="true">
    <state name="look">
      <next_state name="tick">
        <condition><robot within="100000"><reference_position reference="closestTarget"/></robot></condition>
      </next_state>
    </state>
    <state name="tick">
      <mark_complete target="closestTarget"/>
      <next_state name="look"><condition met="true"/></next_state>
    </state>
  </execute>
</behaviour>)",
};

TEST(ReferenceEngine, CornersOfTheLanguageOnRandomScenes) {
  const behaviours::Table table = table_of(kCorners);
  behaviours::RobotContext ctx = field_context();
  Coverage cov;
  // From "top", and with no root: "top" and "top2" compete, each evaluating the shared children
  // against its own list in the same cycle.
  for (const std::uint32_t root : {table.find_behaviour("top"), behaviours::kNoIndex}) {
    ctx.root = root;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      for (const std::int64_t period : {16'666'667, 60'000'000}) {
        compare(table, ctx, 300, scenes(seed, period), cov,
                "root " + std::string(table.behaviour_name(root)) + ", seed " + std::to_string(seed));
      }
    }
  }
  EXPECT_EQ(cov.behaviours_run.size(), table.behaviours.size());
  EXPECT_EQ(cov.states_run.size(), table.states.size());
  EXPECT_GT(cov.marked, 0u);
  EXPECT_GT(cov.transitions, 100u);
}

// The same across the memo stamp's wrap: the corners include the memos (one behaviour in two
// lists, applicability taken from the children) and mark_complete's extra stamps.
TEST(ReferenceEngine, CornersOfTheLanguageAcrossTheMemoStampsWrap) {
  const behaviours::Table table = table_of(kCorners);
  behaviours::RobotContext ctx = field_context();
  Coverage cov;
  for (const std::uint32_t root : {table.find_behaviour("top"), behaviours::kNoIndex}) {
    ctx.root = root;
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      for (const StampWrap wrap : {StampWrap{0, 0}, StampWrap{100, 20}}) {
        compare(table, ctx, 300, scenes(seed, 16'666'667), cov,
                "root " + std::string(table.behaviour_name(root)) + ", seed " + std::to_string(seed) +
                    ", wrap at cycle " + std::to_string(wrap.at_cycle),
                wrap);
      }
    }
  }
  EXPECT_GT(cov.marked, 0u);
}

// More candidates than the report holds, and more drawing.
TEST(ReferenceEngine, ATruncatedReportIsTruncatedAlike) {
  std::vector<std::string> files{"<behaviour name=\"root\"><behaviour_list>"};
  for (int i = 0; i < 40; ++i) files[0] += "<behaviour_ref name=\"c" + std::to_string(i) + "\"/>";
  files[0] += "</behaviour_list><applicability/><execute useBehaviourList=\"true\"/></behaviour>";
  for (int i = 0; i < 40; ++i) {
    std::string xml = "<behaviour name=\"c" + std::to_string(i) + "\"><draw_env><pen colour=\"blue\"/>";
    for (int k = 0; k < 70; ++k) xml += "<line x1=\"" + std::to_string(k) + "\" y1=\"0\" x2=\"1\" y2=\"1\"/>";
    xml += "</draw_env><reward value=\"0.5\"/><applicability value=\"0.5\"><condition><ball><within_rect x=\"" +
           std::to_string(i * 60) + "\" y=\"0\" width=\"900\" height=\"1520\"/><add value=\"0.3\"/></ball>"
           "</condition></applicability><execute><kick type=\"forward\"/></execute></behaviour>";
    files.push_back(xml);
  }
  const behaviours::Table table = table_of(files);
  behaviours::RobotContext ctx = field_context();
  ctx.root = table.find_behaviour("root");
  Coverage cov;
  compare(table, ctx, 200, scenes(5, 16'666'667), cov, "truncated");
  EXPECT_GT(cov.truncated, 100u);
}

}  // namespace
}  // namespace archangel::test
