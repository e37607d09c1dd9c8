// Motion: the potential field, braking, the differential drive and the path planner.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <archangel/behaviours/motion.hpp>

namespace archangel::behaviours {
namespace {

struct Scene {
  MotionParams params = motion_params(config::RobotKindConfig{}, config::FieldConfig{});
  shm::WorldFrame frame;
  Intent intent;
  Scene(float x, float y, float theta = 0) {
    frame.blue[0].found = 1;
    frame.blue[0].x = x;
    frame.blue[0].y = y;
    frame.blue[0].theta = theta;
  }
  void go(float x, float y, float tolerance = 20) {
    intent.motion = Intent::Motion::go_to;
    intent.x = x;
    intent.y = y;
    intent.tolerance = tolerance;
  }
  void obstacle(std::size_t i, float x, float y) {
    frame.obstacles[i].found = 1;
    frame.obstacles[i].x = x;
    frame.obstacles[i].y = y;
  }
  MotionOutput plan(PathPlanner* planner = nullptr) {
    return plan_motion(params, intent, frame, shm::Team::blue, 0, planner);
  }
};

TEST(Motion, HeadsForTheGoalAtTheSpeedLimitAndStopsInsideTheTolerance) {
  Scene s(500, 760);
  s.go(2000, 760);
  auto m = s.plan();
  EXPECT_NEAR(m.vx, 1000, 1);
  EXPECT_NEAR(m.vy, 0, 1);
  s.go(510, 760);
  m = s.plan();
  EXPECT_EQ(m.moving, 0);
  EXPECT_EQ(m.vx, 0);
}

TEST(Motion, VelocitiesAreInTheRobotFrame) {
  Scene s(500, 760, kPi / 2);  // facing +y
  s.go(2000, 760);
  const auto m = s.plan();
  EXPECT_NEAR(m.vx, 0, 1);
  EXPECT_NEAR(m.vy, -1000, 1);  // the goal is to its right
}

TEST(Motion, BrakesToStopAtTheGoal) {
  Scene s(500, 760);
  s.go(600, 760);
  const auto m = s.plan();
  // v <= sqrt(2 * 0.65 * 2000 * (100 - 20))
  EXPECT_LE(m.vx, std::sqrt(2.0F * 0.65F * 2000.0F * 80.0F) + 1);
  EXPECT_GT(m.vx, 0);
}

TEST(Motion, NeverClosesOnAnObstacleFasterThanItCanBrake) {
  Scene s(500, 760);
  s.obstacle(0, 800, 760);  // 300 between centres: 110 mm clearance
  s.go(2000, 760);
  const auto m = s.plan();
  EXPECT_LE(m.vx, std::sqrt(2.0F * 0.65F * 2000.0F * (110.0F - 60.0F)) + 1);
}

TEST(Motion, TurnsToFaceAPointAndTakesAGotoOrientation) {
  Scene s(500, 760);
  s.intent.has_face = 1;
  s.intent.face_x = 500;
  s.intent.face_y = 1500;  // straight up: turn left
  EXPECT_GT(s.plan().omega, 0);
  s.intent.face_direction = TurnDirection::away_from;
  EXPECT_LT(s.plan().omega, 0);
  Scene h(500, 760);
  h.go(500, 760);
  h.intent.has_heading = 1;
  h.intent.heading = -kPi / 2;
  EXPECT_LT(h.plan().omega, 0);
}

TEST(Motion, ATankCannotTurnOnTheSpot) {
  Scene s(500, 760);
  config::RobotKindConfig tank;
  tank.drive = config::Drive::differential;
  tank.min_turn_radius = 120;
  s.params = motion_params(tank, config::FieldConfig{});
  s.intent.has_face = 1;
  s.intent.face_x = 500;
  s.intent.face_y = 1500;
  const auto m = s.plan();
  EXPECT_EQ(m.omega, 0);  // standing still it cannot turn
  EXPECT_EQ(m.vy, 0);
  s.go(500, 1400);  // moving, it steers with omega <= v / r
  const auto g = s.plan();
  EXPECT_EQ(g.vy, 0);
  EXPECT_LE(std::fabs(g.omega), std::fabs(g.vx) / 120.0F + 1e-4F);
  EXPECT_GT(g.omega, 0);
}

// Vision can see a robot beyond a wall line (noise at the wall, a vision field wider than the
// behaviour field, a robot put down off the field): the walls push it back in, never further out.
TEST(Motion, ARobotSeenBeyondAWallIsDrivenBackIn) {
  struct Case {
    float x, y;  // seen here
    float gx, gy;  // going there
  };
  // Goals near enough that the attraction (4/s) is less than a wall's push at contact (1400 mm/s).
  for (const Case c : {Case{1370, -50, 1370, 250}, Case{1370, 1600, 1370, 1300}, Case{-40, 760, 260, 760},
                       Case{2800, 760, 2500, 760}, Case{1370, 0, 1370, 300}, Case{-30, -30, 200, 200}}) {
    SCOPED_TRACE(::testing::Message() << "at (" << c.x << ", " << c.y << ")");
    Scene s(c.x, c.y);
    s.go(c.gx, c.gy);
    const auto m = s.plan();
    const Vec in = Vec{c.gx - c.x, c.gy - c.y} * (1.0F / norm(Vec{c.gx - c.x, c.gy - c.y}));
    EXPECT_GT(dot(Vec{m.world_vx, m.world_vy}, in), 100) << "towards the field, at " << m.world_vx << ", " << m.world_vy;
  }
}

TEST(Motion, AvoidsTheBallOnlyWhenAsked) {
  Scene s(500, 760);
  s.frame.ball.found = 1;
  s.frame.ball.x = 680;  // 50 mm clearance, straight ahead
  s.frame.ball.y = 760;
  s.go(2000, 760);
  EXPECT_NEAR(s.plan().vx, 1000, 1);  // avoidBall defaults off: drive into it
  s.intent.control = flag::kAvoidBallSet | flag::kAvoidBall;
  EXPECT_LT(s.plan().vx, 100);
}

// Vision scaled by s (grSim's 12 m field fitted onto the thesis's 2.74 m one: s = 0.228) shows the
// robot a behaviour frame s times its world. Its kind's speeds and acceleration are its own, in
// world mm: motion plans with them times s and gives the link the velocity divided by s.
constexpr float kGrSimScale = 2740.0F / 12000.0F;

config::RobotKindConfig ssl_kind() {
  config::RobotKindConfig k;
  k.max_speed = 2000;
  k.max_accel = 3000;
  return k;
}

TEST(Motion, DrivesTheRobotInItsOwnUnitsWhateverTheVisionScale) {
  for (const float scale : {1.0F, kGrSimScale, 1.5F}) {
    SCOPED_TRACE(scale);
    const float x = 1370 - 500 * scale;
    Scene s(x, 760);
    s.params = motion_params(ssl_kind(), config::FieldConfig{});
    s.frame.scale = scale;
    s.go(x + 1100 * scale, 760, 20 * scale);  // 1.1 m away in the world
    EXPECT_NEAR(s.plan().vx, 2000, 1e-2);     // the robot's top speed, 2 m/s
    s.go(x + 300 * scale, 760, 20 * scale);   // 300 mm away: braking at 65 % of 3 m/s^2
    EXPECT_NEAR(s.plan().vx, std::sqrt(2.0F * 0.65F * 3000.0F * 280.0F), 0.5);
    s.go(x + 100 * scale, 760, 20 * scale);   // 100 mm away: the attraction, 4/s
    EXPECT_NEAR(s.plan().vx, 400, 0.5);
  }
  // A frame without a scale, or with one no transform makes, is not scaled.
  for (const float bad : {0.0F, -1.0F, 1e-4F, 1e4F, std::numeric_limits<float>::quiet_NaN()}) {
    SCOPED_TRACE(bad);
    Scene s(500, 760);
    s.params = motion_params(ssl_kind(), config::FieldConfig{});
    s.frame.scale = bad;
    s.go(800, 760);
    EXPECT_NEAR(s.plan().vx, std::sqrt(2.0F * 0.65F * 3000.0F * 280.0F), 0.5);
  }
}

// How long the robot (2 m/s, 3 m/s^2, holonomic, facing +x) takes from standing to standing at a
// goal 1.2 m away in the world, seen through vision scaled by `scale`, at 100 cycles a second.
double seconds_to_the_goal(float scale, config::RobotKindConfig kind) {
  const auto params = motion_params(kind, config::FieldConfig{});
  Vec p{-600, 0};  // world mm from the field's centre
  Vec v{};
  const Vec goal{600, 0};
  constexpr float kDt = 0.01F;
  for (int i = 0; i < 1000; ++i) {
    shm::WorldFrame f;
    f.scale = scale;
    auto& self = f.blue[0];
    self.found = 1;
    self.x = 1370 + p.x * scale;
    self.y = 760 + p.y * scale;
    self.vx = v.x * scale;
    self.vy = v.y * scale;
    Intent in;
    in.motion = Intent::Motion::go_to;
    in.x = 1370 + goal.x * scale;
    in.y = 760 + goal.y * scale;
    in.tolerance = 20 * scale;
    const auto m = plan_motion(params, in, f, shm::Team::blue, 0);
    Vec dv = Vec{m.vx, m.vy} - v;
    const float step = kind.max_accel * kDt;
    if (norm(dv) > step) dv = dv * (step / norm(dv));
    v += dv;
    p += v * kDt;
    if (norm(p - goal) < 30 && norm(v) < 50) return (i + 1) * static_cast<double>(kDt);
  }
  return 1e9;
}

TEST(Motion, TheSameRobotTakesTheSameTimeToItsGoalWhateverTheVisionScale) {
  const double unscaled = seconds_to_the_goal(1, ssl_kind());
  const double grsim = seconds_to_the_goal(kGrSimScale, ssl_kind());
  const double larger = seconds_to_the_goal(1.5F, ssl_kind());
  RecordProperty("seconds", std::to_string(unscaled) + " " + std::to_string(grsim) + " " + std::to_string(larger));
  EXPECT_LT(unscaled, 1.6);  // 1.2 m at up to 2 m/s, braking at 1.95 m/s^2
  EXPECT_NEAR(grsim, unscaled, 0.021);  // two cycles at most
  EXPECT_NEAR(larger, unscaled, 0.021);
}

TEST(Motion, ATankTurnsNoTighterThanItsTurnRadiusInTheWorldWhateverTheVisionScale) {
  config::RobotKindConfig tank;
  tank.drive = config::Drive::differential;
  tank.min_turn_radius = 120;
  Scene s(500, 760);
  s.params = motion_params(tank, config::FieldConfig{});
  s.frame.scale = 0.5F;
  s.go(500, 1400);
  const auto g = s.plan();
  EXPECT_GT(g.omega, 0);
  EXPECT_LE(std::fabs(g.omega), std::fabs(g.vx) / 120.0F + 1e-4F);  // vx: the robot's own mm/s
  EXPECT_GT(std::fabs(g.omega), 0.9F * std::fabs(g.vx) / 120.0F);  // as tight as it can
}

TEST(PathPlanner, LeadsOutOfAPocketBetweenAWallAndAnObstacle) {
  // The robot against the bottom wall, an obstacle just above-ahead: the straight way is blocked
  // and the field alone would push it into the pocket (the obstacle-run trap).
  Scene s(1322, 100);
  s.obstacle(0, 1418, 254);
  s.go(2640, 760);
  PathPlanner planner = make_planner(s.params);
  const auto m = s.plan(&planner);
  EXPECT_EQ(m.planned, 1);
  EXPECT_LT(m.aim_x, 1322);  // back out and round the top of the obstacle
  EXPECT_GT(m.aim_y, 100);
  EXPECT_LT(m.vx, 0);
}

TEST(PathPlanner, GoesStraightWhenTheWayIsClearAndKeepsItsFieldForAStaticCourse) {
  Scene s(300, 760);
  s.obstacle(0, 1370, 760);
  s.go(2500, 760);
  PathPlanner planner = make_planner(s.params);
  auto m = s.plan(&planner);
  EXPECT_EQ(m.planned, 1);
  EXPECT_NE(m.aim_y, 760);  // round the obstacle, one side or the other
  s.frame.blue[0].x = 320;  // the robot moves, nothing else does
  m = s.plan(&planner);
  EXPECT_EQ(planner.replans(), 1u);
  Scene clear(300, 200);
  clear.obstacle(0, 1370, 760);
  clear.go(2500, 200);
  EXPECT_EQ(clear.plan(&planner).planned, 0);
}

TEST(PathPlanner, KeepsToOneSideOfAnObstacleRightOnTheWay) {
  // Both ways round cost the same; with vision noise the robot, following the waypoints, must
  // not switch sides from one cycle to the next, and gets round.
  Scene s(300, 760);
  s.obstacle(0, 1370, 760);
  s.go(2500, 760);
  PathPlanner planner = make_planner(s.params);
  int side = 0;
  bool passed = false;
  for (int i = 0; i < 300 && !passed; ++i) {
    const auto m = s.plan(&planner);
    const float noise = (i % 2) != 0 ? 3.0F : -3.0F;
    if (m.planned != 0) {
      const int now = m.aim_y > 760 ? 1 : -1;
      if (side == 0) side = now;
      EXPECT_EQ(now, side) << "switched sides at step " << i;
    }
    // Follow: 20 mm towards where motion heads, plus noise.
    Vec p{s.frame.blue[0].x, s.frame.blue[0].y};
    const Vec to = Vec{m.aim_x, m.aim_y} - p;
    p += to * (20.0F / std::max(norm(to), 1.0F));
    s.frame.blue[0].x = p.x;
    s.frame.blue[0].y = p.y + noise;
    passed = p.x > 1600;
    EXPECT_GT(norm(p - Vec{1370, 760}), 190.0F) << "ran into the obstacle at step " << i;
  }
  EXPECT_TRUE(passed);
}

// The planner's distance field is the exact shortest distance on its grid: checked cell by cell
// against a plain Dijkstra (array scan, no queue) over the grid the planner rasterised, for a
// course of obstacles of different sizes, one touching a wall.
TEST(PathPlanner, DistanceFieldIsTheShortestDistanceOnItsGrid) {
  Scene s(200, 200);
  s.obstacle(0, 700, 300);
  s.obstacle(1, 900, 1200);
  s.obstacle(2, 1400, 760);
  s.obstacle(3, 2000, 150);
  s.obstacle(4, 2300, 1000);
  s.go(2600, 1300);
  PathPlanner planner = make_planner(s.params);
  const auto m = s.plan(&planner);
  ASSERT_EQ(m.planned, 1);
  const int nx = planner.columns();
  const int ny = planner.rows();
  const auto n = static_cast<std::size_t>(nx * ny);
  constexpr std::uint32_t kInf = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> dist(n, kInf);
  std::vector<char> done(n, 0);
  const float cell = planner.cell_size();
  const int gx = std::min(static_cast<int>(2600 / cell), nx - 1);
  const int gy = std::min(static_cast<int>(1300 / cell), ny - 1);
  dist[static_cast<std::size_t>(gy * nx + gx)] = 0;
  int blocked = 0;
  int band = 0;
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) {
      blocked += planner.cell_kind(x, y) == 2 ? 1 : 0;
      band += planner.cell_kind(x, y) == 1 ? 1 : 0;
    }
  }
  ASSERT_GT(blocked, 0);
  ASSERT_GT(band, 0);
  for (;;) {
    std::size_t best = n;
    for (std::size_t i = 0; i < n; ++i) {
      if (done[i] == 0 && dist[i] != kInf && (best == n || dist[i] < dist[best])) best = i;
    }
    if (best == n) break;
    done[best] = 1;
    const int bx = static_cast<int>(best) % nx;
    const int by = static_cast<int>(best) / nx;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = bx + dx;
        const int y = by + dy;
        if ((dx == 0 && dy == 0) || x < 0 || y < 0 || x >= nx || y >= ny) continue;
        const int kind = planner.cell_kind(x, y);
        if (kind == 2) continue;
        const std::uint32_t step = (dx != 0 && dy != 0 ? 7U : 5U) * (kind == 1 ? 8U : 1U);
        auto& d = dist[static_cast<std::size_t>(y * nx + x)];
        d = std::min(d, dist[best] + step);
      }
    }
  }
  int reached = 0;
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) {
      ASSERT_EQ(planner.distance(x, y), dist[static_cast<std::size_t>(y * nx + x)]) << "cell " << x << "," << y;
      reached += dist[static_cast<std::size_t>(y * nx + x)] != kInf ? 1 : 0;
    }
  }
  EXPECT_GT(reached, nx * ny / 2);
}

}  // namespace
}  // namespace archangel::behaviours
