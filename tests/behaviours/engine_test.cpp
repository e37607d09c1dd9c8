// The engine: every construct of the language and every selection and FSA rule of DESIGN.md,
// each on a small behaviour set written for the rule.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <initializer_list>
#include <string>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/engine.hpp>
#include <archangel/behaviours/parse.hpp>

namespace archangel::behaviours {
namespace {

constexpr std::int64_t kMs = 1'000'000;

class Rig {
 public:
  explicit Rig(const std::string& xml, const std::string& root = {}) : table_(compile_or_die(xml)), state_(table_) {
    config::FieldConfig field;
    set_field(field, ctx_);
    config::RobotKindConfig kind;
    set_kind(kind, ctx_);
    ctx_.root = root.empty() ? kNoIndex : table_.find_behaviour(root);
    EXPECT_TRUE(root.empty() || ctx_.root != kNoIndex) << root;
    self(500, 500);
  }

  Decision& step(std::int64_t dt = 10 * kMs) {
    now_ += dt;
    archangel::behaviours::step(table_, ctx_, frame_, now_, state_, d_);
    return d_;
  }
  void self(float x, float y, float theta = 0) {
    frame_.blue[0] = {};
    frame_.blue[0].found = 1;
    frame_.blue[0].x = x;
    frame_.blue[0].y = y;
    frame_.blue[0].theta = theta;
  }
  void lose_self() { frame_.blue[0].found = 0; }
  void ball(float x, float y) {
    frame_.ball.found = 1;
    frame_.ball.x = x;
    frame_.ball.y = y;
  }
  void no_ball() { frame_.ball.found = 0; }
  void obstacle(std::size_t i, float x, float y, bool found = true) {
    frame_.obstacles[i].found = found ? 1 : 0;
    frame_.obstacles[i].id = static_cast<std::uint32_t>(100 + i);
    frame_.obstacles[i].x = x;
    frame_.obstacles[i].y = y;
  }
  void robot(shm::Team team, std::size_t id, float x, float y) {
    auto& r = frame_.team(team)[id];
    r.found = 1;
    r.x = x;
    r.y = y;
  }

  [[nodiscard]] std::string leaf() const {
    return d_.path_length == 0 ? std::string("-") : std::string(table_.behaviour_name(d_.path[d_.path_length - 1]));
  }
  [[nodiscard]] std::string state() const {
    if (d_.path_length == 0) return "-";
    const auto s = d_.state[d_.path_length - 1];
    return s == kNoIndex ? std::string("-") : std::string(table_.state_name(s));
  }
  [[nodiscard]] std::string state_of(const std::string& behaviour) const {
    return std::string(table_.state_name(state_.current_state(table_.find_behaviour(behaviour))));
  }
  [[nodiscard]] const Intent& intent() const { return d_.intent; }
  [[nodiscard]] const Table& table() const { return table_; }
  [[nodiscard]] const EngineState& engine() const { return state_; }
  RobotContext& ctx() { return ctx_; }

  static Table compile_or_die(const std::string& xml) {
    config::Diagnostics diags;
    const std::vector<SourceText> src{{"t.xml", xml}};
    auto t = compile(parse_behaviour_set(src, diags), diags);
    std::string text;
    for (const auto& x : diags.sorted()) text += config::format_gcc(x) + "\n";
    if (!t) throw std::runtime_error("test set does not compile:\n" + text);
    return *t;
  }

