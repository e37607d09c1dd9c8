// The perceptual filter: found and lost, multi-camera merge, velocity fit, the held occluded ball.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <utility>

#include <archangel/behaviours/geometry.hpp>
#include <archangel/drivers/perception.hpp>

namespace archangel::drivers {
namespace {

constexpr std::int64_t kMs = 1'000'000;

RawDetection frame(std::int64_t t, float ball_x = -1, float ball_y = 0) {
  RawDetection d;
  d.capture_ns = t;
  if (ball_x >= 0) {
    d.balls[0] = {ball_x, ball_y, 0, 1, 0, 0};
    d.ball_count = 1;
  }
  return d;
}

// One blue robot as cameras 0 and 1 see it at one instant.
std::pair<RawDetection, RawDetection> two_views(std::int64_t t, const RawObject& first, const RawObject& second) {
  std::pair<RawDetection, RawDetection> out{frame(t), frame(t)};
  out.first.blue[0] = first;
  out.second.blue[0] = second;
  out.first.blue_count = out.second.blue_count = 1;
  out.second.camera = 1;
  return out;
}

TEST(Perception, ObjectsAreFoundWhileSeenAndLostAfterTheTimeout) {
  config::PerceptionConfig cfg;
  cfg.lost_timeout_us = 250'000;
  PerceptualFilter f(cfg);
  auto d = frame(0);
  d.blue[0] = {100, 200, 0.5F, 1, 3, 1};
  d.blue_count = 1;
  d.obstacles[0] = {500, 600, 0, 1, 7, 0};
  d.obstacle_count = 1;
  f.add(d);
  auto w = f.frame(10 * kMs);
  EXPECT_EQ(w.blue[3].found, 1);
  EXPECT_FLOAT_EQ(w.blue[3].x, 100);
  EXPECT_FLOAT_EQ(w.blue[3].theta, 0.5F);
  EXPECT_EQ(w.obstacles[7].found, 1);
  EXPECT_EQ(w.blue[0].found, 0);
  EXPECT_EQ(f.frame(250 * kMs).blue[3].found, 1);
  EXPECT_EQ(f.frame(251 * kMs).blue[3].found, 0);
}

TEST(Perception, VelocityIsTheSlopeOfTheFit) {
  PerceptualFilter f(config::PerceptionConfig{});
  for (int i = 0; i < 10; ++i) {
    auto d = frame(i * 33 * kMs);
    d.yellow[0] = {1000.0F + 0.5F * 33.0F * static_cast<float>(i), 300, 0, 1, 2, 1};  // robot 2, 500 mm/s in x
    d.yellow_count = 1;
    f.add(d);
  }
  const auto w = f.frame(9 * 33 * kMs);
  EXPECT_NEAR(w.yellow[2].vx, 500, 1);
  EXPECT_NEAR(w.yellow[2].vy, 0, 1);
}

TEST(Perception, TwoCamerasSeeingOneRobotAtOnceAreMerged) {
  PerceptualFilter f(config::PerceptionConfig{});
  auto [a, b] = two_views(0, {100, 100, 0, 1, 1, 1}, {110, 100, 0, 1, 1, 1});
  f.add(a);
  f.add(b);
  EXPECT_FLOAT_EQ(f.frame(0).blue[1].x, 105);
  // A third camera's view counts as much as each of the others: the mean of the three.
  auto c = a;
  c.camera = 2;
  c.blue[0].x = 120;
  f.add(c);
  EXPECT_FLOAT_EQ(f.frame(0).blue[1].x, 110);
  // Their orientations are averaged too, on the circle: 3.1 and -3.1 rad are 0.08 apart, and their
  // mean is pi, not 0. A view without an orientation does not count towards it.
  PerceptualFilter g(config::PerceptionConfig{});
  a.blue[0].theta = 3.1F;
  b.blue[0].theta = -3.1F;
  c.blue[0].theta = 0;
  c.blue[0].has_theta = 0;
  g.add(a);
  g.add(c);
  g.add(b);
  EXPECT_NEAR(std::fabs(g.frame(0).blue[1].theta), std::numbers::pi, 1e-4);
  PerceptualFilter h(config::PerceptionConfig{});
  a.blue[0].theta = 0.2F;
  b.blue[0].theta = 0.4F;
  c.blue[0] = a.blue[0];
  c.blue[0].theta = 0.6F;
  h.add(a);
  h.add(b);
  h.add(c);
  EXPECT_NEAR(h.frame(0).blue[1].theta, 0.4, 1e-5);
}

// Two cameras whose calibrations disagree by 40 mm in x (camera 0 sees everything 20 mm too far
// on, camera 1 20 mm too short), overlapping between x = 1400 and 1600. A robot standing in the
// overlap teaches the filter their offsets; a robot then driving at 500 mm/s from camera 0's part
// into camera 1's is where it is, and as fast, all the way (unaligned, it steps by 20 mm twice,
// and its velocity jumps with each step).
TEST(Perception, CamerasWhoseCalibrationsDisagreeAreAlignedFromWhatTheyBothSee) {
  const auto drive = [](bool align, float& worst_x, float& worst_vx) {
    config::PerceptionConfig cfg;
    cfg.align_cameras = align;
    PerceptualFilter f(cfg);
    worst_x = worst_vx = 0;
    for (int i = 0; i < 360; ++i) {  // 6 s at 60 Hz
      const std::int64_t t = i * 16'666'667LL;
      const float x = i < 120 ? -1 : 500.0F + 500.0F * static_cast<float>(i - 120) / 60.0F;  // from 2 s on
      for (std::uint32_t camera = 0; camera < 2; ++camera) {
        auto d = frame(t);
        d.camera = camera;
        const float error = camera == 0 ? 20.0F : -20.0F;
        d.yellow[d.yellow_count++] = {1500 + error, 700, 0, 1, 1, 1};  // standing in the overlap
        if (x >= 0 && (camera == 0 ? x < 1600 : x > 1400)) d.blue[d.blue_count++] = {x + error, 300, 0, 1, 2, 1};
        f.add(d);
      }
      if (x < 0 || i < 130) continue;
      const auto w = f.frame(t);
      worst_x = std::max(worst_x, std::fabs(w.blue[2].x - x));
      worst_vx = std::max(worst_vx, std::fabs(w.blue[2].vx - 500));
      EXPECT_NEAR(w.yellow[1].x, 1500, align ? 1.0 : 0.01);  // seen by both: the mean, either way
    }
    return f.camera_offsets();
  };
  float worst_x = 0;
  float worst_vx = 0;
  const auto offsets = drive(true, worst_x, worst_vx);
  EXPECT_NEAR(offsets[0].x, 20, 1);
  EXPECT_NEAR(offsets[1].x, -20, 1);
  EXPECT_NEAR(offsets[0].y, 0, 0.01);
  EXPECT_GT(offsets[1].pairs, 300U);
  EXPECT_LT(worst_x, 2.0F);
  EXPECT_LT(worst_vx, 10.0F);
  const auto none = drive(false, worst_x, worst_vx);
  EXPECT_EQ(none[1].pairs, 0U);
  EXPECT_GT(worst_x, 19.0F);
  EXPECT_GT(worst_vx, 100.0F);
}

// What is said of the offsets: each camera's, and a warning once for each camera far off the
// cameras' mean, but only once it has been learnt from enough views.
TEST(Perception, CamerasFarOffTheOthersAreSaidOnceTheirOffsetIsLearnt) {
  CameraOffsets offsets{};
  EXPECT_EQ(describe_camera_offsets(offsets), "") << "one camera, or none overlapping";
  offsets[0] = {-8, 3, 400};
  offsets[2] = {40.4F, -2, 90};
  EXPECT_EQ(describe_camera_offsets(offsets), "camera 0 -8/+3 mm from 400 views, camera 2 +40/-2 mm from 90 views "
                                              "(x/y, learnt from what two cameras see at once; taken off their views)");
  std::uint32_t said = 0;
  const std::uint32_t cameras = 0b0111;  // three cameras send
  EXPECT_TRUE(camera_offset_news(offsets, said, cameras).empty()) << "camera 2: too few views yet; camera 0: near enough";
  offsets[2].pairs = kSettledPairs;
  const auto lines = camera_offset_news(offsets, said, cameras);
  ASSERT_EQ(lines.size(), 1U);
  EXPECT_EQ(lines[0], "camera 2's calibration is 40 mm off the cameras' mean (x +40, y -2 mm, from 100 views seen by "
                      "two cameras at once): calibrate it again; meanwhile the offset is taken off its views (a shift "
                      "only: a camera turned against the others stays off away from where they overlap)");
  EXPECT_EQ(said, 1U << 2);
  EXPECT_TRUE(camera_offset_news(offsets, said, cameras).empty()) << "said once";
}

// Of only two cameras, each is half their difference off their mean, so both would be "off": they
// are said as one pair that disagrees, since which of the two is off cannot be told.
TEST(Perception, TwoCamerasFarApartAreSaidAsAPairThatDisagrees) {
  CameraOffsets offsets{};
  offsets[1] = {-35, 4, 180};
  offsets[3] = {35, -4, 180};
  std::uint32_t said = 0;
  const auto lines = camera_offset_news(offsets, said, 0b1010);
  ASSERT_EQ(lines.size(), 1U);
  EXPECT_EQ(lines[0], "cameras 1 and 3 disagree by 70 mm where they overlap (camera 3 sees an object x +70, y -8 mm "
                      "from where camera 1 sees it, from 180 views seen by both at once): calibrate one of them again; "
                      "with two cameras it cannot be told which is off, so meanwhile half the difference is taken off "
                      "each one's views (a shift only: a camera turned against the other stays off away from where "
                      "they overlap)");
  EXPECT_EQ(said, 0b1010U);
  EXPECT_TRUE(camera_offset_news(offsets, said, 0b1010).empty()) << "said once";
  // The same two far off among three cameras are two cameras off the mean of three.
  said = 0;
  offsets[0] = {0, 0, 180};
  EXPECT_EQ(camera_offset_news(offsets, said, 0b1011).size(), 2U);
}

// A turning robot's rate is the slope of the line through its orientations over the velocity
// window, as its velocity is. From one sample to the next it would be the orientation's noise
// times the frame rate: here, noise of +-0.01 rad at 30 Hz would make 1 rad/s read 0.4 or 1.6.
// Turning through pi, it still turns the way it does.
TEST(Perception, ATurnRateIsFittedOverTheWindowAndUnwrappedThroughPi) {
  PerceptualFilter f(config::PerceptionConfig{});
  float worst = 0;
  for (int i = 0; i < 60; ++i) {
    auto d = frame(i * 33 * kMs);
    const double truth = 2.5 + 1.0 * 0.033 * i + (i % 2 == 0 ? 0.01 : -0.01);  // 1 rad/s, from 2.5 rad on
    d.blue[0] = {1000, 300, behaviours::wrap_angle(static_cast<float>(truth)), 1, 5, 1};
    d.blue_count = 1;
    f.add(d);
    if (i >= 6) worst = std::max(worst, std::fabs(f.frame(i * 33 * kMs).blue[5].omega - 1.0F));
  }
  EXPECT_LT(worst, 0.15F);
  // The same the other way, and a robot that does not turn, whose orientation jitters across pi.
  PerceptualFilter g(config::PerceptionConfig{});
  for (int i = 0; i < 12; ++i) {
    auto d = frame(i * 33 * kMs);
    d.blue[0] = {1000, 300, behaviours::wrap_angle(static_cast<float>(-2.9 - 0.033 * 2.0 * i)), 1, 5, 1};
    d.yellow[0] = {2000, 300, i % 2 == 0 ? 3.13F : -3.13F, 1, 5, 1};
    d.blue_count = d.yellow_count = 1;
    g.add(d);
  }
  const auto w = g.frame(11 * 33 * kMs);
  EXPECT_NEAR(w.blue[5].omega, -2.0, 0.01);
  EXPECT_NEAR(w.yellow[5].omega, 0, 0.1);
}

// Two views of one instant a metre apart are not one robot (two robots wearing one pattern): the
// robot is where the view nearer its track says, not halfway between them; when there is no track
// to go by, the more confident view stands (the first of equals). (The cameras are not aligned
// here: the views a few cm apart would teach the filter camera 1's offset.)
TEST(Perception, ViewsOfOneInstantTooFarApartAreNotAveragedIntoAPlaceWhereNeitherIs) {
  config::PerceptionConfig unaligned;
  unaligned.align_cameras = false;
  PerceptualFilter f(unaligned);
  std::int64_t t = 0;
  const auto see = [&](std::uint32_t camera, float x) {
    auto d = frame(t);
    d.camera = camera;
    d.blue[0] = {x, 300, 0, 1, 5, 1};
    d.blue_count = 1;
    f.add(d);
  };
  see(0, 1000);  // the first instant: the first view stands
  see(1, 2000);
  EXPECT_FLOAT_EQ(f.frame(t).blue[5].x, 1000);
  EXPECT_EQ(f.doubled().count, 1U);  // and it is counted, for the warning that says so
  EXPECT_EQ(f.doubled().seen, DoubledViews::bit(DoubledViews::blue, 5));
  EXPECT_FLOAT_EQ(f.doubled().apart_mm[DoubledViews::index(DoubledViews::blue, 5)], 1000);
  for (int i = 0; i < 3; ++i) {  // the track, standing at x = 1000
    t += 33 * kMs;
    see(0, 1000);
  }
  t += 33 * kMs;
  see(0, 2000);  // the impostor first, then the robot
  see(1, 1004);
  auto w = f.frame(t);
  EXPECT_FLOAT_EQ(w.blue[5].x, 1004);
  EXPECT_NEAR(w.blue[5].vx, 0, 50);
  t += 33 * kMs;
  see(0, 1002);  // the robot first, then the impostor
  see(1, 2000);
  w = f.frame(t);
  EXPECT_FLOAT_EQ(w.blue[5].x, 1002);
  // Views a few cm apart, as overlapping cameras give, are still one.
  t += 33 * kMs;
  see(0, 1000);
  see(1, 1100);
  EXPECT_FLOAT_EQ(f.frame(t).blue[5].x, 1050);
  EXPECT_EQ(f.doubled().count, 3U) << "two more doubled instants, not this one";
  // Nearer where it was, but farther than it can have gone since: no better than the first.
  t += 33 * kMs;
  see(0, 3000);
  see(1, 1700);
  EXPECT_FLOAT_EQ(f.frame(t).blue[5].x, 3000);
  // No track yet: a poor fit (a false pattern) seen first gives way to a confident view, in any
  // order of the cameras; once tracked, nearness decides, however confident the impostor.
  for (const bool poor_first : {true, false}) {
    PerceptualFilter g(config::PerceptionConfig{});
    auto [a, b] = two_views(0, {1000, 300, 0.5F, 0.4F, 6, 1}, {2500, -400, -1.0F, 0.9F, 6, 1});
    g.add(poor_first ? a : b);
    g.add(poor_first ? b : a);
    EXPECT_FLOAT_EQ(g.frame(0).blue[6].x, 2500) << poor_first;
    EXPECT_FLOAT_EQ(g.frame(0).blue[6].theta, -1.0F) << poor_first;
    a.capture_ns = b.capture_ns = 33 * kMs;
    a.blue[0] = {2505, -400, -1.0F, 0.4F, 6, 1};
    b.blue[0] = {1000, 300, 0.5F, 1.0F, 6, 1};
    g.add(a);
    g.add(b);
    EXPECT_FLOAT_EQ(g.frame(33 * kMs).blue[6].x, 2505) << poor_first;
  }
}

// Each object seen in two places is said once, with how far apart its views were (the ball's
// distance not known here: not said).
TEST(Perception, ObjectsSeenInTwoPlacesAreEachSaidOnce) {
  std::uint64_t said = 0;
  std::array<float, DoubledViews::kObjects> apart{};
  apart[DoubledViews::index(DoubledViews::yellow, 15)] = 1234;
  apart[DoubledViews::index(DoubledViews::obstacle, 0)] = 400;
  const std::uint64_t seen = DoubledViews::bit(DoubledViews::yellow, 15) | DoubledViews::bit(DoubledViews::ball, 0);
  const auto lines = doubled_news(seen, apart.data(), said);
  ASSERT_EQ(lines.size(), 2U);
  EXPECT_EQ(lines[0], "the ball seen in two places at once: something on or near the field looks like a ball to a "
                      "camera; the view nearer where it was is taken (at first sight, the more confident)");
  EXPECT_EQ(lines[1], "yellow robot 15 seen in two places at once (1.23 m apart): do two robots wear its pattern? "
                      "The view nearer where it was is taken (at first sight, the more confident)");
  EXPECT_EQ(said, seen);
  EXPECT_TRUE(doubled_news(seen, apart.data(), said).empty()) << "said once";
  const auto more = doubled_news(seen | DoubledViews::bit(DoubledViews::obstacle, 0), apart.data(), said);
  ASSERT_EQ(more.size(), 1U);
  EXPECT_EQ(more[0], "obstacle 0 seen in two places at once (0.40 m apart): the view nearer where it was is taken "
                     "(at first sight, the more confident)");
  EXPECT_NE(DoubledViews::bit(DoubledViews::blue, 15), DoubledViews::bit(DoubledViews::yellow, 0));
  EXPECT_EQ(DoubledViews::bit(DoubledViews::obstacle, 15), std::uint64_t{1} << 48);
}

// A camera whose frames come later than the others' (its own delay is longer) says where the
// robot was, not where it is: a view older than the newest sample is left out.
TEST(Perception, AViewOlderThanTheNewestSampleIsLeftOut) {
  PerceptualFilter f(config::PerceptionConfig{});
  for (int i = 0; i < 4; ++i) {
    auto a = frame(i * 33 * kMs);
    a.blue[0] = {1000.0F + 0.5F * 33.0F * static_cast<float>(i), 100, 0, 1, 1, 1};  // 500 mm/s
    a.blue_count = 1;
    f.add(a);
  }
  auto late = frame(3 * 33 * kMs - 5 * kMs);  // captured 5 ms before the newest, arriving after it
  late.camera = 1;
  late.blue[0] = {1000.0F + 0.5F * 94.0F, 100, 0, 1, 1, 1};
  late.blue_count = 1;
  f.add(late);
  const auto w = f.frame(3 * 33 * kMs);
  EXPECT_FLOAT_EQ(w.blue[1].x, 1049.5F);
  EXPECT_NEAR(w.blue[1].vx, 500, 1);
}

// Cameras that are not synchronised capture one frame a little apart: their two views of a robot
// are one sample, not a velocity of 10 mm in 200 us (50 m/s).
TEST(Perception, CamerasCapturingAFractionOfAMillisecondApartAreOneSample) {
  PerceptualFilter f(config::PerceptionConfig{});
  for (int i = 0; i < 4; ++i) {
    auto a = frame(i * 33 * kMs);
    a.blue[0] = {100, 100, 0, 1, 1, 1};  // standing still
    a.blue_count = 1;
    auto b = a;
    b.camera = 1;
    b.capture_ns += 200'000;
    b.blue[0].x = 110;
    f.add(a);
    f.add(b);
  }
  const auto w = f.frame(3 * 33 * kMs + 200'000);
  EXPECT_FLOAT_EQ(w.blue[1].x, 105);
  EXPECT_NEAR(w.blue[1].vx, 0, 1);
  // A millisecond apart they are two samples.
  PerceptualFilter g(config::PerceptionConfig{});
  auto a = frame(0);
  a.blue[0] = {100, 100, 0, 1, 1, 1};
  a.blue_count = 1;
  auto b = a;
  b.capture_ns = kMs;
  b.blue[0].x = 101;
  g.add(a);
  g.add(b);
  EXPECT_NEAR(g.frame(kMs).blue[1].vx, 1000, 1);  // 1 mm in 1 ms
}

TEST(Perception, AnOccludedBallIsHeldForTheHoldTime) {
  config::PerceptionConfig cfg;
  cfg.lost_timeout_us = 100'000;
  cfg.ball_hold_us = 500'000;
  PerceptualFilter f(cfg);
  f.add(frame(0, 800, 400));
  EXPECT_EQ(f.frame(10 * kMs).ball.occluded, 0);
  const auto held = f.frame(300 * kMs);
  EXPECT_EQ(held.ball.found, 1);
  EXPECT_EQ(held.ball.occluded, 1);
  EXPECT_FLOAT_EQ(held.ball.x, 800);
  EXPECT_FLOAT_EQ(held.ball.vx, 0);
  EXPECT_EQ(f.frame(501 * kMs).ball.found, 0);
}

TEST(Perception, ABallPutBackByHandStartsANewTrack) {
  PerceptualFilter f(config::PerceptionConfig{});
  for (int i = 0; i < 5; ++i) f.add(frame(i * 33 * kMs, 1000.0F + 10.0F * static_cast<float>(i), 500));
  f.add(frame(5 * 33 * kMs, 200, 1200));  // 1.3 m in 33 ms: no ball is that fast
  const auto w = f.frame(5 * 33 * kMs);
  EXPECT_FLOAT_EQ(w.ball.x, 200);
  EXPECT_FLOAT_EQ(w.ball.vx, 0);  // one sample: no velocity yet
  // A robot put down elsewhere, and turned, has no turn rate from where it was picked up.
  PerceptualFilter g(config::PerceptionConfig{});
  for (int i = 0; i < 6; ++i) {
    auto d = frame(i * 33 * kMs);
    d.blue[0] = {i < 5 ? 1000.0F : 2000.0F, 300, i < 5 ? 0.0F : 1.5F, 1, 2, 1};  // 1 m in 33 ms
    d.blue_count = 1;
    g.add(d);
  }
  const auto r = g.frame(5 * 33 * kMs);
  EXPECT_FLOAT_EQ(r.blue[2].x, 2000);
  EXPECT_FLOAT_EQ(r.blue[2].vx, 0);
  EXPECT_FLOAT_EQ(r.blue[2].omega, 0);
}

// Of several balls seen at once, the one nearest the tracked ball is the ball while it is tracked
// or held; once it is lost, where it was no longer counts, and the most confident is taken.
TEST(Perception, ABallLostPastItsHoldIsTakenAgainByConfidenceNotByWhereItWas) {
  config::PerceptionConfig cfg;
  cfg.lost_timeout_us = 250'000;
  cfg.ball_hold_us = 500'000;
  const auto two_balls = [](std::int64_t t) {
    auto d = frame(t);
    d.balls[0] = {1100, 500, 0, 0.3F, 0, 0};  // near where the ball was, not confident (a shirt)
    d.balls[1] = {2500, 1200, 0, 0.9F, 0, 0};
    d.ball_count = 2;
    return d;
  };
  PerceptualFilter held(cfg);
  held.add(frame(0, 1000, 500));
  held.add(two_balls(400 * kMs));  // within the hold
  EXPECT_FLOAT_EQ(held.frame(400 * kMs).ball.x, 1100);
  PerceptualFilter lost(cfg);
  lost.add(frame(0, 1000, 500));
  lost.add(two_balls(2000 * kMs));
  EXPECT_FLOAT_EQ(lost.frame(2000 * kMs).ball.x, 2500);
}

// An object lost and seen again has a new track: no velocity or turn rate from the line through
// the samples before the gap (here, a robot that stood at x = 1000 and is seen 300 mm on, turned,
// after 0.6 s out of sight: that line would say 418 mm/s, and 0.79 rad/s from the turn).
TEST(Perception, AnObjectSeenAgainAfterItWasLostIsFittedOnlyToWhatIsSeenSince) {
  config::PerceptionConfig cfg;
  cfg.lost_timeout_us = 250'000;
  cfg.ball_hold_us = 500'000;
  PerceptualFilter f(cfg);
  std::int64_t t = 0;
  const auto see = [&](float x, float theta, float ball_x) {
    auto d = frame(t, ball_x, 500);
    d.blue[0] = {x, 300, theta, 1, 4, 1};
    d.blue_count = 1;
    f.add(d);
  };
  for (int i = 0; i < 6; ++i, t += 33 * kMs) see(1000, 0, 1500);
  t += 600 * kMs;
  see(1300, 0.5F, 1800);
  auto w = f.frame(t);
  ASSERT_EQ(w.blue[4].found, 1);
  EXPECT_FLOAT_EQ(w.blue[4].x, 1300);
  EXPECT_FLOAT_EQ(w.blue[4].vx, 0);  // one sample since: no velocity yet
  EXPECT_FLOAT_EQ(w.blue[4].omega, 0);
  EXPECT_FLOAT_EQ(w.ball.vx, 0);
  // From the second sample on it moves as it is seen to.
  t += 33 * kMs;
  see(1300.0F + 0.4F * 33.0F, 0.5F, 1800);
  w = f.frame(t);
  EXPECT_NEAR(w.blue[4].vx, 400, 1);
  EXPECT_FLOAT_EQ(w.blue[4].omega, 0);
  EXPECT_NEAR(w.ball.vx, 0, 1);
  // Out of sight for less than the timeout the track goes on: the line spans the gap.
  PerceptualFilter g(cfg);
  t = 0;
  for (int i = 0; i < 4; ++i, t += 33 * kMs) {
    auto d = frame(t);
    d.blue[0] = {1000.0F + 0.5F * static_cast<float>(t / kMs), 300, 0, 1, 4, 1};  // 500 mm/s
    d.blue_count = 1;
    g.add(d);
  }
  t += 200 * kMs;
  auto d = frame(t);
  d.blue[0] = {1000.0F + 0.5F * static_cast<float>(t / kMs), 300, 0, 1, 4, 1};
  d.blue_count = 1;
  g.add(d);
  EXPECT_NEAR(g.frame(t).blue[4].vx, 500, 1);
}

}  // namespace
}  // namespace archangel::drivers
