// The controller cycle (safe stop on stale vision) and command sequencing (thesis 3.2.3).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/parse.hpp>
#include <archangel/drivers/command_generators.hpp>
#include <archangel/rt/controller.hpp>
#include <archangel/rt/sequencer.hpp>

#include "tables.hpp"

namespace archangel::rt {
namespace {

constexpr std::int64_t kMs = 1'000'000;

using test::table_of;

// Two robots going to (2000, 760), on a 200 ms vision timeout.
struct TwoRobots {
  behaviours::Table table = table_of(
      R"(<behaviour name="g"><applicability value="1"/><execute><goto><absolute_position x="2000" y="760"/></goto></execute></behaviour>)");
  config::RobotKindConfig kind;
  drivers::KindCommandGenerator gen{kind};
  Controller c{table, 200 * kMs};
  shm::WorldFrame f;
  TwoRobots() {
    behaviours::RobotContext ctx;
    behaviours::set_field(config::FieldConfig{}, ctx);
    behaviours::set_kind(kind, ctx);
    for (std::uint32_t id = 0; id < 2; ++id) {
      ctx.id = id;
      c.add_robot("r" + std::to_string(id), ctx, behaviours::motion_params(kind, config::FieldConfig{}), gen);
    }
    f.blue[0] = {1, 0, 0, 0, 500, 760, 0, 0, 0, 0};
    f.blue[1] = {1, 0, 0, 1, 500, 300, 0, 0, 0, 0};
  }
};

TEST(Controller, StaleOrMissingVisionStopsEveryRobot) {
  TwoRobots t;
  Controller& c = t.c;
  auto out = c.cycle(nullptr, 10 * kMs);
  EXPECT_TRUE(out.stale);
  EXPECT_EQ(c.robot(0).command.kind, shm::CommandKind::stop);
  t.f.capture_time_ns = 100 * kMs;
  out = c.cycle(&t.f, 150 * kMs);
  EXPECT_FALSE(out.stale);
  EXPECT_EQ(out.frame_age_ns, 50 * kMs);
  EXPECT_EQ(c.robot(0).command.kind, shm::CommandKind::velocity);
  EXPECT_GT(c.robot(0).command.vx, 0);
  out = c.cycle(&t.f, 301 * kMs);  // the same frame, now 201 ms old
  EXPECT_TRUE(out.stale);
  EXPECT_EQ(c.robot(0).command.kind, shm::CommandKind::stop);
  EXPECT_EQ(c.robot(1).command.kind, shm::CommandKind::stop);
  EXPECT_EQ(c.robot(1).command.robot, 1);
  EXPECT_EQ(c.robot(1).command.sequence, 3u);
  EXPECT_EQ(c.stale_cycles(), 2u);
}

// Each robot's path-planner searches are counted where any thread can read them (status, bench-loop):
// one for a blocked way, none more while nothing moves, one more when the obstacle moves.
TEST(Controller, CountsEachRobotsPathReplans) {
  TwoRobots t;
  Controller& c = t.c;
  t.f.obstacles[0] = {1, 0, 0, 0, 1250, 760, 0, 0, 0, 0};  // on robot 0's straight way to (2000, 760)
  t.f.capture_time_ns = 10 * kMs;
  (void)c.cycle(&t.f, 10 * kMs);
  EXPECT_EQ(c.robot(0).replans.load(), 1u);
  EXPECT_EQ(c.robot(0).replans.load(), c.robot(0).planner.replans());
  t.f.capture_time_ns = 20 * kMs;
  (void)c.cycle(&t.f, 20 * kMs);
  EXPECT_EQ(c.robot(0).replans.load(), 1u);
  t.f.obstacles[0].y = 700;
  t.f.capture_time_ns = 30 * kMs;
  (void)c.cycle(&t.f, 30 * kMs);
  EXPECT_EQ(c.robot(0).replans.load(), 2u);
  EXPECT_EQ(c.robot(1).replans.load(), c.robot(1).planner.replans());
}

bool finite(const shm::Command& c) {
  return std::isfinite(c.vx) && std::isfinite(c.vy) && std::isfinite(c.omega) && std::isfinite(c.kick_speed);
}

// A frame is untrusted: a found object with a NaN, an infinity or an absurd number is taken as not
// seen (the frame itself is left as it is), and counted; the others are used as ever.
TEST(Controller, ImplausibleObjectsAreTakenAsNotSeenAndCounted) {
  TwoRobots t;
  t.f.capture_time_ns = 100 * kMs;
  t.f.blue[0].x = std::numeric_limits<float>::quiet_NaN();
  t.f.obstacles[0] = {1, 0, 0, 0, 1000, 760, 0, std::numeric_limits<float>::infinity(), 0, 0};
  t.f.obstacles[1] = {0, 0, 0, 1, std::numeric_limits<float>::quiet_NaN(), 0, 0, 0, 0, 0};  // not found: ignored
  t.f.yellow[5] = {1, 0, 0, 5, 2e6F, 700, 0, 0, 0, 0};  // 2 km away
  const auto out = t.c.cycle(&t.f, 110 * kMs);
  EXPECT_FALSE(out.stale);
  EXPECT_EQ(t.c.implausible_objects(), 3u);
  EXPECT_TRUE(std::isnan(t.f.blue[0].x));  // the caller's frame is not touched
  EXPECT_EQ(t.c.robot(0).decision.self_found, 0);  // it cannot see itself: it holds
  EXPECT_TRUE(finite(t.c.robot(0).command));
  EXPECT_EQ(t.c.robot(0).command.vx, 0);
  EXPECT_EQ(t.c.robot(1).decision.self_found, 1);  // the other one drives on
  EXPECT_GT(t.c.robot(1).command.vx, 0);
  EXPECT_TRUE(finite(t.c.robot(1).command));
  t.f.blue[0].x = 500;
  t.f.obstacles[0].vx = 0;
  t.f.yellow[5].x = 2500;
  (void)t.c.cycle(&t.f, 120 * kMs);
  EXPECT_EQ(t.c.implausible_objects(), 3u);
  EXPECT_GT(t.c.robot(0).command.vx, 0);
}

// A vision clock that is wrong must not keep robots driving on a frame that never ages: a frame
// dated more than the vision timeout after the cycle is refused like a stale one.
TEST(Controller, AFrameDatedAfterItsCycleIsRefused) {
  TwoRobots t;
  t.f.capture_time_ns = 1000 * kMs;
  auto out = t.c.cycle(&t.f, 500 * kMs);
  EXPECT_TRUE(out.stale);
  EXPECT_EQ(t.c.future_frames(), 1u);
  EXPECT_EQ(t.c.robot(0).command.kind, shm::CommandKind::stop);
  out = t.c.cycle(&t.f, 850 * kMs);  // 150 ms early: within the timeout, taken as just captured
  EXPECT_FALSE(out.stale);
  EXPECT_EQ(out.frame_age_ns, -150 * kMs);
  EXPECT_EQ(t.c.robot(0).command.kind, shm::CommandKind::velocity);
  EXPECT_EQ(t.c.future_frames(), 1u);
  t.f.capture_time_ns = std::numeric_limits<std::int64_t>::min();  // older than anything: no overflow
  out = t.c.cycle(&t.f, 900 * kMs);
  EXPECT_TRUE(out.stale);
  EXPECT_EQ(out.frame_age_ns, std::numeric_limits<std::int64_t>::max());
  t.f.capture_time_ns = std::numeric_limits<std::int64_t>::max();
  EXPECT_TRUE(t.c.cycle(&t.f, 950 * kMs).stale);
  EXPECT_EQ(t.c.future_frames(), 2u);
}

// Replay uses a recording's capture times as cycle times; a recording can go back in time. The
// controller's clock does not: an earlier time (or one below zero) is taken as the last one.
TEST(Controller, TheCycleClockNeverRunsBackwards) {
  TwoRobots t;
  t.f.capture_time_ns = 100 * kMs;
  (void)t.c.cycle(&t.f, 100 * kMs);
  EXPECT_EQ(t.c.robot(0).command.created_ns, 100 * kMs);
  t.f.capture_time_ns = 40 * kMs;
  const auto out = t.c.cycle(&t.f, 40 * kMs);
  EXPECT_EQ(t.c.robot(0).command.created_ns, 100 * kMs);
  EXPECT_EQ(out.frame_age_ns, 60 * kMs);
  TwoRobots u;
  u.f.capture_time_ns = std::numeric_limits<std::int64_t>::min();
  (void)u.c.cycle(&u.f, std::numeric_limits<std::int64_t>::min());
  EXPECT_EQ(u.c.robot(0).command.created_ns, 0);
}

shm::Command cmd(std::uint64_t seq, std::uint32_t duration_us = 0) {
  shm::Command c;
  c.kind = shm::CommandKind::velocity;
  c.sequence = seq;
  c.duration_us = duration_us;
  return c;
}

// A reload: the set offered from another thread is swapped in by the next cycle, before any robot
// steps; every robot starts it afresh; the replaced set comes back to be freed, and only then may
// the next one be offered. The first set was the caller's (not owned): what comes back owns none.
TEST(Controller, AnOfferedBehaviourSetIsSwappedInAtTheNextCycle) {
  TwoRobots t;
  Controller& c = t.c;
  t.f.capture_time_ns = 10 * kMs;
  (void)c.cycle(&t.f, 10 * kMs);
  EXPECT_GT(c.robot(0).decision.intent.x, 1999.0F);
  const auto swap_to = [&](float x) {
    auto table = std::make_unique<behaviours::Table>(table_of(
        R"(<behaviour name="h"><applicability value="1"/><execute><goto><absolute_position x=")" + std::to_string(x) +
        R"(" y="300"/></goto></execute></behaviour>)"));
    auto swap = std::make_unique<BehaviourSwap>();
    for (std::size_t i = 0; i < c.robot_count(); ++i) {
      behaviours::RobotContext ctx = c.robot(i).context;
      ctx.root = behaviours::kNoIndex;
      swap->contexts.push_back(ctx);
      swap->engines.emplace_back(*table);
    }
    swap->table = std::move(table);
    return swap;
  };
  auto wrong = swap_to(100);
  wrong->engines.pop_back();
  EXPECT_FALSE(c.offer(wrong)) << "one engine state per robot";
  EXPECT_TRUE(wrong) << "kept by the caller";

  auto first = swap_to(100);
  const behaviours::Table* incoming = first->table.get();
  ASSERT_TRUE(c.offer(first));
  EXPECT_FALSE(first);
  auto again = swap_to(700);
  EXPECT_FALSE(c.offer(again)) << "one at a time";
  EXPECT_EQ(c.generation(), 0u);
  EXPECT_EQ(c.retired(), nullptr) << "not swapped before a cycle";
  t.f.capture_time_ns = 20 * kMs;
  (void)c.cycle(&t.f, 20 * kMs);
  EXPECT_EQ(c.generation(), 1u);
  EXPECT_EQ(&c.table(), incoming);
  for (std::size_t i = 0; i < c.robot_count(); ++i) {
    EXPECT_FLOAT_EQ(c.robot(i).decision.intent.x, 100.0F) << i;
    EXPECT_EQ(c.robot(i).engine.cycles(), 1u) << i << ": a fresh engine state";
    EXPECT_EQ(c.robot(i).command.sequence, 2u) << i << ": the command sequence goes on";
  }
  EXPECT_FALSE(c.offer(again)) << "not before the replaced set is taken back";
  auto old = c.retired();
  ASSERT_TRUE(old);
  EXPECT_EQ(old->table, nullptr) << "the first table was the caller's";
  EXPECT_EQ(old->engines.size(), 2u);
  EXPECT_EQ(old->engines[0].cycles(), 1u) << "the replaced state, as it was";
  ASSERT_TRUE(c.offer(again));
  t.f.capture_time_ns = 30 * kMs;
  (void)c.cycle(&t.f, 30 * kMs);
  EXPECT_EQ(c.generation(), 2u);
  EXPECT_FLOAT_EQ(c.robot(1).decision.intent.x, 700.0F);
  old = c.retired();
  ASSERT_TRUE(old);
  EXPECT_EQ(old->table.get(), incoming) << "the swapped-in table comes back to be freed";
  EXPECT_EQ(c.retired(), nullptr);
}

TEST(Sequencer, ADurationHoldsBackTheNextCommand) {
  CommandSequencer s({0, 500 * kMs, 1000 * kMs});
  shm::Command out;
  s.push(cmd(1, 150'000), 0);  // a kick: 150 ms
  ASSERT_TRUE(s.next(0, out));
  EXPECT_EQ(out.sequence, 1u);
  s.push(cmd(2), 20 * kMs);
  EXPECT_FALSE(s.next(20 * kMs, out));
  EXPECT_FALSE(s.next(149 * kMs, out));
  ASSERT_TRUE(s.next(150 * kMs, out));
  EXPECT_EQ(out.sequence, 2u);
}

TEST(Sequencer, LatestOnlyKeepsTheNewestWhileAQueueKeepsTheOrder) {
  CommandSequencer latest({0, 500 * kMs, 1000 * kMs});
  shm::Command out;
  latest.push(cmd(1, 100'000), 0);
  ASSERT_TRUE(latest.next(0, out));
  for (std::uint64_t i = 2; i <= 5; ++i) latest.push(cmd(i), static_cast<std::int64_t>(i) * kMs);
  ASSERT_TRUE(latest.next(100 * kMs, out));
  EXPECT_EQ(out.sequence, 5u);
  EXPECT_EQ(latest.stats().replaced, 3u);

  CommandSequencer queue({3, 500 * kMs, 1000 * kMs});
  queue.push(cmd(1, 100'000), 0);
  ASSERT_TRUE(queue.next(0, out));
  for (std::uint64_t i = 2; i <= 5; ++i) queue.push(cmd(i), static_cast<std::int64_t>(i) * kMs);
  for (std::uint64_t want : {3u, 4u, 5u}) {  // 2 was dropped: the oldest of a full queue goes
    ASSERT_TRUE(queue.next(200 * kMs, out));
    EXPECT_EQ(out.sequence, want);
  }
  EXPECT_EQ(queue.stats().replaced, 1u);
}

TEST(Sequencer, KeepAliveThenStopWhenTheControllerFallsSilent) {
  CommandSequencer s({0, 500 * kMs, 1000 * kMs});
  shm::Command out;
  s.push(cmd(1), 0);
  ASSERT_TRUE(s.next(0, out));
  EXPECT_FALSE(s.next(400 * kMs, out));
  ASSERT_TRUE(s.next(500 * kMs, out));
  EXPECT_EQ(out.kind, shm::CommandKind::keep_alive);
  EXPECT_FALSE(s.next(600 * kMs, out));
  ASSERT_TRUE(s.next(1000 * kMs, out));
  EXPECT_EQ(out.kind, shm::CommandKind::stop);
  EXPECT_FALSE(s.next(2000 * kMs, out));  // stopped stays quiet
  EXPECT_EQ(s.stats().starvation_stops, 1u);
  EXPECT_EQ(s.stats().keep_alives, 1u);
}

TEST(CommandGenerators, KicksAreBurstsWithoutAKickerAndKicksWithOne) {
  config::RobotKindConfig lego;
  drivers::KindCommandGenerator g(lego);
  behaviours::Intent in;
  in.kick = behaviours::KickType::forward;
  shm::Command c;
  g.generate(in, {}, c);
  EXPECT_EQ(c.vx, lego.max_speed);
  EXPECT_EQ(c.duration_us, lego.kick_duration_us);
  EXPECT_EQ(c.kick, shm::KickCommand::none);
  in.kick = behaviours::KickType::reverse;
  g.generate(in, {}, c);
  EXPECT_EQ(c.vx, -lego.max_speed);
  config::RobotKindConfig ssl;
  ssl.kicker = true;
  ssl.kick_speed = 4000;
  drivers::KindCommandGenerator k(ssl);
  in.kick = behaviours::KickType::forward;
  in.motion = behaviours::Intent::Motion::go_to;  // a kick while driving: the drive is the author's
  behaviours::MotionOutput m;
  m.vx = 300;
  m.vy = 40;
  k.generate(in, m, c);
  EXPECT_EQ(c.kick, shm::KickCommand::flat);
  EXPECT_EQ(c.kick_speed, 4000);
  EXPECT_EQ(c.vx, 300);
  EXPECT_EQ(c.vy, 40);
  EXPECT_EQ(c.duration_us, 0u);
}

// The thesis's sets kick from a state that drives nowhere (kickForward's "kick"), written for
// robots whose kick is a burst. A kicker fires only with the ball at it, so such a robot stood
// beside the ball with its kicker armed (goal scoring in the simulator with the grSim kind of
// config/control-pc.xml: 0 goals in 120 s); it drives ahead onto the ball. Backing up and the spin
// kicks are not the kicker's: they are bursts, as for any robot.
TEST(CommandGenerators, AKickerRobotDrivesOntoTheBallAndBacksUpAndSpinsAsOthersDo) {
  config::RobotKindConfig ssl;
  ssl.kicker = true;
  ssl.kick_speed = 4000;
  ssl.max_speed = 2000;
  ssl.max_omega = 6;
  drivers::KindCommandGenerator k(ssl);
  behaviours::Intent in;  // holds
  in.kick = behaviours::KickType::straight;
  behaviours::MotionOutput m;
  m.omega = 0.5F;
  shm::Command c;
  k.generate(in, m, c);
  EXPECT_EQ(c.kick, shm::KickCommand::flat);
  EXPECT_EQ(c.kick_speed, 4000);
  EXPECT_EQ(c.vx, 2000);
  EXPECT_EQ(c.vy, 0);
  EXPECT_EQ(c.omega, 0);
  EXPECT_EQ(c.duration_us, 0u) << "decided again next cycle: it drives on only while it kicks";
  in.kick = behaviours::KickType::reverse;
  k.generate(in, m, c);
  EXPECT_EQ(c.kick, shm::KickCommand::none);
  EXPECT_EQ(c.kick_speed, 0);
  EXPECT_EQ(c.vx, -2000);
  EXPECT_EQ(c.duration_us, ssl.kick_duration_us);
  in.kick = behaviours::KickType::spin_right;
  in.motion = behaviours::Intent::Motion::go_to;
  m.vx = 500;
  k.generate(in, m, c);
  EXPECT_EQ(c.kick, shm::KickCommand::none);
  EXPECT_EQ(c.vx, 0) << "holonomic: on the spot";
  EXPECT_EQ(c.omega, -6);
  EXPECT_EQ(c.duration_us, ssl.kick_duration_us);
}

TEST(CommandGenerators, SpinKicksAreOnTheSpotOrAsTightATurnAsTheDriveAllows) {
  config::RobotKindConfig lego;
  lego.max_omega = 4;
  drivers::KindCommandGenerator g(lego);
  behaviours::Intent in;
  in.kick = behaviours::KickType::spin_left;
  shm::Command c;
  g.generate(in, {}, c);
  EXPECT_EQ(c.vx, 0);
  EXPECT_EQ(c.omega, 4);
  EXPECT_EQ(c.duration_us, lego.kick_duration_us);
  config::RobotKindConfig tank;
  tank.drive = config::Drive::differential;
  tank.max_speed = 500;
  tank.max_omega = 3;
  tank.min_turn_radius = 120;
  drivers::KindCommandGenerator t(tank);
  t.generate(in, {}, c);
  EXPECT_FLOAT_EQ(c.vx, 360);  // 3 rad/s on a 120 mm radius
  EXPECT_EQ(c.omega, 3);
  in.kick = behaviours::KickType::spin_right;
  tank.min_turn_radius = 200;  // 3 rad/s would need 600 mm/s: the speed is the limit
  drivers::KindCommandGenerator wide(tank);
  wide.generate(in, {}, c);
  EXPECT_EQ(c.vx, 500);
  EXPECT_FLOAT_EQ(c.omega, -2.5F);
  EXPECT_GT(c.motor[1], 0) << "both tracks ahead: a turn, not a spin on the spot";
  EXPECT_GT(c.motor[0], c.motor[1]) << "clockwise: the left track faster than the right";
}

TEST(CommandGenerators, MotorLevelsForOmniWheelsAndTracks) {
  config::RobotKindConfig lego;
  drivers::KindCommandGenerator g(lego);
  behaviours::MotionOutput m;
  m.vx = 1000;  // full speed ahead
  shm::Command c;
  g.generate({}, m, c);
  EXPECT_EQ(c.motor[0], -5);  // -sin(45 deg) * 7
  EXPECT_EQ(c.motor[1], -5);
  EXPECT_EQ(c.motor[2], 5);
  EXPECT_EQ(c.motor[3], 5);
  config::RobotKindConfig tank;
  tank.drive = config::Drive::differential;
  drivers::KindCommandGenerator t(tank);
  m.vx = 500;
  m.omega = 0;
  t.generate({}, m, c);
  EXPECT_EQ(c.motor[0], c.motor[1]);
  EXPECT_GT(c.motor[0], 0);
}

}  // namespace
}  // namespace archangel::rt