 private:
  Table table_;
  RobotContext ctx_;
  EngineState state_;
  Decision d_;
  shm::WorldFrame frame_;
  std::int64_t now_ = 0;
};

// Replaces each "%s" of a template in turn.
std::string fill(std::string t, std::initializer_list<std::string> values) {
  for (const auto& v : values) t.replace(t.find("%s"), 2, v);
  return t;
}

std::string go_to(const std::string& position) {
  return "<behaviour name=\"g\"><applicability value=\"1\"/><execute><goto>" + position + "</goto></execute></behaviour>";
}

// ---- positions and references ----

TEST(EngineReferences, EveryNamedPlaceResolves) {
  struct Case {
    const char* reference;
    float x;
    float y;
  };
  const Case cases[] = {
      {"World::centerField", 1370, 760},      {"World::ourKickersKickoffPosition", 1120, 760},
      {"World::ourGoalkeepersKickoffPosition", 150, 760},
      {"World::ourGoalPost1", 0, 435},        {"World::ourGoalPost2", 0, 1085},
      {"World::theirGoalPost1", 2740, 435},   {"World::theirGoalPost2", 2740, 1085},
      {"World::ourGoalCenter", 0, 760},       {"World::theirGoalCenter", 2740, 760},
      {"World::self", 500, 500},              {"World::ball", 900, 300},
      {"World::closestObstacle", 700, 700},   {"World::closestRobot", 600, 450},
  };
  for (const auto& c : cases) {
    Rig rig(go_to(std::string("<reference_position reference=\"") + c.reference + "\"/>"));
    rig.ball(900, 300);
    rig.obstacle(0, 2000, 2000);
    rig.obstacle(1, 700, 700);
    rig.robot(shm::Team::yellow, 3, 600, 450);
    rig.robot(shm::Team::blue, 5, 1500, 1500);
    rig.step();
    EXPECT_EQ(rig.intent().motion, Intent::Motion::go_to) << c.reference;
    EXPECT_FLOAT_EQ(rig.intent().x, c.x) << c.reference;
    EXPECT_FLOAT_EQ(rig.intent().y, c.y) << c.reference;
  }
}

TEST(EngineReferences, MissingObjectsLeaveTheRobotHolding) {
  for (const char* r : {"World::ball", "World::closestObstacle", "World::closestRobot"}) {
    Rig rig(go_to(std::string("<reference_position reference=\"") + r + "\"/>"));
    rig.step();
    EXPECT_EQ(rig.intent().motion, Intent::Motion::hold) << r;
    EXPECT_EQ(rig.intent().unresolved, 1) << r;
  }
}

TEST(EnginePositions, RelativePositionsLieOnTheLineThroughFocusAndReference) {
  // Ball at (1000, 760), focus their goal centre (2740, 760): "behind" is towards x < 1000.
  const auto at = [](const std::string& offset, bool abs_focus) {
    const std::string pos =
        abs_focus ? "<relative_abs_focus_position offsetPos=\"" + offset +
                        "\" reference=\"World::ball\" focusPoint.x=\"2740\" focusPoint.y=\"760\"/>"
                  : "<relative_ref_focus_position offsetPos=\"" + offset +
                        "\" reference=\"World::ball\" focusPoint=\"World::theirGoalCenter\"/>";
    Rig rig(go_to(pos));
    rig.ball(1000, 760);
    rig.step();
    return rig.intent();
  };
  EXPECT_FLOAT_EQ(at("behind", false).x, 1000 - 160);
  EXPECT_FLOAT_EQ(at("closeBehind", true).x, 1000 - 140);
  EXPECT_FLOAT_EQ(at("farBehind", false).x, 1000 - 300);
  EXPECT_FLOAT_EQ(at("inFront", true).x, 1000 + 160);
  EXPECT_FLOAT_EQ(at("farInFront", false).x, 1000 + 300);
  EXPECT_FLOAT_EQ(at("midway", true).x, (1000 + 2740) / 2.0F);
  EXPECT_FLOAT_EQ(at("250", false).x, 1000 - 250);
  EXPECT_FLOAT_EQ(at("-50", true).x, 1000 + 50);
  EXPECT_FLOAT_EQ(at("behind", true).y, 760);
  // A diagonal: behind the ball at (1000, 500) as seen from (0, 1500) is further along (+1, -1).
  Rig rig(go_to("<relative_abs_focus_position offsetPos=\"100\" reference=\"World::ball\" focusPoint.x=\"0\" "
                "focusPoint.y=\"1500\"/>"));
  rig.ball(1000, 500);
  rig.step();
  EXPECT_NEAR(rig.intent().x, 1000 + 100 / std::sqrt(2.0F), 1e-3);
  EXPECT_NEAR(rig.intent().y, 500 - 100 / std::sqrt(2.0F), 1e-3);
  // Reference on the focus point: no line, no position.
  Rig same(go_to("<relative_abs_focus_position offsetPos=\"behind\" reference=\"World::ball\" focusPoint.x=\"10\" "
                 "focusPoint.y=\"20\"/>"));
  same.ball(10, 20);
  same.step();
  EXPECT_EQ(same.intent().unresolved, 1);
}

TEST(EnginePositions, UnreachablePointsTurnAboutTheReferenceKeepingTheirDistance) {
  // Behind a ball lying near the bottom wall, as seen from above: straight behind is outside the
  // field; the point turns to the nearest reachable direction at the same 300 mm.
  Rig rig(go_to("<relative_abs_focus_position offsetPos=\"farBehind\" reference=\"World::ball\" focusPoint.x=\"1000\" "
                "focusPoint.y=\"1200\"/>"));
  rig.ball(1000, 200);
  rig.step();
  const auto& i = rig.intent();
  EXPECT_NEAR(std::hypot(i.x - 1000, i.y - 200), 300, 1e-2);
  EXPECT_GE(i.y, rig.ctx().reach_y0);
  EXPECT_LE(i.y, rig.ctx().reach_y0 + 30);  // the first reachable 5-degree step
  // Nowhere reachable at that distance (a field barely larger than the robot): clamped.
  Rig tiny(go_to("<relative_abs_focus_position offsetPos=\"farBehind\" reference=\"World::ball\" focusPoint.x=\"0\" "
                 "focusPoint.y=\"0\"/>"));
  config::FieldConfig small;
  small.length = 300;
  small.width = 300;
  set_reach(small, 90, tiny.ctx());
  tiny.ball(150, 150);
  tiny.step();
  // The reachable area of a 300 mm field is (at most) a small square round its centre; no point at
  // 300 mm from (150, 150) lies in it, so the wanted point (362, 362) is clamped to its corner.
  const auto& c = tiny.ctx();
  ASSERT_LE(c.reach_x1 - c.reach_x0, 60.0F);
  EXPECT_FLOAT_EQ(tiny.intent().x, c.reach_x1);
  EXPECT_FLOAT_EQ(tiny.intent().y, c.reach_y1);
}

TEST(EnginePositions, OffsetsComeFromTheRobotKind) {
  Rig rig(go_to("<relative_ref_focus_position offsetPos=\"behind\" reference=\"World::ball\" "
                "focusPoint=\"World::theirGoalCenter\"/>"));
  rig.ctx().offsets[static_cast<std::size_t>(OffsetLevel::behind)] = 75;
  rig.ball(1000, 760);
  rig.step();
  EXPECT_FLOAT_EQ(rig.intent().x, 925);
}

TEST(EngineActions, GotoCarriesToleranceOrientationAndControl) {
  Rig rig(go_to("<control_command avoidBall=\"true\" maxSpeed=\"400\"/><absolute_position x=\"10\" y=\"20\" "
                "orientation=\"90\"/>"));
  rig.step();
  const auto& i = rig.intent();
  EXPECT_FLOAT_EQ(i.tolerance, 20);  // the kind's default
  EXPECT_EQ(i.has_heading, 1);
  EXPECT_NEAR(i.heading, kPi / 2, 1e-6);
  EXPECT_NE(i.control & flag::kAvoidBallSet, 0);
  EXPECT_NE(i.control & flag::kAvoidBall, 0);
  EXPECT_FLOAT_EQ(i.max_speed, 400);
  Rig within("<behaviour name=\"g\"><applicability value=\"1\"/><execute><goto within=\"45\"><reference_position "
             "reference=\"World::self\"/></goto><turn direction=\"awayFrom\"><reference_position "
             "reference=\"World::ball\"/></turn><kick type=\"spinKickLeft\"/></execute></behaviour>");
  within.ball(1, 2);
  within.step();
  EXPECT_FLOAT_EQ(within.intent().tolerance, 45);
  EXPECT_EQ(within.intent().has_heading, 0);  // a reference's heading is not a target heading
  EXPECT_EQ(within.intent().has_face, 1);
  EXPECT_EQ(within.intent().face_direction, TurnDirection::away_from);
  EXPECT_EQ(within.intent().kick, KickType::spin_left);
}

// ---- tests ----

const char* kTests = R"(<behaviours>
<behaviour name="root"><behaviour_list>
  <behaviour_ref name="near"/><behaviour_ref name="far"/><behaviour_ref name="inRect"/><behaviour_ref name="outRect"/>
  <behaviour_ref name="ballLost"/><behaviour_ref name="ballNear"/><behaviour_ref name="shotAny"/><behaviour_ref name="shotFacing"/>
</behaviour_list><applicability value="1"/><execute useBehaviourList="true"/></behaviour>
<behaviour name="near" minExecMicroSecs="1"><applicability><condition><robot within="100"><absolute_position x="0" y="0"/><add value="0.1"/></robot></condition></applicability><execute/></behaviour>
<behaviour name="far" minExecMicroSecs="1"><applicability><condition><robot fartherThan="100"><absolute_position x="0" y="0"/><add value="0.1"/></robot></condition></applicability><execute/></behaviour>
<behaviour name="inRect" minExecMicroSecs="1"><applicability><condition><robot><within_rect x="0" y="0" width="100" height="50"/><add value="0.1"/></robot></condition></applicability><execute/></behaviour>
<behaviour name="outRect" minExecMicroSecs="1"><applicability><condition><robot><not_within_rect x="0" y="0" width="100" height="50"/><add value="0.1"/></robot></condition></applicability><execute/></behaviour>
<behaviour name="ballLost" minExecMicroSecs="1"><applicability><condition><ball isFound="false"><add value="0.1"/></ball></condition></applicability><execute/></behaviour>
<behaviour name="ballNear" minExecMicroSecs="1"><applicability><condition><ball isFound="true" within="50"><reference_position reference="World::self"/><add value="0.1"/></ball></condition></applicability><execute/></behaviour>
<behaviour name="shotAny" minExecMicroSecs="1"><applicability><condition><shot_on_goal facingGoal="false" probability="high"><add value="0.1"/></shot_on_goal></condition></applicability><execute/></behaviour>
<behaviour name="shotFacing" minExecMicroSecs="1"><applicability><condition><shot_on_goal checkFacingGoal="true" probability="0.5"><add value="0.1"/></shot_on_goal></condition></applicability><execute/></behaviour>
</behaviours>)";

// Applicability of each child (candidates are reported in list order).
std::vector<float> apps(Rig& rig) {
  const auto& d = rig.step();
  std::vector<float> v;
  for (std::size_t i = 0; i < d.candidate_count; ++i) v.push_back(d.candidates[i].applicability);
  return v;
}

TEST(EngineTests, DistancesAndRectanglesIncludeTheirBorders) {
  Rig rig(kTests, "root");
  rig.self(60, 80);  // exactly 100 from the origin
  auto a = apps(rig);
  ASSERT_EQ(a.size(), 8u);
  EXPECT_GT(a[0], 0);   // within 100: d <= 100
  EXPECT_EQ(a[1], 0);   // fartherThan 100: d > 100 fails
  EXPECT_EQ(a[2], 0);   // (60, 80) outside the 100 x 50 rect
  EXPECT_GT(a[3], 0);
  rig.self(100, 50);    // on the rect's corner
  a = apps(rig);
  EXPECT_GT(a[2], 0);
  EXPECT_EQ(a[3], 0);
  EXPECT_EQ(a[0], 0);
  EXPECT_GT(a[1], 0);
}

TEST(EngineTests, BallTestsNeedTheBallAndRobotTestsNeedTheRobot) {
  Rig rig(kTests, "root");
  rig.no_ball();
  auto a = apps(rig);
  EXPECT_GT(a[4], 0);   // isFound="false"
  EXPECT_EQ(a[5], 0);   // a lost ball is nowhere
  rig.ball(510, 520);
  a = apps(rig);
  EXPECT_EQ(a[4], 0);
  EXPECT_GT(a[5], 0);
  rig.lose_self();
  a = apps(rig);
  EXPECT_EQ(a[0], 0);
  EXPECT_EQ(a[1], 0);
  EXPECT_EQ(a[2], 0);
  EXPECT_EQ(a[3], 0);   // even not_within_rect: an unseen robot is not known to be outside
  EXPECT_EQ(a[5], 0);   // the ball near an unseen robot
}

TEST(EngineTests, ShotOnGoalNeedsAlignmentAndOptionallyFacing) {
  Rig rig(kTests, "root");
  rig.self(1800, 760, kPi);  // behind the ball on the goal line, but facing away
  rig.ball(2000, 760);
  auto a = apps(rig);
  EXPECT_GT(a[6], 0);  // aligned
  EXPECT_EQ(a[7], 0);  // not facing the ball
  rig.self(1800, 760, 0.2F);  // turned 11.5 degrees: facing factor 1 - 0.2/0.52 = 0.62 >= 0.5
  a = apps(rig);
  EXPECT_GT(a[7], 0);
  rig.self(1800, 760, 0.3F);  // 1 - 0.3/0.52 = 0.42 < 0.5
  a = apps(rig);
  EXPECT_EQ(a[7], 0);
  rig.self(2000, 200, 0);  // the ray robot -> ball points away from their goal
  rig.ball(2100, 100);
  a = apps(rig);
  EXPECT_EQ(a[6], 0);
  rig.self(2200, 760);  // ball behind the robot
  rig.ball(2000, 760);
  a = apps(rig);
  EXPECT_EQ(a[6], 0);
}

TEST(EngineTests, ShotProbabilityFallsOffOutsideTheGoalMouth) {
  RobotContext ctx;
  set_field(config::FieldConfig{}, ctx);
  set_kind(config::RobotKindConfig{}, ctx);
  EXPECT_FLOAT_EQ(shot_probability(ctx, {1000, 760}, 0, {1200, 760}, true), 1.0F);
  // Aimed at the post + 200 mm: outside the mouth, the error grows, so does the penalty.
  const float near_post = shot_probability(ctx, {1000, 1085 - 40 + 30}, 0, {1200, 1085 - 40 + 30}, false);
  const float far_off = shot_probability(ctx, {1000, 1300}, 0, {1200, 1300}, false);
  EXPECT_GT(near_post, far_off);
  EXPECT_LT(near_post, 1.0F);
  EXPECT_GE(far_off, 0.0F);
}

// ---- applicability ----

TEST(EngineApplicability, BasePlusHoldingConditionsClampedAndMaxOfChildren) {
  Rig rig(R"(<behaviours>
<behaviour name="root"><behaviour_list><behaviour_ref name="sum"/><behaviour_ref name="clamped"/><behaviour_ref name="parent"/></behaviour_list>
  <applicability value="1"/><execute useBehaviourList="true"/></behaviour>
<behaviour name="sum" minExecMicroSecs="1"><applicability value="0.25">
  <condition><ball isFound="true"><add value="0.5"/></ball><robot><within_rect x="0" y="0" width="9999" height="9999"/><subtract value="0.125"/></robot></condition>
  <condition><ball isFound="false"><add value="0.5"/></ball></condition>
  <condition met="true"/>
</applicability><execute/></behaviour>
<behaviour name="clamped" minExecMicroSecs="1"><applicability value="0.9"><condition met="true"><ball isFound="true"><add value="0.5"/></ball></condition></applicability><execute/></behaviour>
<behaviour name="parent" minExecMicroSecs="1"><behaviour_list><behaviour_ref name="kidA"/><behaviour_ref name="kidB"/></behaviour_list><applicability/><execute useBehaviourList="true"/></behaviour>
<behaviour name="kidA" minExecMicroSecs="1"><applicability value="0.3"/><execute/></behaviour>
<behaviour name="kidB" minExecMicroSecs="1"><applicability value="0.7"/><execute/></behaviour>
</behaviours>)",
          "root");
  rig.ball(1, 1);
  auto a = apps(rig);
  EXPECT_FLOAT_EQ(a[0], 0.25F + 0.5F - 0.125F);  // only the first condition holds
  EXPECT_FLOAT_EQ(a[1], 1.0F);                   // 0.9 + 0.5 clamped (met="true" applies its deltas)
  EXPECT_FLOAT_EQ(a[2], 0.7F);                   // max of its children
  rig.no_ball();
  a = apps(rig);
  EXPECT_FLOAT_EQ(a[0], 0.75F);
  EXPECT_FLOAT_EQ(a[1], 1.0F);  // met="true" applies its deltas whatever its tests say
}

