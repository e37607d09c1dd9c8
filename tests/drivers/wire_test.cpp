// `archangel sim --serve`'s placements and robot status: what a grSim_Replacement and the SSL
// simulation protocol's SimulatorCommand decode to, and the served world carrying them out, seen in
// the SSL-Vision datagrams it sends and heard in what it answers (real UDP on 127.0.0.1).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include <archangel/config/system.hpp>
#include <archangel/drivers/sim/wire.hpp>
#include <archangel/drivers/ssl_vision.hpp>
#include <archangel/rt/clock.hpp>

#include "grsim_packet.pb.h"
#include "ssl_simulation_control.pb.h"
#include "test_paths.hpp"
#include "udp_peer.hpp"

namespace archangel::drivers {
namespace {

std::span<const unsigned char> bytes_of(const std::string& s) {
  return {reinterpret_cast<const unsigned char*>(s.data()), s.size()};
}

grsim::grSim_RobotReplacement* place(grsim::grSim_Packet& p, std::uint32_t id, bool yellow, double x, double y,
                                     double dir) {
  auto* r = p.mutable_replacement()->add_robots();
  r->set_id(id);
  r->set_yellowteam(yellow);
  r->set_x(x);
  r->set_y(y);
  r->set_dir(dir);
  return r;
}

// A grSim command for robot `id` of the blue team: standing, a flat kick at `kick` m/s.
grsim::grSim_Packet command(std::uint32_t id, float kick = 0) {
  grsim::grSim_Packet p;
  p.mutable_commands()->set_timestamp(0);
  p.mutable_commands()->set_isteamyellow(false);
  auto* c = p.mutable_commands()->add_robot_commands();
  c->set_id(id);
  c->set_kickspeedx(kick);
  c->set_kickspeedz(0);
  c->set_veltangent(0);
  c->set_velnormal(0);
  c->set_velangular(0);
  c->set_spinner(false);
  c->set_wheelsspeed(false);
  return p;
}

sslsim::TeleportRobot* teleport(sslsim::SimulatorCommand& p, std::uint32_t id, sslsim::Team team) {
  auto* t = p.mutable_control()->add_teleport_robot();
  t->mutable_id()->set_id(id);
  t->mutable_id()->set_team(team);
  return t;
}

// A replacement decodes to its placements in mm and rad: the ball's coordinates only where given
// (its velocity kept finite), each robot's with `dir` turned from degrees, `turnon` false marked.
// A position that is not a number, or beyond a kilometre, stays NaN for the simulator to refuse.
TEST(GrSimReplacement, DecodesEachPlacementInMillimetresAndRadians) {
  grsim::grSim_Packet p;
  p.mutable_replacement()->mutable_ball()->set_x(0.25);
  p.mutable_replacement()->mutable_ball()->set_vy(1e300);
  place(p, 3, true, -1.5, 0.5, 90);
  place(p, 1, false, std::numeric_limits<double>::quiet_NaN(), 1e300, 540)->set_turnon(false);
  place(p, 2, false, 0, 0, std::numeric_limits<double>::infinity())->set_turnon(true);
  std::array<sim::WireCommand, 1> out{};
  sim::WireCommands got;
  std::string why;
  ASSERT_TRUE(sim::decode_grsim_packet(bytes_of(p.SerializeAsString()), out, got, why)) << why;
  EXPECT_EQ(got.count, 0U);
  ASSERT_TRUE(got.replacement);
  const sim::WirePlacements& placed = got.placed;
  ASSERT_TRUE(placed.ball.given);
  ASSERT_TRUE(placed.ball.x.has_value());
  EXPECT_FLOAT_EQ(*placed.ball.x, 250);
  EXPECT_FALSE(placed.ball.y.has_value()) << "not given: the ball keeps its own";
  EXPECT_FALSE(placed.ball.vx.has_value());
  EXPECT_FALSE(placed.ball.safely) << "grSim's replacement has no teleport_safely";
  ASSERT_TRUE(placed.ball.vy.has_value());
  EXPECT_FLOAT_EQ(*placed.ball.vy, 100'000) << "100 m/s at most";
  ASSERT_EQ(placed.robot_count, 3U);
  EXPECT_EQ(placed.robots[0].team, shm::Team::yellow);
  EXPECT_EQ(placed.robots[0].id, 3U);
  EXPECT_FLOAT_EQ(placed.robots[0].x.value_or(0), -1500);
  EXPECT_FLOAT_EQ(placed.robots[0].y.value_or(0), 500);
  EXPECT_NEAR(placed.robots[0].theta.value_or(0), std::numbers::pi / 2, 1e-6);
  EXPECT_EQ(placed.robots[0].vx, 0.0F) << "grSim puts a robot at rest";
  EXPECT_FALSE(placed.robots[0].turn_off);
  EXPECT_TRUE(std::isnan(placed.robots[1].x.value_or(0)));
  EXPECT_TRUE(std::isnan(placed.robots[1].y.value_or(0)));
  EXPECT_NEAR(std::fabs(placed.robots[1].theta.value_or(0)), std::numbers::pi, 1e-6) << "540 degrees: half a turn";
  EXPECT_TRUE(placed.robots[1].turn_off);
  EXPECT_TRUE(std::isnan(placed.robots[2].theta.value_or(0)));
  EXPECT_FALSE(placed.robots[2].turn_off);

  // No replacement: nothing placed.
  ASSERT_TRUE(sim::decode_grsim_packet(bytes_of(command(0).SerializeAsString()), out, got, why)) << why;
  EXPECT_FALSE(got.replacement);
  EXPECT_FALSE(got.placed.ball.given);
  EXPECT_EQ(got.placed.robot_count, 0U);
}

// A SimulatorCommand decodes to its teleports: each coordinate of the ball and of a robot only where
// given, a robot's team as named (none for UNKNOWN), its orientation wrapped, its velocity kept
// finite, `present` false marked; what is not simulated (a speed, a configuration) is told apart.
// One without a teleported robot's required id is not a SimulatorCommand.
TEST(SslSimControl, DecodesEachTeleport) {
  sslsim::SimulatorCommand p;
  p.mutable_control()->mutable_teleport_ball()->set_y(-0.4F);
  p.mutable_control()->mutable_teleport_ball()->set_vx(2.0F);
  p.mutable_control()->mutable_teleport_ball()->set_teleport_safely(true);
  auto* striker = teleport(p, 2, sslsim::BLUE);
  striker->set_x(0.5F);
  striker->set_orientation(7.0F);
  striker->set_v_x(std::numeric_limits<float>::infinity());
  striker->set_v_angular(1.5F);
  teleport(p, 4, sslsim::YELLOW)->set_present(false);
  teleport(p, 1, sslsim::UNKNOWN);
  p.mutable_control()->set_simulation_speed(2);
  sim::WireControl got;
  std::string why;
  ASSERT_TRUE(sim::decode_ssl_sim_command(bytes_of(p.SerializeAsString()), got, why)) << why;
  EXPECT_TRUE(got.simulation_speed);
  EXPECT_FALSE(got.config);
  const sim::WirePlacements& placed = got.placed;
  ASSERT_TRUE(placed.ball.given);
  EXPECT_FALSE(placed.ball.x.has_value());
  EXPECT_FLOAT_EQ(placed.ball.y.value_or(0), -400);
  EXPECT_FLOAT_EQ(placed.ball.vx.value_or(0), 2000);
  EXPECT_TRUE(placed.ball.safely);
  ASSERT_EQ(placed.robot_count, 3U);
  EXPECT_EQ(placed.robots[0].team, shm::Team::blue);
  EXPECT_EQ(placed.robots[0].id, 2U);
  EXPECT_FLOAT_EQ(placed.robots[0].x.value_or(0), 500);
  EXPECT_FALSE(placed.robots[0].y.has_value()) << "not given: the robot keeps its own";
  EXPECT_NEAR(placed.robots[0].theta.value_or(0), 7.0 - 2 * std::numbers::pi, 1e-5);
  EXPECT_EQ(placed.robots[0].vx, 0.0F) << "not a number: 0";
  EXPECT_FLOAT_EQ(placed.robots[0].omega, 1.5F);
  EXPECT_EQ(placed.robots[1].team, shm::Team::yellow);
  EXPECT_TRUE(placed.robots[1].turn_off);
  EXPECT_FALSE(placed.robots[2].team.has_value());

  sslsim::SimulatorCommand config;
  config.mutable_config();
  ASSERT_TRUE(sim::decode_ssl_sim_command(bytes_of(config.SerializeAsString()), got, why)) << why;
  EXPECT_TRUE(got.config);
  EXPECT_FALSE(got.placed.ball.given);

  sslsim::SimulatorCommand no_id;
  no_id.mutable_control()->add_teleport_robot()->set_x(1);
  EXPECT_FALSE(sim::decode_ssl_sim_command(bytes_of(no_id.SerializePartialAsString()), got, why));
  EXPECT_NE(why.find("not a SimulatorCommand ("), std::string::npos) << why;
}

// The latest of each object in the SSL-Vision datagrams a served world sends, in the behaviour frame.
struct Seen {
  RawObject ball;
  RawObject striker;
  bool ball_seen = false;
  bool striker_seen = false;
};

// The served goal-scoring world (its striker of the ssl kind) on a thread, its vision to a peer of
// the test and read back into the behaviour frame (`flip`: as a daemon with <vision flip="true">);
// `commands` and `control` are its ports (control: 0 for none).
class ServedWorld {
 public:
  explicit ServedWorld(bool with_control = false, std::uint16_t status_port = 0, bool flip = false)
      : decoder_(VisionTransform{2740, 1520, 1, flip}) {
    config::Diagnostics diags;
    auto cfg = config::load_config(test::source_dir() + "/config/challenges/goal_scoring_ssl.xml", diags);
    if (!cfg) throw std::runtime_error("config/challenges/goal_scoring_ssl.xml does not load");
    cfg_ = std::move(*cfg);
    sim::WireOptions options;
    options.vision = UdpEndpoint{"127.0.0.1", vision_.port(), "0.0.0.0"};
    options.commands_port = 0;
    options.status_port = status_port;
    options.ssl_port = 0;
    options.control_port = with_control ? test::UdpPeer().port() : 0;  // probed free
    control_port_ = options.control_port;
    options.flip = flip;
    options.seconds = 30;
    options.listening = [this](std::uint16_t port) { commands_port_ = port; };
    options.should_stop = [this] { return done_.load(); };
    world_ = std::thread([this, options] {
      try {
        (void)sim::serve_challenge(cfg_, options, stats_);
      } catch (const std::exception& e) {
        failure_ = e.what();
      }
      started_ = true;
    });
    while (commands_port_.load() == 0 && !started_.load()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ServedWorld(const ServedWorld&) = delete;
  ServedWorld& operator=(const ServedWorld&) = delete;
  ~ServedWorld() { stop(); }

  // Ends the run; what went wrong, if anything did.
  std::string stop() {
    done_ = true;
    if (world_.joinable()) world_.join();
    return failure_;
  }
  [[nodiscard]] const config::SystemConfig& cfg() const { return cfg_; }
  [[nodiscard]] const sim::WireStats& stats() const { return stats_; }
  [[nodiscard]] std::uint16_t commands_port() const { return commands_port_; }
  [[nodiscard]] std::uint16_t control_port() const { return control_port_; }
  [[nodiscard]] float half_length() const { return cfg_.field.length / 2; }
  [[nodiscard]] float half_width() const { return cfg_.field.width / 2; }

  // Reads the world's vision for `ms`: each object as last seen.
  void watch(int ms) {
    const std::int64_t until = rt::monotonic_ns() + static_cast<std::int64_t>(ms) * 1'000'000;
    while (rt::monotonic_ns() < until) {
      const auto datagram = vision_.receive(50);
      if (!datagram) continue;
      RawDetection d;
      if (decoder_.decode(datagram->data(), datagram->size(), rt::monotonic_ns(), d) != SslDecoder::Result::detection) {
        continue;
      }
      if (d.ball_count > 0) {
        seen.ball = d.balls[0];
        seen.ball_seen = true;
      }
      for (std::uint8_t k = 0; k < d.blue_count; ++k) {
        if (d.blue[k].id == cfg_.robots[0].id) {
          seen.striker = d.blue[k];
          seen.striker_seen = true;
        }
      }
    }
  }
  // Reads the world's vision anew: after what was in flight (150 ms), each object as last seen in
  // `ms` more.
  void watch_anew(int ms) {
    watch(150);
    seen = Seen{};
    watch(ms);
  }
  Seen seen;

  // A SimulatorCommand to the control port, and its answer (none: none in 2 s, or not a
  // SimulatorResponse).
  std::optional<sslsim::SimulatorResponse> control(const sslsim::SimulatorCommand& c) {
    control_peer_.send_to(control_port_, c.SerializeAsString());
    const auto answer = control_peer_.receive(2000);
    sslsim::SimulatorResponse r;
    if (!answer || !r.ParseFromString(*answer)) return std::nullopt;
    return r;
  }

 private:
  test::UdpPeer control_peer_;
  config::SystemConfig cfg_;
  test::UdpPeer vision_;
  SslDecoder decoder_;  // into the behaviour frame, as a daemon configured to match
  std::atomic<std::uint16_t> commands_port_{0};
  std::uint16_t control_port_ = 0;
  std::atomic<bool> done_{false};
  std::atomic<bool> started_{false};
  sim::WireStats stats_;
  std::string failure_;
  std::thread world_;
};

// The served goal-scoring world carries a replacement out: the ball where it says (its y kept, as
// grSim keeps what a replacement leaves out), the striker there at rest and turned as it says (its
// last command dropped: it stands until the next), both seen so by the vision the world sends. A
// robot that is not on the field and a point off the field are refused and counted.
TEST(GrSimReplacement, TheServedWorldPutsTheBallAndARobotWhereTheReplacementSays) {
  ServedWorld world;
  ASSERT_NE(world.commands_port(), 0) << world.stop();
  ASSERT_EQ(world.cfg().field.length, 2740);
  ASSERT_EQ(world.cfg().field.width, 1520);
  const std::uint32_t striker = world.cfg().robots[0].id;
  world.watch(400);
  ASSERT_TRUE(world.seen.ball_seen && world.seen.striker_seen) << "the world's vision before the replacement";
  const float ball_y = world.seen.ball.y;
  EXPECT_GT(std::hypot(world.seen.striker.x - 500, world.seen.striker.y - 1100), 300) << "not already there";

  // Drive the striker first: the replacement in the same packet drops the command.
  grsim::grSim_Packet p = command(striker);
  p.mutable_commands()->mutable_robot_commands(0)->set_veltangent(1.0F);
  p.mutable_commands()->mutable_robot_commands(0)->set_velangular(2.0F);
  p.mutable_replacement()->mutable_ball()->set_x(0.3);
  place(p, striker, false, (500 - world.half_length()) / 1000.0F, (1100 - world.half_width()) / 1000.0F, 90);
  place(p, 9, false, 0, 0, 0);          // no such robot
  place(p, striker, false, 0, 50.0, 0);  // 50 m off: off the field (the one before stands)
  test::UdpPeer control;
  control.send_to(world.commands_port(), p.SerializeAsString());
  world.watch(800);
  ASSERT_EQ(world.stop(), "");

  const sim::WireStats& stats = world.stats();
  EXPECT_EQ(stats.replacements, 1U) << stats.summary();
  EXPECT_EQ(stats.placements_refused, 2U) << stats.summary();
  EXPECT_EQ(stats.robot_commands, 1U) << stats.summary();
  EXPECT_NE(stats.summary().find(", 1 replacements (2 placements refused), "), std::string::npos) << stats.summary();
  EXPECT_NEAR(world.seen.ball.x, 300 + world.half_length(), 25) << "the ball where the replacement says";
  EXPECT_NEAR(world.seen.ball.y, ball_y, 25) << "and its y kept";
  EXPECT_NEAR(world.seen.striker.x, 500, 25) << "the striker stands where it was put: its command was dropped";
  EXPECT_NEAR(world.seen.striker.y, 1100, 25);
  EXPECT_NEAR(world.seen.striker.theta, std::numbers::pi / 2, 0.1);
}

// `--flip`: the served world's vision turned half round, so that a daemon with <vision flip="true">
// sees the striker where the challenge starts it, facing the goal it attacks; and a replacement,
// in that vision frame, lands where that daemon would see it.
TEST(GrSimReplacement, AFlippedWorldIsSeenAndPlacedInTheTurnedFrame) {
  ServedWorld world(false, 0, true);
  ASSERT_NE(world.commands_port(), 0) << world.stop();
  const auto& start = world.cfg().robots[0];
  world.watch(300);
  ASSERT_TRUE(world.seen.striker_seen);
  EXPECT_NEAR(world.seen.striker.x, start.start.x, 25) << "un-flipped by the daemon's decoder";
  EXPECT_NEAR(world.seen.striker.y, start.start.y, 25);
  EXPECT_NEAR(world.seen.striker.theta, start.start_orientation, 0.1);

  grsim::grSim_Packet p = command(start.id);
  place(p, start.id, false, 0.5, 0.2, 0);  // in SSL-Vision's frame: +x is the behaviour frame's -x
  p.mutable_replacement()->mutable_ball()->set_x(-0.4);
  test::UdpPeer control;
  control.send_to(world.commands_port(), p.SerializeAsString());
  world.watch(500);
  ASSERT_EQ(world.stop(), "");
  EXPECT_EQ(world.stats().placements_refused, 0U) << world.stats().summary();
  EXPECT_NEAR(world.seen.striker.x, world.half_length() - 500, 25);
  EXPECT_NEAR(world.seen.striker.y, world.half_width() - 200, 25);
  EXPECT_NEAR(std::fabs(world.seen.striker.theta), std::numbers::pi, 0.1) << "facing the vision frame's +x";
  EXPECT_NEAR(world.seen.ball.x, world.half_length() + 400, 25);
}

// A served robot that kicks says so in grSim's robot status, as grSim does, so that the daemon
// counts its kicks: the ball put at the striker's kicker (a replacement), a flat kick commanded,
// and the status that follows says `flat_kick` for it, once.
TEST(GrSimReplacement, AServedRobotThatKicksSaysSoInItsStatus) {
  test::UdpPeer status;  // the blue team's status port, on the commands' address
  ServedWorld world(false, status.port());
  ASSERT_NE(world.commands_port(), 0) << world.stop();
  const auto& cfg = world.cfg();
  const auto kind = std::find_if(cfg.kinds.begin(), cfg.kinds.end(),
                                 [&](const config::RobotKindConfig& k) { return k.name == cfg.robots[0].kind; });
  ASSERT_NE(kind, cfg.kinds.end());
  ASSERT_TRUE(kind->kicker);
  const std::uint32_t striker = cfg.robots[0].id;

  // The striker at the centre facing +x, the ball just in front of it, at rest.
  grsim::grSim_Packet put = command(striker);
  place(put, striker, false, 0, 0, 0);
  auto* ball = put.mutable_replacement()->mutable_ball();
  ball->set_x((kind->radius + cfg.field.ball_radius + 5) / 1000.0F);
  ball->set_y(0);
  ball->set_vx(0);
  ball->set_vy(0);
  test::UdpPeer control;
  control.send_to(world.commands_port(), put.SerializeAsString());
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  control.send_to(world.commands_port(), command(striker, 3.0F).SerializeAsString());

  int flat_kicks = 0;
  int statuses = 0;
  const std::int64_t until = rt::monotonic_ns() + 1'000'000'000;
  while (rt::monotonic_ns() < until) {
    const auto datagram = status.receive(50);
    if (!datagram) continue;
    grsim::Robots_Status st;
    ASSERT_TRUE(st.ParseFromString(*datagram));
    ++statuses;
    for (const auto& r : st.robots_status()) {
      if (r.robot_id() == static_cast<std::int32_t>(striker) && r.flat_kick()) ++flat_kicks;
      EXPECT_FALSE(r.chip_kick());
    }
  }
  ASSERT_EQ(world.stop(), "");
  EXPECT_EQ(flat_kicks, 1) << statuses << " statuses; " << world.stats().summary();
  EXPECT_GE(statuses, 2) << "the ball at the kicker, then the kick";
}

// The SSL simulation protocol's teleports on the served world's control port: the ball and the
// striker put where the SimulatorCommand says (what it leaves out kept), seen so by the vision;
// each datagram answered from that port with a SimulatorResponse that names what was refused (a
// robot not on the field, a simulation speed), and garbage answered as malformed.
TEST(SslSimControl, TheServedWorldTeleportsAndAnswersWhatItRefused) {
  ServedWorld world(true);
  ASSERT_NE(world.commands_port(), 0) << world.stop();
  const std::uint32_t striker = world.cfg().robots[0].id;
  world.watch(300);
  ASSERT_TRUE(world.seen.ball_seen && world.seen.striker_seen);
  const float ball_x = world.seen.ball.x;

  sslsim::SimulatorCommand p;
  p.mutable_control()->mutable_teleport_ball()->set_y(0.4F);
  auto* t = teleport(p, striker, sslsim::BLUE);
  t->set_x((600 - world.half_length()) / 1000.0F);
  t->set_y((400 - world.half_width()) / 1000.0F);
  t->set_orientation(-std::numbers::pi_v<float> / 2);
  teleport(p, 7, sslsim::YELLOW)->set_x(0);
  p.mutable_control()->set_simulation_speed(2);
  test::UdpPeer control;
  control.send_to(world.control_port(), p.SerializeAsString());
  const auto answer = control.receive(2000);
  ASSERT_TRUE(answer.has_value()) << "answered";
  EXPECT_EQ(control.from_port(), world.control_port()) << "from the control port";
  sslsim::SimulatorResponse r;
  ASSERT_TRUE(r.ParseFromString(*answer));
  ASSERT_EQ(r.errors_size(), 2) << r.DebugString();
  EXPECT_EQ(r.errors(0).code(), "INVALID_ROBOT_ID");
  EXPECT_EQ(r.errors(0).message(), "robot 7 of team yellow is not on the field");
  EXPECT_EQ(r.errors(1).code(), "UNSUPPORTED_SIMULATION_SPEED");
  control.send_to(world.control_port(), std::string("\x0a\x03\x12\x01\x08", 5));  // a teleport without its id
  const auto malformed = control.receive(2000);
  ASSERT_TRUE(malformed.has_value());
  ASSERT_TRUE(r.ParseFromString(*malformed));
  ASSERT_EQ(r.errors_size(), 1);
  EXPECT_EQ(r.errors(0).code(), "MALFORMED_COMMAND");
  world.watch(600);
  ASSERT_EQ(world.stop(), "");

  const sim::WireStats& stats = world.stats();
  EXPECT_NE(stats.summary().find("; simulator control: 2 datagrams (1 malformed), 2 teleports (1 refused), 2 answers "
                                 "sent"),
            std::string::npos)
      << stats.summary();
  EXPECT_NEAR(world.seen.ball.x, ball_x, 25) << "its x kept";
  EXPECT_NEAR(world.seen.ball.y, 400 + world.half_width(), 25);
  EXPECT_NEAR(world.seen.striker.x, 600, 25);
  EXPECT_NEAR(world.seen.striker.y, 400, 25);
  EXPECT_NEAR(world.seen.striker.theta, -std::numbers::pi / 2, 0.1);
}

// A robot taken off the field (grSim's `turnon` false) is seen by no camera and touches nothing:
// the ball put where it stands stays there, not pushed out of it. A teleport with `present` true
// puts it back where it says, seen again.
TEST(SslSimControl, ARobotTakenOffTheFieldIsNotThereUntilItIsPutBack) {
  ServedWorld world(true);
  ASSERT_NE(world.commands_port(), 0) << world.stop();
  const std::uint32_t striker = world.cfg().robots[0].id;
  world.watch(300);
  ASSERT_TRUE(world.seen.striker_seen);
  const RawObject was = world.seen.striker;
  const float vx = (was.x - world.half_length()) / 1000.0F;  // in the vision frame, m
  const float vy = (was.y - world.half_width()) / 1000.0F;

  grsim::grSim_Packet off;
  place(off, striker, false, vx, vy, 0)->set_turnon(false);
  auto* ball = off.mutable_replacement()->mutable_ball();
  ball->set_x(vx);
  ball->set_y(vy);
  ball->set_vx(0);
  ball->set_vy(0);
  test::UdpPeer control;
  control.send_to(world.commands_port(), off.SerializeAsString());
  world.watch_anew(500);
  EXPECT_FALSE(world.seen.striker_seen) << "off the field";
  ASSERT_TRUE(world.seen.ball_seen);
  EXPECT_NEAR(world.seen.ball.x, was.x, 25) << "the ball where the striker stood, not pushed off it";
  EXPECT_NEAR(world.seen.ball.y, was.y, 25);

  sslsim::SimulatorCommand back;
  auto* t = teleport(back, striker, sslsim::BLUE);
  t->set_x((600 - world.half_length()) / 1000.0F);
  t->set_y((400 - world.half_width()) / 1000.0F);
  t->set_present(true);
  const auto answer = world.control(back);
  ASSERT_TRUE(answer.has_value()) << "answered";
  EXPECT_EQ(answer->errors_size(), 0) << answer->DebugString();
  world.watch_anew(400);
  ASSERT_EQ(world.stop(), "");
  ASSERT_TRUE(world.seen.striker_seen) << "put back";
  EXPECT_NEAR(world.seen.striker.x, 600, 25);
  EXPECT_NEAR(world.seen.striker.y, 400, 25);
  const sim::WireStats& stats = world.stats();
  EXPECT_EQ(stats.replacements, 1U) << stats.summary();
  EXPECT_EQ(stats.placements_refused, 0U) << stats.summary();
  EXPECT_EQ(stats.teleports, 1U) << stats.summary();
  EXPECT_EQ(stats.teleports_refused, 0U) << stats.summary();
}

// A ball teleported safely (`teleport_safely`) onto the striker: the striker is moved straight out
// of its way, just clear of it, and the ball stays where it was put. Without it the striker would
// stand there and push the ball off its spot.
TEST(SslSimControl, ABallTeleportedSafelyMovesTheRobotThereOutOfItsWay) {
  ServedWorld world(true);
  ASSERT_NE(world.commands_port(), 0) << world.stop();
  const auto& cfg = world.cfg();
  const auto kind = std::find_if(cfg.kinds.begin(), cfg.kinds.end(),
                                 [&](const config::RobotKindConfig& k) { return k.name == cfg.robots[0].kind; });
  ASSERT_NE(kind, cfg.kinds.end());
  world.watch(300);
  ASSERT_TRUE(world.seen.striker_seen);
  const RawObject was = world.seen.striker;
  // A little off the striker's centre, so that it is moved away from the ball along that line.
  const float bx = was.x + 20;
  const float by = was.y;

  sslsim::SimulatorCommand p;
  auto* ball = p.mutable_control()->mutable_teleport_ball();
  ball->set_x((bx - world.half_length()) / 1000.0F);
  ball->set_y((by - world.half_width()) / 1000.0F);
  ball->set_vx(0);
  ball->set_vy(0);
  ball->set_teleport_safely(true);
  const auto answer = world.control(p);
  ASSERT_TRUE(answer.has_value()) << "answered";
  EXPECT_EQ(answer->errors_size(), 0) << answer->DebugString();
  world.watch_anew(400);
  ASSERT_EQ(world.stop(), "");
  ASSERT_TRUE(world.seen.ball_seen && world.seen.striker_seen);
  EXPECT_NEAR(world.seen.ball.x, bx, 25) << "the ball where it was put";
  EXPECT_NEAR(world.seen.ball.y, by, 25);
  const float apart = std::hypot(world.seen.striker.x - bx, world.seen.striker.y - by);
  EXPECT_NEAR(apart, kind->radius + cfg.field.ball_radius + 10, 25) << "the striker just clear of the ball";
  EXPECT_LT(world.seen.striker.x, bx) << "moved straight away from it";
  EXPECT_EQ(world.stats().teleports, 1U) << world.stats().summary();
}

}  // namespace
}  // namespace archangel::drivers
