// The field simulator: physics (limits, friction, bounces, goals, pushes, kicks), the vision
// model (rate, latency, dropouts, occlusion) and determinism.
#include <gtest/gtest.h>

#include <cmath>

#include <archangel/drivers/sim/simulator.hpp>

namespace archangel::drivers::sim {
namespace {

config::SystemConfig world(bool with_robot = true) {
  config::SystemConfig cfg;
  config::RobotKindConfig lego;
  lego.name = "lego";
  config::RobotKindConfig ssl = lego;
  ssl.name = "ssl";
  ssl.kicker = true;
  ssl.kick_speed = 3000;
  cfg.kinds = {lego, ssl};
  if (with_robot) {
    config::RobotConfig r;
    r.name = "r";
    r.kind = "lego";
    r.start = {500, 760};
    cfg.robots.push_back(r);
  }
  cfg.simulation.dropout = 0;
  cfg.simulation.position_noise_mm = 0;
  cfg.simulation.orientation_noise_rad = 0;
  cfg.challenge.emplace();
  return cfg;
}

shm::Command drive(float vx, float vy = 0, float omega = 0) {
  shm::Command c;
  c.kind = shm::CommandKind::velocity;
  c.vx = vx;
  c.vy = vy;
  c.omega = omega;
  return c;
}

void run(Simulator& sim, double seconds) {
  const auto steps = static_cast<int>(seconds * 1e9 / static_cast<double>(sim.tick_ns()));
  for (int i = 0; i < steps; ++i) sim.step();
}

TEST(Simulator, RobotsRespectSpeedAndAccelerationLimits) {
  Simulator sim(world());
  sim.command(0, drive(5000));  // more than the kind allows
  run(sim, 0.1);
  EXPECT_NEAR(sim.robots()[0].body.v.x, 200, 5);  // 2000 mm/s^2 for 0.1 s
  run(sim, 1.0);
  EXPECT_NEAR(sim.robots()[0].body.v.x, 1000, 1);  // the kind's top speed
  sim.command(0, shm::Command{});  // stop
  run(sim, 1.0);
  EXPECT_NEAR(sim.robots()[0].body.v.x, 0, 1e-3);
}

TEST(Simulator, ADifferentialDriveCannotMoveSideways) {
  auto cfg = world();
  cfg.kinds[0].drive = config::Drive::differential;
  Simulator sim(cfg);
  sim.command(0, drive(0, 500));
  run(sim, 1.0);
  EXPECT_NEAR(sim.robots()[0].body.p.y, 760, 1e-3);
}

TEST(Simulator, TheBallRollsToAStopAndBouncesOffWalls) {
  Simulator sim(world(false));
  sim.place_ball({1370, 300}, {0, -600});
  run(sim, 0.5);
  EXPECT_GT(sim.ball().v.y, 0);  // bounced off the bottom wall
  run(sim, 5);
  EXPECT_NEAR(behaviours::norm(sim.ball().v), 0, 1e-3);
  EXPECT_GE(sim.ball().p.y, 40);
}

TEST(Simulator, GoalsNeedTheMouthAndThePocketHoldsTheBall) {
  Simulator sim(world(false));
  sim.place_ball({2600, 760}, {1500, 0});
  run(sim, 1.0);
  EXPECT_TRUE(sim.ball_in_their_goal());
  EXPECT_LE(sim.ball().p.x, 2740 + 180 - 40 + 1e-3);  // held by the back of the net
  Simulator post(world(false));
  post.place_ball({2600, 300}, {1500, 0});  // below the mouth: the goal line is a wall
  run(post, 0.5);
  EXPECT_FALSE(post.ball_in_their_goal());
  EXPECT_LT(post.ball().p.x, 2740);
}

TEST(Simulator, ARobotDrivingIntoTheBallPushesIt) {
  auto cfg = world();
  Simulator sim(cfg);
  sim.place_ball({800, 760});
  sim.command(0, drive(500));
  run(sim, 1.5);
  EXPECT_GT(sim.ball().p.x, 900);
  EXPECT_GE(sim.robots()[0].ball_touches, 1u);
}

TEST(Simulator, AKickerKicksTheBallAlongTheHeading) {
  auto cfg = world();
  cfg.robots[0].kind = "ssl";
  Simulator sim(cfg);
  sim.place_ball({635, 760});  // touching the robot's front
  auto c = drive(0);
  c.kick = shm::KickCommand::flat;
  c.kick_speed = 3000;
  sim.command(0, c);
  run(sim, 0.01);
  EXPECT_GT(sim.ball().v.x, 2500);
}

TEST(Simulator, VisionComesAtTheFrameRateAfterTheLatency) {
  auto cfg = world();
  cfg.simulation.vision_hz = 50;
  cfg.simulation.vision_latency_us = 30'000;
  Simulator sim(cfg);
  RawDetection d;
  int frames = 0;
  std::int64_t first_delivery = -1;
  for (int i = 0; i < 1000; ++i) {
    sim.step();
    while (sim.poll_vision(d)) {
      if (first_delivery < 0) first_delivery = sim.now_ns();
      EXPECT_EQ(sim.now_ns() - d.capture_ns >= 30'000'000, true);
      ++frames;
    }
  }
  EXPECT_EQ(frames, 49);  // 1 s at 50 Hz, the last still in flight
  EXPECT_EQ(first_delivery, 31'000'000);  // captured after the first tick, delivered 30 ms later
}

TEST(Simulator, ARobotBetweenTheCameraAndTheBallHidesIt) {
  auto cfg = world();
  cfg.robots[0].start = {1370, 600};
  cfg.simulation.camera_x = 1370;
  cfg.simulation.camera_y = -1200;
  Simulator sim(cfg);
  sim.place_ball({1370, 730});  // just behind the robot as the camera sees it
  RawDetection d;
  while (!sim.poll_vision(d)) sim.step();
  EXPECT_EQ(d.ball_count, 0);
  EXPECT_EQ(d.blue_count, 1);
  sim.place_ball({1370, 400});  // in front of it
  for (int i = 0; i < 100; ++i) sim.step();
  while (sim.poll_vision(d)) {
  }
  for (int i = 0; i < 40 && !sim.poll_vision(d); ++i) sim.step();
  EXPECT_EQ(d.ball_count, 1);
}

// Four overhead cameras over the 2740 x 1520 field, each a quarter and 300 mm into its
// neighbours': a robot at the centre is in every camera's detection, one in a corner in one; each
// camera has its own calibration error (the same for a seed), and the placements of a seed do not
// depend on the cameras.
TEST(Simulator, OverheadCamerasEachSeeTheirCellAndTheOverlap) {
  auto cfg = world();
  cfg.robots[0].start = {1370, 760};  // the centre
  config::RobotConfig corner = cfg.robots[0];
  corner.name = "corner";
  corner.id = 1;
  corner.start = {2600, 1400};  // camera 3's corner (x and y beyond both middle lines)
  cfg.robots.push_back(corner);
  cfg.simulation.cameras = 4;
  cfg.simulation.camera_calibration_mm = 20;
  cfg.challenge->random_obstacles = {3, {500, 200, 1700, 1100}, 400};
  Simulator sim(cfg);
  sim.place_ball({1500, 700});  // within 300 mm of both middle lines: all four see it
  RawDetection d;
  while (!sim.poll_vision(d)) sim.step();
  std::vector<RawDetection> one_instant{d};
  while (sim.poll_vision(d)) one_instant.push_back(d);
  ASSERT_EQ(one_instant.size(), 4U);
  std::vector<float> centre_x;
  for (std::uint32_t k = 0; k < 4; ++k) {
    const RawDetection& c = one_instant[k];
    EXPECT_EQ(c.camera, k);
    EXPECT_EQ(c.capture_ns, one_instant[0].capture_ns);
    EXPECT_EQ(c.ball_count, 1) << k;
    ASSERT_GE(c.blue_count, 1) << k;
    EXPECT_EQ(c.blue[0].id, 0U);
    centre_x.push_back(c.blue[0].x);
    EXPECT_EQ(c.blue_count, k == 3 ? 2 : 1) << "the corner robot only in camera 3's";
  }
  // No noise here: what differs between the cameras' views is their calibration.
  float spread = 0;
  for (float x : centre_x) spread = std::max(spread, std::fabs(x - centre_x[0]));
  EXPECT_GT(spread, 1.0F);
  EXPECT_LT(spread, 200.0F);
  // The same seed, the same errors; the obstacles as with the one camera.
  Simulator again(cfg);
  again.place_ball({1500, 700});
  while (!again.poll_vision(d)) again.step();
  EXPECT_FLOAT_EQ(d.blue[0].x, one_instant[0].blue[0].x);
  auto one_camera = cfg;
  one_camera.simulation.cameras = 1;
  Simulator single(one_camera);
  ASSERT_EQ(single.obstacles().size(), sim.obstacles().size());
  for (std::size_t i = 0; i < sim.obstacles().size(); ++i) {
    EXPECT_FLOAT_EQ(single.obstacles()[i].p.x, sim.obstacles()[i].p.x);
  }
}

// The perceptual filter learns the simulated cameras' calibration errors (less their mean) from a
// robot driving circles through the overlaps, with the cameras synchronised and 4 ms apart.
TEST(Simulator, ThePerceptualFilterLearnsTheCamerasErrors) {
  for (const std::uint32_t skew_us : {0U, 4000U}) {
    auto cfg = world();
    cfg.robots[0].start = {1370, 460};
    cfg.simulation.cameras = 4;
    cfg.simulation.camera_calibration_mm = 30;
    cfg.simulation.camera_skew_us = skew_us;
    cfg.simulation.position_noise_mm = 2;
    cfg.simulation.seed = 7;
    Simulator sim(cfg);
    PerceptualFilter filter{config::PerceptionConfig{}};
    RawDetection d;
    for (int i = 0; i < 30'000; ++i) {  // 30 s of circles of 300 mm about the centre
      sim.command(0, drive(400, 0, 400.0F / 300.0F));
      sim.step();
      while (sim.poll_vision(d)) filter.add(d);
    }
    Vec mean{};
    for (std::size_t k = 0; k < 4; ++k) mean = mean + sim.camera_error(k) * 0.25F;
    for (std::size_t k = 0; k < 4; ++k) {
      const Vec truth = sim.camera_error(k) - mean;
      EXPECT_NEAR(filter.camera_offsets()[k].x, truth.x, 3.0) << "camera " << k << ", skew " << skew_us;
      EXPECT_NEAR(filter.camera_offsets()[k].y, truth.y, 3.0) << "camera " << k << ", skew " << skew_us;
    }
  }
}

// Cameras that capture in turn give the filter a sample each: the velocity and turn rate are fitted
// over the same time as with synchronised cameras (velocity_window frames of a camera), not over
// velocity_window samples, which four cameras 4 ms apart squeeze into a quarter of the time. Measured
// on a robot driving circles through the overlaps: the error of the velocity 39.7 mm/s (RMS)
// synchronised, 42.3 in turn (150 when the window counted samples), of the turn rate 0.076 and
// 0.090 rad/s (0.54).
// The error of the filter's velocity and turn rate of a robot driving circles of 300 mm through the
// overlaps of four cameras for 30 s (from the second second on, when it is up to speed), against the
// simulator's truth: cameras `skew_us` apart, their frames arriving up to `jitter_us` late.
struct FitErrors {
  double velocity = 0;   // mm/s, RMS
  double turn_rate = 0;  // rad/s, RMS
  int frames = 0;
};
FitErrors fit_errors(std::uint32_t skew_us, std::uint32_t jitter_us) {
  auto cfg = world();
  cfg.robots[0].start = {1370, 460};
  cfg.simulation.cameras = 4;
  cfg.simulation.camera_skew_us = skew_us;
  cfg.simulation.vision_jitter_us = jitter_us;
  cfg.simulation.position_noise_mm = 2;
  cfg.simulation.orientation_noise_rad = 0.01F;
  cfg.simulation.seed = 7;
  Simulator sim(cfg);
  PerceptualFilter filter{config::PerceptionConfig{}};
  RawDetection d;
  double v2 = 0;
  double w2 = 0;
  FitErrors e;
  std::int64_t newest = 0;
  for (int i = 0; i < 30'000; ++i) {
    sim.command(0, drive(400, 0, 400.0F / 300.0F));
    sim.step();
    bool seen = false;
    while (sim.poll_vision(d)) {
      filter.add(d);
      newest = std::max(newest, d.capture_ns);
      seen = true;
    }
    if (!seen || i < 1000) continue;
    const shm::ObjectState r = filter.frame(newest).blue[0];
    if (r.found == 0) continue;
    const Body& truth = sim.robots()[0].body;
    v2 += static_cast<double>(behaviours::norm2(Vec{r.vx, r.vy} - truth.v));
    w2 += static_cast<double>((r.omega - truth.omega) * (r.omega - truth.omega));
    ++e.frames;
  }
  e.velocity = std::sqrt(v2 / std::max(e.frames, 1));
  e.turn_rate = std::sqrt(w2 / std::max(e.frames, 1));
  return e;
}

// Cameras that capture in turn give the filter a sample each: the velocity and turn rate are fitted
// over the same time as with synchronised cameras (velocity_window frames of a camera), not over
// velocity_window samples, which four cameras 4 ms apart squeeze into a quarter of the time. Measured
// on a robot driving circles through the overlaps: the error of the velocity 39.7 mm/s (RMS)
// synchronised, 42.3 in turn (150 when the window counted samples), of the turn rate 0.076 and
// 0.090 rad/s (0.54).
TEST(Simulator, VelocitiesFromCamerasThatCaptureInTurnAreAsGoodAsFromSynchronisedOnes) {
  const FitErrors together = fit_errors(0, 0);
  const FitErrors in_turn = fit_errors(4000, 0);
  EXPECT_GT(together.frames, 1500);
  EXPECT_GT(in_turn.frames, 1500);
  EXPECT_LT(together.velocity, 60.0);
  EXPECT_LT(together.turn_rate, 0.12);
  EXPECT_LT(in_turn.velocity, 1.35 * together.velocity) << together.velocity;
  EXPECT_LT(in_turn.turn_rate, 1.35 * together.turn_rate) << together.turn_rate;
}

// Frames of cameras 2 ms apart that take up to 6 ms more or less to arrive come out of the order they
// were captured in (ssl-vision processes each camera's image in its own thread). The filter leaves a
// view out that is older than the object's newest sample; what that costs is small, because it is
// only in the overlaps, where another camera sees the object too. Measured: velocity 42.1 mm/s RMS
// in order, 44.8 with 6 ms of jitter (46.7 with 10 ms); turn rate 0.090 and 0.093 rad/s (0.096).
TEST(Simulator, VelocitiesFromFramesThatArriveOutOfOrderAreNearlyAsGood) {
  const FitErrors in_order = fit_errors(2000, 0);
  const FitErrors jittered = fit_errors(2000, 6000);
  EXPECT_GT(jittered.frames, 1500);
  EXPECT_LT(jittered.velocity, 1.15 * in_order.velocity) << in_order.velocity;
  EXPECT_LT(jittered.turn_rate, 1.15 * in_order.turn_rate) << in_order.turn_rate;
}

// vision_jitter_ms: each frame arrives up to that much later again, so frames of cameras that capture
// closer together than that come out of order; without it, in the order they were captured in. The
// jitter has its own stream of the seed: the noise on the views is the same with it or without.
TEST(Simulator, JitteredFramesArriveOutOfOrderAndKeepTheirNoise) {
  struct Arrival {
    std::int64_t capture_ns;
    std::uint32_t camera;
    float x;
  };
  const auto arrivals = [](std::uint32_t jitter_us) {
    auto cfg = world();
    cfg.robots[0].start = {1370, 760};  // where all four cameras see it
    cfg.simulation.cameras = 4;
    cfg.simulation.camera_skew_us = 2000;
    cfg.simulation.vision_jitter_us = jitter_us;
    cfg.simulation.dropout = 0;
    Simulator sim(cfg);
    std::vector<Arrival> out;
    RawDetection d;
    for (int i = 0; i < 3000; ++i) {
      sim.step();
      while (sim.poll_vision(d)) {
        EXPECT_LE(d.capture_ns + 20'000'000, sim.now_ns()) << "not before the latency";
        EXPECT_LE(sim.now_ns(), d.capture_ns + 20'000'000 + static_cast<std::int64_t>(jitter_us) * 1000 + 1'000'000);
        out.push_back({d.capture_ns, d.camera, d.blue_count > 0 ? d.blue[0].x : 0.0F});
      }
    }
    return out;
  };
  const auto ordered = arrivals(0);
  const auto jittered = arrivals(6000);
  ASSERT_GT(ordered.size(), 600U);
  std::size_t out_of_order = 0;
  for (std::size_t i = 1; i < ordered.size(); ++i) EXPECT_GE(ordered[i].capture_ns, ordered[i - 1].capture_ns) << i;
  for (std::size_t i = 1; i < jittered.size(); ++i) out_of_order += jittered[i].capture_ns < jittered[i - 1].capture_ns ? 1 : 0;
  EXPECT_GT(out_of_order, jittered.size() / 10);
  // The same views, in another order (the last few may still be on their way).
  std::size_t same = 0;
  for (const auto& a : ordered) {
    for (const auto& b : jittered) {
      if (a.capture_ns == b.capture_ns && a.camera == b.camera) {
        EXPECT_EQ(a.x, b.x) << a.capture_ns;
        ++same;
      }
    }
  }
  EXPECT_GE(same, ordered.size() - 8);
}

TEST(Simulator, TheSameSeedPlacesTheSameObstacles) {
  auto cfg = world();
  cfg.challenge->random_obstacles = {6, {500, 200, 1700, 1100}, 400};
  cfg.simulation.seed = 42;
  Simulator a(cfg);
  Simulator b(cfg);
  cfg.simulation.seed = 43;
  Simulator c(cfg);
  ASSERT_EQ(a.obstacles().size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(a.obstacles()[i].p.x, b.obstacles()[i].p.x);
    for (std::size_t j = 0; j < i; ++j) EXPECT_GE(behaviours::norm(a.obstacles()[i].p - a.obstacles()[j].p), 400.0F);
  }
  EXPECT_NE(a.obstacles()[0].p.x, c.obstacles()[0].p.x);
}

TEST(Random, NormalDrawsHaveUnitVariance) {
  Random r(1);
  double sum = 0;
  double sq = 0;
  constexpr int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double v = r.normal();
    sum += v;
    sq += v * v;
  }
  EXPECT_NEAR(sum / n, 0, 0.02);
  EXPECT_NEAR(sq / n, 1, 0.02);
}

}  // namespace
}  // namespace archangel::drivers::sim