// ---- selection (task manager) ----

std::string two(float app_a, float app_b, const char* min_a = "0", const char* min_b = "0", float reward = 0.5F) {
  // Applicabilities follow the ball: on the left half "a" gets app_a + 0.3, on the right "b" gets app_b + 0.3.
  char buf[2048];
  std::snprintf(buf, sizeof buf, R"(<behaviours>
<behaviour name="root"><behaviour_list><behaviour_ref name="a"/><behaviour_ref name="b"/></behaviour_list><applicability value="1"/><execute useBehaviourList="true"/></behaviour>
<behaviour name="a" minExecMicroSecs="%s"><reward value="%g"/><applicability value="%g"><condition><ball><within_rect x="0" y="0" width="1370" height="1520"/><add value="0.3"/></ball></condition></applicability><execute/></behaviour>
<behaviour name="b" minExecMicroSecs="%s"><reward value="%g"/><applicability value="%g"><condition><ball><within_rect x="1370" y="0" width="1370" height="1520"/><add value="0.3"/></ball></condition></applicability><execute/></behaviour>
</behaviours>)",
                min_a, static_cast<double>(reward), static_cast<double>(app_a), min_b, static_cast<double>(reward),
                static_cast<double>(app_b));
  return buf;
}

TEST(EngineSelection, HighestActivationWinsAndTiesGoToTheLaterListed) {
  Rig rig(two(0.2F, 0.2F), "root");
  rig.ball(100, 100);  // a: 0.5, b: 0.2
  rig.step();
  EXPECT_EQ(rig.leaf(), "a");
  EXPECT_FLOAT_EQ(rig.step().candidates[0].activation, 0.5F + 0.25F);  // A * 0.5 + B * 0.5
  Rig tie(two(0.4F, 0.4F), "root");
  tie.no_ball();  // both 0.4
  tie.step();
  EXPECT_EQ(tie.leaf(), "b");
}

TEST(EngineSelection, HysteresisKeepsTheIncumbentUnlessBeatenByMore) {
  // b leads by exactly... a: 0.5 on the left; b: 0.24 + 0.3 = 0.54 on the right, a falls to 0.2.
  Rig rig(two(0.2F, 0.24F), "root");
  rig.ctx().hysteresis = 0.05F;
  rig.ball(100, 100);
  rig.step();
  ASSERT_EQ(rig.leaf(), "a");
  // Both reachable at once: put a's base at 0.2 and b at 0.24 with the ball nowhere: 0.2 vs 0.24.
  rig.no_ball();
  rig.step();
  EXPECT_EQ(rig.leaf(), "a");  // 0.24 - 0.2 = 0.04 <= 0.05: a keeps control
  rig.ball(2000, 100);         // a 0.2, b 0.54: beaten by 0.34 > 0.05
  rig.step();
  EXPECT_EQ(rig.leaf(), "b");
  rig.no_ball();               // b 0.24 vs a 0.2: b, now the incumbent, stays
  rig.step();
  EXPECT_EQ(rig.leaf(), "b");
}

TEST(EngineSelection, BeatingTheIncumbentByExactlyTheHysteresisIsNotEnough) {
  // Activations exact in binary: with no ball a is 0.25 + 0.5 * 0.5 = 0.5 and b 0.5 + 0.25 = 0.75.
  Rig rig(two(0.25F, 0.5F), "root");
  rig.ctx().hysteresis = 0.25F;
  rig.ball(100, 100);  // a 0.55, b 0.5
  rig.step();
  ASSERT_EQ(rig.leaf(), "a");
  rig.no_ball();  // b leads by 0.25: "more than the hysteresis" it is not
  rig.step();
  EXPECT_EQ(rig.leaf(), "a");
  rig.ctx().hysteresis = 0.24F;  // now it is
  rig.step();
  EXPECT_EQ(rig.leaf(), "b");
}

TEST(EngineSelection, MinimumExecutionTimeHoldsEvenWithoutApplicability) {
  Rig rig(two(0.0F, 0.0F, "200000", "0"), "root");
  rig.ball(100, 100);  // a 0.3, b 0
  rig.step(10 * kMs);
  ASSERT_EQ(rig.leaf(), "a");
  rig.ball(2000, 100);  // a 0, b 0.3: but a has 200 ms
  for (int i = 0; i < 19; ++i) {
    rig.step(10 * kMs);
    EXPECT_EQ(rig.leaf(), "a") << i;
  }
  rig.step(10 * kMs);  // 200 ms after a was entered
  EXPECT_EQ(rig.leaf(), "b");
}

TEST(EngineSelection, NoCandidateMeansTheRobotHolds) {
  Rig rig(two(0.0F, 0.0F), "root");
  rig.no_ball();
  const auto& d = rig.step();
  EXPECT_EQ(d.path_length, 1);
  EXPECT_EQ(rig.leaf(), "root");
  EXPECT_EQ(d.intent.motion, Intent::Motion::hold);
  EXPECT_EQ(d.candidate_count, 2);
}

TEST(EngineSelection, WithoutARootTheTableRootsCompete) {
  Rig rig(R"(<behaviours>
<behaviour name="low"><applicability value="0.2"/><execute><kick type="reverse"/></execute></behaviour>
<behaviour name="high"><applicability value="0.6"/><execute><kick type="forward"/></execute></behaviour>
</behaviours>)");
  rig.step();
  EXPECT_EQ(rig.leaf(), "high");
  EXPECT_EQ(rig.intent().kick, KickType::forward);
}

TEST(EngineSelection, TriggerChildBehaviourForcesItsChild) {
  Rig rig(R"(<behaviours>
<behaviour name="root"><behaviour_list><behaviour_ref name="normal"/><behaviour_ref name="panic"/></behaviour_list><applicability value="1"/>
  <execute initialState="s" useBehaviourList="true"><state name="s"><next_state name="s"><condition met="true"/></next_state>
    <trigger_set><trigger_child_behaviour targetName="panic"><condition><ball isFound="false"/></condition></trigger_child_behaviour></trigger_set>
  </state></execute></behaviour>
<behaviour name="normal"><applicability value="0.9"/><execute/></behaviour>
<behaviour name="panic"><applicability value="0.1"/><execute/></behaviour>
</behaviours>)",
          "root");
  rig.ball(1, 1);
  rig.step();
  EXPECT_EQ(rig.leaf(), "normal");
  rig.no_ball();
  rig.step();
  EXPECT_EQ(rig.leaf(), "panic");
  rig.ball(1, 1);
  rig.step();
  EXPECT_EQ(rig.leaf(), "normal");
}

// ---- FSA ----

const char* kFsa = R"(<behaviour name="f"><applicability value="1"/><execute initialState="s1">
  <state name="s1"><kick type="forward"/>
    <next_state name="s2"><condition><ball isFound="true"/></condition></next_state>
    <trigger_set><trigger_next_state targetName="s3"><condition><ball><within_rect x="0" y="0" width="100" height="100"/></ball></condition></trigger_next_state></trigger_set>
  </state>
  <state name="s2" minExecMicroSecs="50000"><kick type="reverse"/>
    <next_state name="s1"><condition met="true"/></next_state>
  </state>
  <state name="s3"><next_state name="s3"><condition met="true"/></next_state></state>
</execute></behaviour>)";

TEST(EngineFsa, NextStateFiresAndTriggersComeFirst) {
  Rig rig(kFsa);
  rig.no_ball();
  rig.step();
  EXPECT_EQ(rig.state(), "s1");
  EXPECT_EQ(rig.intent().kick, KickType::forward);
  rig.ball(50, 50);  // both next_state (ball found) and the trigger (ball in the rect) fire
  rig.step();
  EXPECT_EQ(rig.state(), "s3");
}

TEST(EngineFsa, ATransitionFiresWhenAnyConditionHasAllItsTestsTrue) {
  // Two conditions: (robot in the left strip AND ball found) OR (robot near (2000, 1000)). Each
  // condition's tests must all hold; a failing first test of one condition does not end the others.
  Rig rig(R"(<behaviour name="f"><applicability value="1"/><execute initialState="wait">
  <state name="wait"><kick type="forward"/>
    <next_state name="go"><condition><robot><within_rect x="0" y="0" width="300" height="1520"/></robot><ball isFound="true"/></condition>
      <condition><robot within="100"><absolute_position x="2000" y="1000"/></robot></condition></next_state>
  </state>
  <state name="go"><kick type="reverse"/><next_state name="go"><condition met="true"/></next_state></state>
</execute></behaviour>)");
  rig.self(200, 500);  // first condition: first test holds, second (ball) does not
  rig.no_ball();
  rig.step();
  rig.step();
  EXPECT_EQ(rig.state(), "wait");
  rig.self(1990, 1010);  // first condition fails on its first test; the second holds
  rig.step();
  EXPECT_EQ(rig.state(), "go");

  Rig both(R"(<behaviour name="f"><applicability value="1"/><execute initialState="wait">
  <state name="wait"><kick type="forward"/>
    <next_state name="go"><condition><robot><within_rect x="0" y="0" width="300" height="1520"/></robot><ball isFound="true"/></condition></next_state>
  </state>
  <state name="go"><kick type="reverse"/><next_state name="go"><condition met="true"/></next_state></state>
</execute></behaviour>)");
  both.self(200, 500);
  both.no_ball();
  both.step();
  EXPECT_EQ(both.state(), "wait");
  both.ball(1000, 700);  // now both tests of the one condition hold
  both.step();
  EXPECT_EQ(both.state(), "go");
}

TEST(EngineFsa, OneTransitionPerCycleAndStateMinimumTimeDelaysTheWayOut) {
  Rig rig(kFsa);
  rig.ball(1000, 1000);
  rig.step(10 * kMs);
  EXPECT_EQ(rig.state(), "s2");  // s1 -> s2 in the first cycle, not further
  EXPECT_EQ(rig.intent().kick, KickType::reverse);
  for (int i = 0; i < 4; ++i) {
    rig.step(10 * kMs);
    EXPECT_EQ(rig.state(), "s2") << i;  // 10..40 ms in s2 < 50 ms
  }
  rig.step(10 * kMs);
  EXPECT_EQ(rig.state(), "s1");
}

TEST(EngineFsa, AnEndStateStaysAndKeepsItsTimer) {
  Rig rig(kFsa);
  rig.ball(50, 50);
  rig.step();
  rig.step();
  EXPECT_EQ(rig.state(), "s3");
  const auto before = rig.step().transitions;
  EXPECT_EQ(before, 0);  // the self transition changes nothing
}

const char* kResume = R"(<behaviours>
<behaviour name="root"><behaviour_list><behaviour_ref name="other"/><behaviour_ref name="%s"/></behaviour_list><applicability value="1"/><execute useBehaviourList="true"/></behaviour>
<behaviour name="other"><applicability><condition><ball isFound="false"><add value="0.9"/></ball></condition></applicability><execute/></behaviour>
<behaviour name="%s"><applicability value="0.5"/><execute initialState="one" %s>
  <state name="one" minExecMicroSecs="100000"><next_state name="two"><condition met="true"/></next_state></state>
  <state name="two"><next_state name="two"><condition met="true"/></next_state></state>
</execute></behaviour>
</behaviours>)";

TEST(EngineFsa, AutoResetRestartsWhileHistoryResumes) {
  for (const bool reset : {true, false}) {
    const std::string name = reset ? "resetting" : "remembering";
    Rig rig(fill(kResume, {name, name, reset ? "autoResetFSM=\"true\"" : ""}), "root");
    rig.ball(1, 1);
    rig.step();
    ASSERT_EQ(rig.state(), "one");
    rig.step(200 * kMs);
    ASSERT_EQ(rig.state(), "two");
    rig.no_ball();  // "other" takes over
    rig.step();
    ASSERT_EQ(rig.leaf(), "other");
    rig.ball(1, 1);
    rig.step();
    EXPECT_EQ(rig.leaf(), name);
    EXPECT_EQ(rig.state(), reset ? "one" : "two") << name;
  }
}

// ---- target lists and mark_complete ----

const char* kHunt = R"(<behaviours>
<behaviour name="hunt"><init><target_list ofType="obstacle" src="World::videoObjects" sortBy="%s" updatable="%s"/></init>
  <behaviour_list><behaviour_ref name="chase"/><behaviour_ref name="mark"/></behaviour_list>
  <applicability value="1"/><execute useBehaviourList="true"/></behaviour>
<behaviour name="chase"><applicability><condition><robot fartherThan="50"><reference_position reference="closestTarget"/><add value="0.8"/></robot></condition></applicability>
  <execute><goto within="40"><reference_position reference="closestTarget"/></goto></execute></behaviour>
<behaviour name="mark" minExecMicroSecs="100000"><applicability><condition><robot within="50"><reference_position reference="closestTarget"/><add value="0.8"/></robot></condition></applicability>
  <execute initialState="arrive" autoResetFSM="true">
    <state name="arrive" minExecMicroSecs="20000"><next_state name="done"><condition met="true"/></next_state></state>
    <state name="done"><mark_complete target="closestTarget"/><next_state name="done"><condition met="true"/></next_state></state>
  </execute></behaviour>
</behaviours>)";

std::string hunt(const char* sort = "distanceAscending", const char* updatable = "false") {
  return fill(kHunt, {sort, updatable});
}

TEST(EngineTargets, SortOrderDecidesWhichTargetIsClosest) {
  for (const auto& [sort, x] : {std::pair{"distanceAscending", 600.0F}, std::pair{"distanceDescending", 2500.0F},
                                std::pair{"unsorted", 1500.0F}}) {
    Rig rig(hunt(sort), "hunt");
    rig.obstacle(0, 1500, 500);
    rig.obstacle(1, 600, 500);
    rig.obstacle(2, 2500, 500);
    rig.step();
    EXPECT_EQ(rig.leaf(), "chase") << sort;
    EXPECT_FLOAT_EQ(rig.intent().x, x) << sort;
  }
}

TEST(EngineTargets, MarkCompleteRunsOnceOnEntryAndMovesToTheNextTarget) {
  Rig rig(hunt(), "hunt");
  rig.obstacle(0, 520, 500);  // under the robot
  rig.obstacle(1, 1500, 500);
  rig.step();
  EXPECT_EQ(rig.leaf(), "mark");
  EXPECT_EQ(rig.state(), "arrive");
  EXPECT_EQ(rig.step().marked_count, 0);  // 10 ms in "arrive" < 20 ms
  const auto& d = rig.step();              // arrive -> done: marks obstacle 0
  EXPECT_EQ(rig.state(), "done");
  ASSERT_EQ(d.marked_count, 1);
  EXPECT_EQ(d.marked[0], 100u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(rig.step().marked_count, 0);  // once per entry, though minExec holds
  // After its 100 ms, the next target (1500, 500) is far away: chase it.
  for (int i = 0; i < 10; ++i) rig.step();
  EXPECT_EQ(rig.leaf(), "chase");
  EXPECT_FLOAT_EQ(rig.intent().x, 1500);
  const auto& list = rig.engine().target_list(0);
  EXPECT_EQ(list.count, 2);
  EXPECT_EQ(list.targets[0].visited, 1);
  EXPECT_EQ(list.targets[1].visited, 0);
}

TEST(EngineTargets, EveryTargetVisitedMeansNothingIsApplicable) {
  Rig rig(hunt(), "hunt");
  rig.obstacle(0, 520, 500);
  for (int i = 0; i < 30; ++i) rig.step();
  EXPECT_EQ(rig.leaf(), "hunt");
  EXPECT_EQ(rig.intent().motion, Intent::Motion::hold);
}

TEST(EngineTargets, ListsFillWhenObjectsAppearAndUpdatableListsFollowThem) {
  Rig frozen(hunt(), "hunt");
  frozen.step();  // nothing seen yet: the list stays empty and is filled later
  EXPECT_EQ(frozen.engine().target_list(0).count, 0);
  frozen.obstacle(0, 1500, 500);
  frozen.step();
  EXPECT_FLOAT_EQ(frozen.intent().x, 1500);
  frozen.obstacle(0, 1700, 500);
  frozen.obstacle(1, 900, 500);
  frozen.step();
  EXPECT_FLOAT_EQ(frozen.intent().x, 1500);  // not updatable: the snapshot stands
  EXPECT_EQ(frozen.engine().target_list(0).count, 1);

  Rig live(hunt("distanceAscending", "true"), "hunt");
  live.obstacle(0, 1500, 500);
  live.step();
  live.obstacle(0, 1700, 500);
  live.obstacle(1, 2500, 500);
  live.step();
  EXPECT_FLOAT_EQ(live.intent().x, 1700);
  EXPECT_EQ(live.engine().target_list(0).count, 2);
}

// ---- reports ----

TEST(EngineReport, DrawListCarriesPenColoursOfWhatRuns) {
  Rig rig(R"(<behaviour name="d"><draw_env><rect x="1" y="2" width="3" height="4"/><pen colour="red"/><line x1="0" y1="0" x2="5" y2="5"/></draw_env>
<applicability value="1"/><execute initialState="s"><state name="s"><draw_env><pen colour="blue"/><rect x="9" y="9" width="1" height="1"/></draw_env>
<next_state name="s"><condition met="true"/></next_state></state></execute></behaviour>)");
  const auto& d = rig.step();
  ASSERT_EQ(d.draw_count, 3);
  EXPECT_EQ(d.draw[0].kind, DrawKind::rect);
  EXPECT_EQ(d.draw[0].colour, Colour::black);
  EXPECT_EQ(d.draw[1].kind, DrawKind::line);
  EXPECT_EQ(d.draw[1].colour, Colour::red);
  EXPECT_EQ(d.draw[2].colour, Colour::blue);
  EXPECT_FLOAT_EQ(d.draw[2].a, 9);
}

TEST(EngineReport, MoreDrawingThanTheReportHoldsIsTruncatedNotOverrun) {
  std::string rects;
  for (int i = 0; i < 70; ++i) rects += "<rect x=\"" + std::to_string(i) + "\" y=\"0\" width=\"1\" height=\"1\"/>";
  Rig rig("<behaviour name=\"d\"><draw_env>" + rects +
          "</draw_env><applicability value=\"1\"/><execute><kick type=\"forward\"/></execute></behaviour>");
  const auto& d = rig.step();
  EXPECT_EQ(d.draw_count, capacity::kDrawPerCycle);
  EXPECT_EQ(d.truncated, 1);
  EXPECT_FLOAT_EQ(d.draw[capacity::kDrawPerCycle - 1].a, static_cast<float>(capacity::kDrawPerCycle - 1));
  EXPECT_EQ(d.intent.kick, KickType::forward);  // the decision itself is whole
}

TEST(EngineReport, MoreCandidatesThanTheReportHoldsAreTruncatedButStillCompete) {
  std::string xml = "<behaviours><behaviour name=\"root\"><behaviour_list>";
  for (int i = 0; i < 40; ++i) xml += "<behaviour_ref name=\"c" + std::to_string(i) + "\"/>";
  xml += "</behaviour_list><applicability value=\"1\"/><execute useBehaviourList=\"true\"/></behaviour>";
  for (int i = 0; i < 40; ++i) {
    xml += "<behaviour name=\"c" + std::to_string(i) + "\"><applicability value=\"" + (i == 39 ? "0.9" : "0.1") +
           "\"/><execute><kick type=\"forward\"/></execute></behaviour>";
  }
  xml += "</behaviours>";
  Rig rig(xml, "root");
  const auto& d = rig.step();
  EXPECT_EQ(d.candidate_count, capacity::kReportedCandidates);
  EXPECT_EQ(d.truncated, 1);
  EXPECT_EQ(rig.leaf(), "c39");  // past the report's end, but the best
}

// An applicability is remembered for the cycle when it can be asked twice: a parent that takes
// its applicability from its children asks them, and asks them again when it runs; a behaviour
// listed twice on one path. Each child's test is then evaluated once a cycle. (Where no
// applicability can be asked twice, none is remembered: the memo would cost more than it saves.)
TEST(EngineEvaluation, AnApplicabilityAskedTwiceInACycleIsEvaluatedOnce) {
  const std::string child = R"(<behaviour name="NAME"><applicability><condition><robot within="WITHIN"><absolute_position x="500" y="500"/><add value="VALUE"/></robot></condition></applicability>
<execute><kick type="KICK"/></execute></behaviour>)";
  const auto make = [&](const std::string& name, const char* within, const char* value, const char* kick) {
    std::string x = child;
    x.replace(x.find("NAME"), 4, name);
    x.replace(x.find("WITHIN"), 6, within);
    x.replace(x.find("VALUE"), 5, value);
    x.replace(x.find("KICK"), 4, kick);
    return x;
  };
  // From children: root lists p (applicability from a and b) and q.
  Rig from_children(R"(<behaviours><behaviour name="root"><behaviour_list><behaviour_ref name="p"/><behaviour_ref name="q"/></behaviour_list>
<applicability value="1"/><execute useBehaviourList="true"/></behaviour>
<behaviour name="p"><behaviour_list><behaviour_ref name="a"/><behaviour_ref name="b"/></behaviour_list><applicability/><execute useBehaviourList="true"/></behaviour>)" +
                        make("a", "100", "0.9", "forward") + make("b", "200", "0.5", "reverse") +
                        make("q", "300", "0.2", "straight") + "</behaviours>",
                    "root");
  for (int i = 0; i < 3; ++i) {
    const auto& d = from_children.step();
    EXPECT_EQ(from_children.leaf(), "a");
    EXPECT_EQ(d.tests_evaluated, 3u) << "a, b (asked for p, then below it) and q, once each";
    EXPECT_EQ(d.candidate_count, 4u);
  }
  // The same parent as a root of its own, competing with another root (no root configured).
  Rig competing(R"(<behaviours><behaviour name="p"><behaviour_list><behaviour_ref name="a"/><behaviour_ref name="b"/></behaviour_list><applicability/><execute useBehaviourList="true"/></behaviour>)" +
                    make("a", "100", "0.9", "forward") + make("b", "200", "0.5", "reverse") +
                    R"(<behaviour name="q"><applicability><condition><robot within="300"><absolute_position x="500" y="500"/><add value="0.2"/></robot></condition></applicability>
<execute><kick type="straight"/></execute></behaviour></behaviours>)");
  for (int i = 0; i < 3; ++i) {
    const auto& d = competing.step();
    EXPECT_EQ(competing.leaf(), "a");
    EXPECT_EQ(d.tests_evaluated, 3u) << "a, b (asked for p, then below it) and q, once each";
  }
  // Listed twice: root lists a and p, p lists a again.
  Rig shared(R"(<behaviours><behaviour name="root"><behaviour_list><behaviour_ref name="a"/><behaviour_ref name="p"/></behaviour_list>
<applicability value="1"/><execute useBehaviourList="true"/></behaviour>
<behaviour name="p"><behaviour_list><behaviour_ref name="a"/></behaviour_list><applicability value="1"/><execute useBehaviourList="true"/></behaviour>)" +
                 make("a", "100", "0.5", "forward") + "</behaviours>",
             "root");
  for (int i = 0; i < 3; ++i) {
    const auto& d = shared.step();
    EXPECT_EQ(shared.leaf(), "a");
    EXPECT_EQ(d.path_length, 3u) << "root, p, a";
    EXPECT_EQ(d.tests_evaluated, 1u) << "a's test once, for both lists";
  }
}

TEST(EngineEvaluation, ASharedTestOrPositionIsEvaluatedOncePerCycle) {
  // Both children test "the robot is within 100 of (600,500)"; the flattener keeps one test and
  // one position, and the engine evaluates each once a cycle for both.
  Rig rig(R"(<behaviours><behaviour name="root"><behaviour_list><behaviour_ref name="a"/><behaviour_ref name="b"/></behaviour_list>
<applicability value="1"/><execute useBehaviourList="true"/></behaviour>
<behaviour name="a"><applicability><condition><robot within="100"><relative_abs_focus_position offsetPos="100" focusPoint.x="0" focusPoint.y="500" reference="World::self"/><add value="0.5"/></robot></condition></applicability>
<execute><kick type="forward"/></execute></behaviour>
<behaviour name="b"><applicability><condition><robot within="100"><relative_abs_focus_position offsetPos="100" focusPoint.x="0" focusPoint.y="500" reference="World::self"/><add value="0.4"/></robot></condition></applicability>
<execute><kick type="reverse"/></execute></behaviour></behaviours>)",
          "root");
  ASSERT_EQ(rig.table().tests.size(), 1u);
  ASSERT_EQ(rig.table().positions.size(), 1u);
  for (int i = 0; i < 3; ++i) {
    const auto& d = rig.step();
    EXPECT_EQ(d.tests_evaluated, 1u);
    EXPECT_EQ(d.positions_evaluated, 1u);
    EXPECT_EQ(rig.leaf(), "a");
  }
}

TEST(EngineState, RefusesATableOfAnotherShapeAndAcceptsACopyOfItsOwn) {
  Rig rig(R"(<behaviour name="k"><applicability value="1"/><execute><kick type="forward"/></execute></behaviour>)");
  const Table copy = rig.table();
  EngineState state(rig.table());
  Decision d;
  shm::WorldFrame frame;
  step(copy, rig.ctx(), frame, 1 * kMs, state, d);  // another object, same table: fine
  EXPECT_EQ(d.intent.kick, KickType::forward);
  EXPECT_EQ(d.path_length, 1);
  const Table other = Rig::compile_or_die(
      R"(<behaviours><behaviour name="x"><applicability value="1"/><execute><kick type="reverse"/></execute></behaviour>
<behaviour name="y"><applicability value="0.5"/><execute><kick type="reverse"/></execute></behaviour></behaviours>)");
  step(other, rig.ctx(), frame, 2 * kMs, state, d);  // not the table the state was made for
  EXPECT_EQ(d.intent.kick, KickType::none);
  EXPECT_EQ(d.intent.unresolved, 1);
  EXPECT_EQ(d.path_length, 0);
  EXPECT_EQ(d.candidate_count, 0);
}

TEST(EngineDeterminism, SameInputsGiveTheSameDecisionsBitForBit) {
  Rig a(hunt(), "hunt");
  Rig b(hunt(), "hunt");
  for (auto* rig : {&a, &b}) {
    rig->obstacle(0, 520, 500);
    rig->obstacle(1, 1500, 700);
    rig->obstacle(2, 900, 300);
  }
  for (int i = 0; i < 200; ++i) {
    const float x = 500 + 7.0F * static_cast<float>(i);
    a.self(x, 500);
    b.self(x, 500);
    const auto& da = a.step();
    const auto& db = b.step();
    ASSERT_EQ(std::memcmp(&da, &db, sizeof(Decision)), 0) << i;
  }
}

TEST(Geometry, FastAtan2MatchesTheLibrary) {
  float worst = 0;
  for (int i = 0; i < 3600; ++i) {
    const float a = static_cast<float>(i) * 0.1F * kPi / 180.0F;
    for (const float r : {0.001F, 1.0F, 1000.0F}) {
      const float y = r * std::sin(a);
      const float x = r * std::cos(a);
      worst = std::max(worst, std::fabs(wrap_angle(fast_atan2(y, x) - std::atan2(y, x))));
    }
  }
  EXPECT_LT(worst, 2e-5F);
  EXPECT_EQ(fast_atan2(0, 0), 0.0F);
  EXPECT_NEAR(wrap_angle(3 * kPi + 0.5F), -kPi + 0.5F, 1e-5);
  EXPECT_NEAR(wrap_angle(-kPi / 2 - 4 * kPi), -kPi / 2, 1e-5);
  EXPECT_NEAR(wrap_angle(1.0F), 1.0F, 0);
}

}  // namespace
}  // namespace archangel::behaviours
