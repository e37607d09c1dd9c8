// Robot links: wire encoders against the protocols' numbers, and the transports against real
// parts (UDP on 127.0.0.1, a pty pair for serial links), missing devices and write errors.
#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <numeric>
#include <thread>
#include <vector>

#include <archangel/drivers/links.hpp>
#include <archangel/drivers/sim/wire.hpp>
#include <archangel/drivers/udp.hpp>
#include <archangel/rt/clock.hpp>
#include <archangel/rt/sender.hpp>

#include "alloc_counter.hpp"
#include "udp_peer.hpp"
#include "grsim_packet.pb.h"
#include "ssl_simulation_robot_control.pb.h"

namespace archangel::drivers {
namespace {

shm::Command velocity(float vx, float vy, float omega) {
  shm::Command c;
  c.kind = shm::CommandKind::velocity;
  c.vx = vx;
  c.vy = vy;
  c.omega = omega;
  c.sequence = 7;
  c.created_ns = 2'500'000'000;
  return c;
}

// ---- grSim -----------------------------------------------------------------------------------------

// The encoder wrote the same bytes protobuf itself would write for the message it parsed into `p`.
void expect_what_protobuf_writes(const google::protobuf::MessageLite& p, const unsigned char* bytes, std::size_t n) {
  std::string reference;
  ASSERT_TRUE(p.SerializeToString(&reference));
  EXPECT_EQ(reference, std::string(reinterpret_cast<const char*>(bytes), n));
}

// A UDP link's transport: 100 commands (vx = 0..99 mm/s) written without allocating, each one
// datagram at `rx` that parses as a `Packet` whose forward velocity `forward(p)` gives in m/s.
template <typename Packet, typename Forward>
void expect_a_datagram_per_command(LinkTransport& tx, UdpReceiver& rx, Forward forward) {
  {
    test::CountAllocations counting;
    for (int i = 0; i < 100; ++i) ASSERT_EQ(tx.write(velocity(static_cast<float>(i), 0, 0)), rt::WriteStatus::ok);
  }
  EXPECT_EQ(test::AllocationCounter::count(), 0U);
  test::AllocationCounter::reset();
  for (int i = 0; i < 100; ++i) {
    unsigned char buf[256];
    const auto d = rx.receive(buf, sizeof buf, 1000);
    ASSERT_TRUE(d.ready);
    Packet p;
    ASSERT_TRUE(p.ParseFromArray(buf, static_cast<int>(d.size)));
    EXPECT_FLOAT_EQ(forward(p), static_cast<float>(i) * 1e-3F);
  }
}

TEST(GrSim, EncodesABodyFrameCommandThatProtobufParses) {
  shm::Command c = velocity(800, -250, 1.5F);
  c.kick = shm::KickCommand::flat;
  c.kick_speed = 4000;
  c.dribble = 1;
  std::array<unsigned char, kGrSimPacketMax> buf{};
  const std::size_t n = encode_grsim(c, shm::Team::yellow, 3, buf);
  grsim::grSim_Packet p;
  ASSERT_TRUE(p.ParseFromArray(buf.data(), static_cast<int>(n)));
  ASSERT_TRUE(p.IsInitialized()) << "every required field is present";
  ASSERT_TRUE(p.has_commands());
  EXPECT_TRUE(p.commands().isteamyellow());
  EXPECT_DOUBLE_EQ(p.commands().timestamp(), 2.5);
  ASSERT_EQ(p.commands().robot_commands_size(), 1);
  const auto& r = p.commands().robot_commands(0);
  EXPECT_EQ(r.id(), 3U);
  EXPECT_FLOAT_EQ(r.veltangent(), 0.8F);   // forward, m/s
  EXPECT_FLOAT_EQ(r.velnormal(), -0.25F);  // left, m/s
  EXPECT_FLOAT_EQ(r.velangular(), 1.5F);
  EXPECT_FLOAT_EQ(r.kickspeedx(), 4.0F);
  EXPECT_FLOAT_EQ(r.kickspeedz(), 0.0F);
  EXPECT_TRUE(r.spinner());
  EXPECT_FALSE(r.wheelsspeed());
  expect_what_protobuf_writes(p, buf.data(), n);
}

TEST(GrSim, ChipSplitsTheSpeedAndStopIsAllZero) {
  shm::Command c = velocity(500, 0, 0);
  c.kick = shm::KickCommand::chip;
  c.kick_speed = 2000;
  std::array<unsigned char, kGrSimPacketMax> buf{};
  grsim::grSim_Packet p;
  ASSERT_TRUE(p.ParseFromArray(buf.data(), static_cast<int>(encode_grsim(c, shm::Team::blue, 0, buf))));
  EXPECT_NEAR(p.commands().robot_commands(0).kickspeedx(), 1.4142F, 1e-3);
  EXPECT_NEAR(p.commands().robot_commands(0).kickspeedz(), 1.4142F, 1e-3);
  EXPECT_FALSE(p.commands().isteamyellow());

  c.kind = shm::CommandKind::stop;
  c.dribble = 1;
  ASSERT_TRUE(p.ParseFromArray(buf.data(), static_cast<int>(encode_grsim(c, shm::Team::blue, 15, buf))));
  const auto& r = p.commands().robot_commands(0);
  EXPECT_EQ(r.id(), 15U);
  EXPECT_EQ(r.veltangent(), 0.0F);
  EXPECT_EQ(r.velangular(), 0.0F);
  EXPECT_EQ(r.kickspeedx(), 0.0F);
  EXPECT_FALSE(r.spinner());
}

TEST(GrSim, NonFiniteValuesAreSentAsZero) {
  shm::Command c = velocity(std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(), 1);
  std::array<unsigned char, kGrSimPacketMax> buf{};
  grsim::grSim_Packet p;
  ASSERT_TRUE(p.ParseFromArray(buf.data(), static_cast<int>(encode_grsim(c, shm::Team::blue, 1, buf))));
  EXPECT_EQ(p.commands().robot_commands(0).veltangent(), 0.0F);
  EXPECT_EQ(p.commands().robot_commands(0).velnormal(), 0.0F);
}

TEST(GrSim, TransportSendsOnePacketPerCommandOverUdp) {
  UdpReceiver rx(UdpEndpoint{"127.0.0.1", 0, "0.0.0.0"});
  GrSimTransport tx(UdpEndpoint{"127.0.0.1", rx.port(), "0.0.0.0"}, shm::Team::blue, 4);
  EXPECT_NE(std::string(tx.describe()).find("blue 4"), std::string::npos);
  expect_a_datagram_per_command<grsim::grSim_Packet>(
      tx, rx, [](const grsim::grSim_Packet& p) { return p.commands().robot_commands(0).veltangent(); });
}

// What `archangel sim --serve` takes from a grSim_Packet is what the link meant: the daemon's own
// encoding decodes to its command (mm/s from grSim's m/s; a kick by its type and speed; the
// dribbler), for its team and robot.
TEST(GrSim, TheServedSimulatorTakesWhatTheLinkSent) {
  std::array<unsigned char, kGrSimPacketMax> buf{};
  std::array<sim::WireCommand, 2> out{};
  sim::WireCommands got;
  std::string why;
  shm::Command c = velocity(800, -250, 1.5F);
  c.kick = shm::KickCommand::flat;
  c.kick_speed = 3000;
  c.dribble = 1;
  std::size_t n = encode_grsim(c, shm::Team::yellow, 7, buf);
  ASSERT_TRUE(sim::decode_grsim_packet({buf.data(), n}, out, got, why)) << why;
  ASSERT_EQ(got.count, 1U);
  EXPECT_FALSE(got.replacement);
  EXPECT_EQ(out[0].team, shm::Team::yellow);
  EXPECT_EQ(out[0].id, 7U);
  EXPECT_EQ(out[0].command.kind, shm::CommandKind::velocity);
  EXPECT_NEAR(out[0].command.vx, 800, 1e-3);
  EXPECT_NEAR(out[0].command.vy, -250, 1e-3);
  EXPECT_NEAR(out[0].command.omega, 1.5, 1e-6);
  EXPECT_EQ(out[0].command.kick, shm::KickCommand::flat);
  EXPECT_NEAR(out[0].command.kick_speed, 3000, 1e-2);
  EXPECT_EQ(out[0].command.dribble, 1);
  c.kick = shm::KickCommand::chip;
  n = encode_grsim(c, shm::Team::blue, 2, buf);
  ASSERT_TRUE(sim::decode_grsim_packet({buf.data(), n}, out, got, why)) << why;
  EXPECT_EQ(out[0].team, shm::Team::blue);
  EXPECT_EQ(out[0].command.kick, shm::KickCommand::chip);
  EXPECT_NEAR(out[0].command.kick_speed, 3000, 1e-1) << "the speed, not its forward part";
  shm::Command stop;
  stop.kind = shm::CommandKind::stop;
  n = encode_grsim(stop, shm::Team::blue, 2, buf);
  ASSERT_TRUE(sim::decode_grsim_packet({buf.data(), n}, out, got, why)) << why;
  EXPECT_EQ(out[0].command.vx, 0.0F);
  EXPECT_EQ(out[0].command.kick, shm::KickCommand::none);
}

// The same over the SSL simulation protocol: the link's RobotControl decodes to its command (local
// velocities; a chip by its angle); a global velocity and wheel velocities are marked for the
// simulator (turned into the robot's frame; not simulated).
TEST(SslSim, TheServedSimulatorTakesWhatTheLinkSent) {
  std::array<unsigned char, kSslSimPacketMax> buf{};
  std::array<sim::WireCommand, 2> out{};
  sim::WireCommands got;
  std::string why;
  shm::Command c = velocity(600, 150, -0.5F);
  c.kick = shm::KickCommand::chip;
  c.kick_speed = 2500;
  c.dribble = 1;
  const std::size_t n = encode_ssl_sim(c, 4, buf);
  ASSERT_TRUE(sim::decode_ssl_sim_control({buf.data(), n}, shm::Team::yellow, out, got, why)) << why;
  ASSERT_EQ(got.count, 1U);
  EXPECT_EQ(out[0].team, shm::Team::yellow);
  EXPECT_EQ(out[0].id, 4U);
  EXPECT_NEAR(out[0].command.vx, 600, 1e-3);
  EXPECT_NEAR(out[0].command.vy, 150, 1e-3);
  EXPECT_NEAR(out[0].command.omega, -0.5, 1e-6);
  EXPECT_EQ(out[0].command.kick, shm::KickCommand::chip);
  EXPECT_NEAR(out[0].command.kick_speed, 2500, 1e-2);
  EXPECT_EQ(out[0].command.dribble, 1);
  EXPECT_FALSE(out[0].global);
  sslsim::RobotControl p;
  auto* g = p.add_robot_commands();
  g->set_id(1);
  g->mutable_move_command()->mutable_global_velocity()->set_x(0.5F);
  g->mutable_move_command()->mutable_global_velocity()->set_y(0);
  g->mutable_move_command()->mutable_global_velocity()->set_angular(0);
  auto* w = p.add_robot_commands();
  w->set_id(2);
  auto* wheels = w->mutable_move_command()->mutable_wheel_velocity();
  wheels->set_front_right(1);
  wheels->set_back_right(1);
  wheels->set_back_left(1);
  wheels->set_front_left(1);
  const std::string bytes = p.SerializeAsString();
  ASSERT_TRUE(sim::decode_ssl_sim_control({reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size()},
                                          shm::Team::blue, out, got, why));
  ASSERT_EQ(got.count, 2U);
  EXPECT_TRUE(out[0].global);
  EXPECT_NEAR(out[0].command.vx, 500, 1e-3);
  EXPECT_TRUE(out[1].unsupported);
  EXPECT_EQ(out[1].command.kind, shm::CommandKind::stop);
  const unsigned char junk[] = {0x0a, 0x05, 0x10};
  EXPECT_FALSE(sim::decode_ssl_sim_control({junk, sizeof junk}, shm::Team::blue, out, got, why));
  EXPECT_EQ(why, "not a RobotControl (3 bytes that protobuf does not parse as one with its required fields)");
}

// A datagram that is not a grSim_Packet is refused, said with its size; more robot commands than
// there is room for are all counted; speeds beyond any robot's (or not numbers) stay finite.
TEST(GrSim, TheServedSimulatorRefusesWhatIsNotAPacketAndKeepsEverySpeedFinite) {
  std::array<sim::WireCommand, 2> out{};
  sim::WireCommands got;
  std::string why;
  const unsigned char junk[] = {0x0a, 0x40, 0x01};
  EXPECT_FALSE(sim::decode_grsim_packet({junk, sizeof junk}, out, got, why));
  EXPECT_EQ(why, "not a grSim_Packet (3 bytes that protobuf does not parse as one with its required fields)");
  grsim::grSim_Packet p;
  p.mutable_commands()->set_timestamp(0);
  p.mutable_commands()->set_isteamyellow(false);
  for (std::uint32_t id = 0; id < 3; ++id) {
    auto* r = p.mutable_commands()->add_robot_commands();
    r->set_id(id);
    r->set_kickspeedx(id == 0 ? 3e38F : 0.0F);
    r->set_kickspeedz(0);
    r->set_veltangent(id == 1 ? std::numeric_limits<float>::quiet_NaN() : 3e38F);
    r->set_velnormal(-3e38F);
    r->set_velangular(std::numeric_limits<float>::infinity());
    r->set_spinner(false);
    r->set_wheelsspeed(false);
  }
  p.mutable_replacement()->mutable_ball()->set_x(0);
  const std::string bytes = p.SerializeAsString();
  ASSERT_TRUE(sim::decode_grsim_packet({reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size()}, out, got,
                                       why));
  EXPECT_EQ(got.count, 3U) << "all counted, two kept";
  EXPECT_TRUE(got.replacement);
  EXPECT_EQ(out[0].command.vx, 100'000.0F) << "100 m/s at most";
  EXPECT_EQ(out[0].command.vy, -100'000.0F);
  EXPECT_EQ(out[0].command.omega, 0.0F) << "not a number: 0";
  EXPECT_EQ(out[0].command.kick_speed, 100'000.0F);
  EXPECT_EQ(out[1].command.vx, 0.0F);
}

// ---- SSL simulation protocol ------------------------------------------------------------------------

TEST(SslSim, EncodesALocalVelocityCommandThatProtobufParses) {
  shm::Command c = velocity(800, -250, 1.5F);
  c.kick = shm::KickCommand::flat;
  c.kick_speed = 4000;
  c.dribble = 1;
  std::array<unsigned char, kSslSimPacketMax> buf{};
  const std::size_t n = encode_ssl_sim(c, 3, buf);
  sslsim::RobotControl p;
  ASSERT_TRUE(p.ParseFromArray(buf.data(), static_cast<int>(n)));
  ASSERT_TRUE(p.IsInitialized()) << "every required field is present";
  ASSERT_EQ(p.robot_commands_size(), 1);
  const auto& r = p.robot_commands(0);
  EXPECT_EQ(r.id(), 3U);
  ASSERT_TRUE(r.move_command().has_local_velocity());
  EXPECT_FLOAT_EQ(r.move_command().local_velocity().forward(), 0.8F);  // m/s
  EXPECT_FLOAT_EQ(r.move_command().local_velocity().left(), -0.25F);
  EXPECT_FLOAT_EQ(r.move_command().local_velocity().angular(), 1.5F);
  EXPECT_FLOAT_EQ(r.kick_speed(), 4.0F);
  EXPECT_FLOAT_EQ(r.kick_angle(), 0.0F);  // flat
  EXPECT_FLOAT_EQ(r.dribbler_speed(), kSslSimDribblerRpm);
  expect_what_protobuf_writes(p, buf.data(), n);
}

TEST(SslSim, AChipIsAt45DegreesAndAStopIsAllZero) {
  shm::Command c = velocity(500, 0, 0);
  c.kick = shm::KickCommand::chip;
  c.kick_speed = 2000;
  std::array<unsigned char, kSslSimPacketMax> buf{};
  sslsim::RobotControl p;
  ASSERT_TRUE(p.ParseFromArray(buf.data(), static_cast<int>(encode_ssl_sim(c, 0, buf))));
  EXPECT_FLOAT_EQ(p.robot_commands(0).kick_speed(), 2.0F);
  EXPECT_FLOAT_EQ(p.robot_commands(0).kick_angle(), 45.0F);
  EXPECT_FLOAT_EQ(p.robot_commands(0).dribbler_speed(), 0.0F);

  c.kind = shm::CommandKind::stop;
  c.dribble = 1;
  ASSERT_TRUE(p.ParseFromArray(buf.data(), static_cast<int>(encode_ssl_sim(c, 4'000'000'000U, buf))));
  const auto& r = p.robot_commands(0);
  EXPECT_EQ(r.id(), 4'000'000'000U);  // the largest id varint fits
  EXPECT_EQ(r.move_command().local_velocity().forward(), 0.0F);
  EXPECT_EQ(r.move_command().local_velocity().angular(), 0.0F);
  EXPECT_EQ(r.kick_speed(), 0.0F);
  EXPECT_EQ(r.dribbler_speed(), 0.0F);

  shm::Command bad = velocity(std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(), 1);
  bad.kick = shm::KickCommand::flat;
  bad.kick_speed = -std::numeric_limits<float>::infinity();
  ASSERT_TRUE(p.ParseFromArray(buf.data(), static_cast<int>(encode_ssl_sim(bad, 1, buf))));
  EXPECT_EQ(p.robot_commands(0).move_command().local_velocity().forward(), 0.0F);
  EXPECT_EQ(p.robot_commands(0).move_command().local_velocity().left(), 0.0F);
  EXPECT_EQ(p.robot_commands(0).kick_speed(), 0.0F);
}

TEST(SslSim, TransportSendsOnePacketPerCommandOverUdpWithoutAllocating) {
  UdpReceiver rx(UdpEndpoint{"127.0.0.1", 0, "0.0.0.0"});
  SslSimTransport tx(UdpEndpoint{"127.0.0.1", rx.port(), "0.0.0.0"}, shm::Team::yellow, 5);
  EXPECT_EQ(std::string(tx.describe()), "SSL simulation 127.0.0.1:" + std::to_string(rx.port()) + " yellow 5");
  expect_a_datagram_per_command<sslsim::RobotControl>(tx, rx, [](const sslsim::RobotControl& p) {
    EXPECT_EQ(p.robot_commands(0).id(), 5U);
    return p.robot_commands(0).move_command().local_velocity().forward();
  });
}

// The simulator's answer as protobuf writes it: `errors` SimulatorErrors (the first with `code`
// and `message`), and feedback for robots 1..4, robot 2 with the ball.
std::string an_answer(int errors, const std::string& code = "", const std::string& message = "") {
  sslsim::RobotControlResponse r;
  for (int e = 0; e < errors; ++e) {
    auto* err = r.add_errors();
    err->set_code(e == 0 ? code : "OTHER");
    if (e == 0) err->set_message(message);
  }
  for (std::uint32_t id = 1; id <= 4; ++id) {
    auto* f = r.add_feedback();
    f->set_id(id);
    f->set_dribbler_ball_contact(id == 2);
    if (id == 3) f->set_custom(std::string("\x0a\x03t/x\x12\x01\x00", 8));
  }
  return r.SerializeAsString();
}

SslSimAnswer decode_answer(const std::string& bytes, std::uint32_t id, AnswerDecode& d) {
  SslSimAnswer a;
  d = decode_ssl_sim_answer({reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size()}, id, a);
  return a;
}

TEST(SslSim, ReadsTheSimulatorsAnswerAsProtobufWritesIt) {
  AnswerDecode d;
  SslSimAnswer a = decode_answer(an_answer(2, "UNKNOWN_ROBOT", "no robot 9 on the field"), 2, d);
  ASSERT_EQ(d.error, AnswerError::none) << d.offset;
  EXPECT_EQ(a.errors, 2U);
  EXPECT_EQ(printable(a.code, a.code_size), "UNKNOWN_ROBOT") << "the first error's";
  EXPECT_EQ(printable(a.message, a.message_size), "no robot 9 on the field");
  EXPECT_TRUE(a.feedback);
  EXPECT_TRUE(a.ball_contact);

  a = decode_answer(an_answer(0), 3, d);  // robot 3: feedback with its custom part, no ball
  ASSERT_EQ(d.error, AnswerError::none);
  EXPECT_EQ(a.errors, 0U);
  EXPECT_TRUE(a.feedback);
  EXPECT_FALSE(a.ball_contact);
  a = decode_answer(an_answer(0), 7, d);  // no feedback for robot 7
  ASSERT_EQ(d.error, AnswerError::none);
  EXPECT_FALSE(a.feedback);
  a = decode_answer("", 7, d);  // an empty answer is a valid one
  EXPECT_EQ(d.error, AnswerError::none);

  // Fields the protocol may grow (another number, another wire type) are skipped, as protobuf does;
  // a message longer than is kept is cut, and what another program sent is shown safely.
  std::string grown = an_answer(1, "C", std::string(200, 'm') + "\x1b[2J") + std::string("\x18\x05\x25\0\0\0\0", 7);
  a = decode_answer(grown, 2, d);
  ASSERT_EQ(d.error, AnswerError::none) << d.offset;
  EXPECT_EQ(a.message_size, 204U);
  EXPECT_EQ(printable(a.message, a.message_size), std::string(SslSimAnswer::kMessage, 'm') + " (cut)");
  EXPECT_EQ(printable(std::array<char, 4>{'a', '\n', '\x1b', 'z'}, 4), "a??z");
}

TEST(SslSim, AMalformedAnswerIsRefusedWithTheByteWhereItGoesWrong) {
  const auto refused = [](const std::string& bytes) {
    AnswerDecode d;
    (void)decode_answer(bytes, 1, d);
    return std::pair(d.error, d.offset);
  };
  const std::string good = an_answer(1, "CODE", "message");
  EXPECT_EQ(refused(good.substr(0, good.size() - 1)).first, AnswerError::bad_length) << "the last feedback cut";
  EXPECT_EQ(refused(std::string("\x0a\x04\x0a\x03" "ab", 6)), std::pair(AnswerError::bad_length, std::size_t{3}))
      << "a code longer than its error";
  EXPECT_EQ(refused(std::string("\x08\x80", 2)), std::pair(AnswerError::truncated, std::size_t{1}));
  EXPECT_EQ(refused("\x08" + std::string(10, '\xff') + "\x01"), std::pair(AnswerError::bad_varint, std::size_t{1}));
  EXPECT_EQ(refused(std::string("\x00", 1)), std::pair(AnswerError::bad_field_number, std::size_t{0}));
  EXPECT_EQ(refused(std::string("\x0a\x80\x80\x80\x80\x80\x00", 7)), std::pair(AnswerError::bad_length, std::size_t{1}))
      << "a length in more than 5 bytes, which protobuf refuses (the fuzz target found it)";
  EXPECT_EQ(refused(std::string("\x0c", 1)).first, AnswerError::bad_wire_type) << "an end-group outside a group";
  EXPECT_EQ(refused(std::string("\x0e", 1)).first, AnswerError::bad_wire_type) << "wire type 6";
  EXPECT_EQ(refused(std::string("\x12\x02\x10\x01", 4)), std::pair(AnswerError::missing_id, std::size_t{2}))
      << "a robot's feedback without its (required) id";
  // Groups (of a field the protocol does not have) are skipped up to protobuf's depth of 100.
  EXPECT_EQ(refused(std::string(100, '\x2b') + std::string(100, '\x2c')).first, AnswerError::none);
  EXPECT_EQ(refused(std::string(101, '\x2b') + std::string(101, '\x2c')), std::pair(AnswerError::too_deep, std::size_t{100}));
  EXPECT_EQ(refused(std::string("\x2b\x34", 2)).first, AnswerError::bad_wire_type) << "a group ended by another";
  EXPECT_EQ(refused(std::string("\x2b", 1)).first, AnswerError::truncated) << "a group never ended";
  for (std::size_t n = 0; n < good.size(); ++n) {
    const auto [error, offset] = refused(good.substr(0, n));
    EXPECT_LE(offset, n);
    sslsim::RobotControlResponse p;
    EXPECT_EQ(error == AnswerError::none, p.ParseFromString(good.substr(0, n))) << "cut at " << n << ", as protobuf";
  }
}

// A simulator on 127.0.0.1 that answers every command it receives with `answer`.
void answer_every_command(test::UdpPeer& sim, std::atomic<bool>& running, const std::string& answer) {
  while (running.load()) {
    if (sim.receive(20)) sim.answer(answer);
  }
}

TEST(SslSim, TransportReadsTheSimulatorsAnswersWithoutAllocating) {
  test::UdpPeer sim;
  SslSimTransport tx(UdpEndpoint{"127.0.0.1", sim.port(), "0.0.0.0"}, shm::Team::blue, 2);
  EXPECT_TRUE(tx.answers().answers_back);
  EXPECT_EQ(tx.answers().ball_contact, BallContact::unknown);
  EXPECT_EQ(tx.take_news(), "");
  std::atomic<bool> running{true};
  std::thread simulator(answer_every_command, std::ref(sim), std::ref(running),
                        an_answer(2, "UNKNOWN_ROBOT", "robot 9 is not on the field\n"));
  {
    test::CountAllocations counting;
    for (int i = 0; i < 1000 && tx.answers().answers < 100; ++i) {
      ASSERT_EQ(tx.write(velocity(100, 0, 0)), rt::WriteStatus::ok);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  running = false;
  simulator.join();
  EXPECT_EQ(test::AllocationCounter::count(), 0U) << "the sender thread reads answers without allocating";
  test::AllocationCounter::reset();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_EQ(tx.write(velocity(0, 0, 0)), rt::WriteStatus::ok);  // reads the answers still on their way
  const LinkAnswers a = tx.answers();
  EXPECT_GE(a.answers, 100U);
  EXPECT_EQ(a.errors, 2 * a.answers);
  EXPECT_EQ(a.malformed, 0U);
  EXPECT_EQ(a.foreign, 0U);
  EXPECT_EQ(a.ball_contact, BallContact::yes) << "robot 2's feedback";
  EXPECT_EQ(tx.take_news(), "error UNKNOWN_ROBOT: robot 9 is not on the field? (and 1 more in the same answer)");
  EXPECT_EQ(tx.take_news(), "") << "taken once";

  // Another program's datagrams to the link's port are dropped and counted; a malformed answer of
  // the simulator is counted and said.
  while (sim.receive(50)) {
  }
  ASSERT_EQ(tx.write(velocity(0, 0, 0)), rt::WriteStatus::ok);
  ASSERT_TRUE(sim.receive(1000));  // the port the link sends from
  UdpSender intruder(UdpEndpoint{"127.0.0.1", sim.from_port(), "0.0.0.0"});
  const std::string foreign = an_answer(1, "X", "");
  ASSERT_TRUE(intruder.send(foreign.data(), foreign.size()));
  sim.answer(std::string("\x0a\x09", 2));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_EQ(tx.write(velocity(0, 0, 0)), rt::WriteStatus::ok);
  const LinkAnswers b = tx.answers();
  EXPECT_EQ(b.foreign, 1U);
  EXPECT_EQ(b.malformed, 1U);
  EXPECT_EQ(b.answers, a.answers + 1);
  EXPECT_EQ(tx.take_news(), "an answer that is not a RobotControlResponse (2 bytes; byte 1: a length past the end), dropped");
}

// ---- grSim's robot status ------------------------------------------------------------------------

std::string robots_status(std::initializer_list<std::array<int, 4>> robots) {
  grsim::Robots_Status st;
  for (const auto& r : robots) {
    auto* s = st.add_robots_status();
    s->set_robot_id(r[0]);
    s->set_infrared(r[1] != 0);
    s->set_flat_kick(r[2] != 0);
    s->set_chip_kick(r[3] != 0);
  }
  return st.SerializeAsString();
}

TEST(GrSimStatus, ReadsARobotsStatusAsProtobufWritesIt) {
  const std::string bytes = robots_status({{3, 1, 1, 0}, {5, 0, 0, 1}, {-2, 1, 0, 0}});
  GrSimStatus st;
  const AnswerDecode d = decode_grsim_status({reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size()}, st);
  ASSERT_EQ(d.error, AnswerError::none) << d.offset;
  ASSERT_EQ(st.count, 3U);
  EXPECT_EQ(st.robots[0].robot_id, 3);
  EXPECT_TRUE(st.robots[0].infrared);
  EXPECT_TRUE(st.robots[0].flat_kick);
  EXPECT_FALSE(st.robots[0].chip_kick);
  EXPECT_EQ(st.robots[1].robot_id, 5);
  EXPECT_TRUE(st.robots[1].chip_kick);
  EXPECT_EQ(st.robots[2].robot_id, -2) << "an int32, as the protocol has it";
  // Every field of a robot's status is required, as protobuf holds it.
  const std::string partial("\x0a\x04\x08\x03\x10\x01", 6);
  EXPECT_EQ(decode_grsim_status({reinterpret_cast<const unsigned char*>(partial.data()), partial.size()}, st).error,
            AnswerError::missing_field);
  grsim::Robots_Status p;
  EXPECT_FALSE(p.ParseFromString(partial));
}

TEST(GrSimStatus, TheReceiverTakesGrSimsStatusAndDropsAnotherSenders) {
  GrSimStatusReceiver rx(0, "127.0.0.1");
  UdpSender grsim(UdpEndpoint{"127.0.0.1", rx.port(), "0.0.0.0"});
  UdpSender other(UdpEndpoint{"127.0.0.1", rx.port(), "127.0.0.2"});
  EXPECT_FALSE(rx.robot(3).said);
  const std::string kick = robots_status({{3, 1, 1, 0}});
  const std::string held = robots_status({{3, 1, 0, 0}, {20, 1, 1, 1}});  // 20: no such robot, skipped
  const std::string lost = robots_status({{3, 0, 0, 1}});
  for (const std::string* d : {&kick, &held, &lost}) ASSERT_TRUE(grsim.send(d->data(), d->size()));
  ASSERT_TRUE(other.send(kick.data(), kick.size()));
  ASSERT_TRUE(grsim.send("\x0a\x09", 2));
  rx.poll();
  const auto& r = rx.robot(3);
  EXPECT_TRUE(r.said);
  EXPECT_EQ(r.messages, 3U);
  EXPECT_EQ(r.flat_kicks, 1U);
  EXPECT_EQ(r.chip_kicks, 1U);
  EXPECT_FALSE(r.infrared) << "the newest says it lost the ball";
  EXPECT_FALSE(rx.robot(20).said);
  EXPECT_EQ(rx.datagrams(), 4U);
  EXPECT_EQ(rx.malformed(), 1U);
  EXPECT_EQ(rx.foreign(), 1U);
  EXPECT_EQ(rx.take_news(), "a datagram that is not a Robots_Status (2 bytes; byte 1: a length past the end), dropped");
  EXPECT_EQ(rx.take_news(), "");
  ASSERT_TRUE(grsim.send("\x0a\x09", 2));
  rx.poll();
  EXPECT_EQ(rx.malformed(), 2U);
  EXPECT_EQ(rx.take_news(), "") << "said once";
  test::UdpPeer holder;  // has its port without sharing it
  EXPECT_THROW(GrSimStatusReceiver(holder.port(), "127.0.0.1"), std::runtime_error);
  EXPECT_THROW(GrSimStatusReceiver(0, "grsim.local"), std::runtime_error) << "not an IPv4 address";
}

// A flood on the status port cannot hold the daemon's main thread: one poll takes at most kPerPoll.
TEST(GrSimStatus, OnePollTakesABoundedNumberOfDatagrams) {
  GrSimStatusReceiver rx(0, "127.0.0.1");
  UdpSender grsim(UdpEndpoint{"127.0.0.1", rx.port(), "0.0.0.0"});
  const std::string st = robots_status({{1, 1, 0, 0}});
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(grsim.send(st.data(), st.size()));
  rx.poll();
  EXPECT_EQ(rx.datagrams(), static_cast<std::uint64_t>(GrSimStatusReceiver::kPerPoll));
  rx.poll();
  EXPECT_EQ(rx.datagrams(), 100U) << "the rest at the next poll";
  EXPECT_EQ(rx.robot(1).messages, 100U);
}

// ---- serial bridge -----------------------------------------------------------------------------------

TEST(SerialFrame, RoundTripsAndSaturates) {
  shm::Command c = velocity(1234, -40000, 2.5F);
  c.kick = shm::KickCommand::chip;
  c.kick_speed = 3000;
  c.dribble = 1;
  c.sequence = 0x1FF;
  c.motor = {7, -7, 3, 0};
  std::array<unsigned char, kSerialFrameSize> f{};
  encode_serial_frame(c, 9, f);
  EXPECT_EQ(f[0], kSerialSync);
  SerialFrame d;
  ASSERT_EQ(decode_serial_frame(f, d), FrameError::none);
  EXPECT_EQ(d.robot_id, 9);
  EXPECT_EQ(d.sequence, 0xFF);
  EXPECT_EQ(d.kind, shm::CommandKind::velocity);
  EXPECT_EQ(d.kick, shm::KickCommand::chip);
  EXPECT_TRUE(d.dribble);
  EXPECT_EQ(d.vx, 1234);
  EXPECT_EQ(d.vy, -32768);  // saturated
  EXPECT_EQ(d.omega_mrad, 2500);
  EXPECT_EQ(d.kick_speed, 3000);
  EXPECT_EQ(d.motor, (std::array<std::int8_t, 4>{7, -7, 3, 0}));

  c.kind = shm::CommandKind::stop;
  encode_serial_frame(c, 9, f);
  ASSERT_EQ(decode_serial_frame(f, d), FrameError::none);
  EXPECT_EQ(d.kind, shm::CommandKind::stop);
  EXPECT_EQ(d.vx, 0);
  EXPECT_EQ(d.kick, shm::KickCommand::none);
  EXPECT_EQ(d.motor, (std::array<std::int8_t, 4>{}));
}

TEST(SerialFrame, Crc8IsTheStandardPolynomial) {
  // CRC-8 (poly 0x07, init 0, no reflection) of "123456789" is 0xF4.
  const std::string check = "123456789";
  EXPECT_EQ(crc8(std::span<const unsigned char>(reinterpret_cast<const unsigned char*>(check.data()), check.size())), 0xF4);
}

TEST(SerialFrame, EveryCorruptionIsRejected) {
  std::array<unsigned char, kSerialFrameSize> f{};
  encode_serial_frame(velocity(100, 200, 0.3F), 1, f);
  SerialFrame d;
  EXPECT_EQ(decode_serial_frame(std::span<const unsigned char>(f.data(), 10), d), FrameError::short_input);
  for (std::size_t byte = 0; byte < f.size(); ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      auto g = f;
      g[byte] ^= static_cast<unsigned char>(1 << bit);
      EXPECT_NE(decode_serial_frame(g, d), FrameError::none) << "byte " << byte << " bit " << bit;
    }
  }
}

// The frames of commands with sequences `first`, `first + 1`, ..., back to back.
std::vector<unsigned char> frame_stream(std::uint64_t first, std::size_t count) {
  std::vector<unsigned char> out;
  for (std::size_t i = 0; i < count; ++i) {
    shm::Command c = velocity(static_cast<float>(i), 0, 0);
    c.sequence = first + i;
    std::array<unsigned char, kSerialFrameSize> f{};
    encode_serial_frame(c, 4, f);
    out.insert(out.end(), f.begin(), f.end());
  }
  return out;
}

// The sequences of the frames a SerialFrameReader takes from `bytes`.
std::vector<int> read_sequences(const std::vector<unsigned char>& bytes, SerialFrameReader& reader) {
  std::vector<int> out;
  SerialFrame f;
  for (unsigned char b : bytes) {
    if (reader.push(b, f)) out.push_back(f.sequence);
  }
  return out;
}

TEST(SerialFrameReader, TakesEachFrameOfAStreamAndLosesOnlyWhatIsDamaged) {
  struct Case {
    const char* what;
    std::vector<unsigned char> bytes;
    std::vector<int> sequences;
    std::uint64_t dropped;
  };
  const auto three = frame_stream(1, 3);
  auto cut = frame_stream(1, 3);
  cut.erase(cut.begin() + kSerialFrameSize + 11, cut.begin() + 2 * kSerialFrameSize);  // frame 2 ends after 11 bytes
  auto flipped = three;
  flipped[kSerialFrameSize + 7] ^= 0x10;  // a bit of frame 2's vx
  auto noise = std::vector<unsigned char>{0x00, kSerialSync, 0x10, kSerialSync, 0xFF, kSerialSync};
  noise.insert(noise.end(), three.begin(), three.end());
  auto only_start = three;
  only_start.resize(2 * kSerialFrameSize + 5);  // frame 3 has not all come yet
  const Case cases[] = {
      {"frames back to back", three, {1, 2, 3}, 0},
      {"a frame cut short (a write ended by its timeout)", cut, {1, 3}, 11},
      {"a frame with a flipped bit", flipped, {1, 3}, kSerialFrameSize},
      {"noise and false sync bytes before the frames", noise, {1, 2, 3}, 6},
      {"a frame not yet complete", only_start, {1, 2}, 0},
  };
  for (const auto& c : cases) {
    SerialFrameReader reader;
    EXPECT_EQ(read_sequences(c.bytes, reader), c.sequences) << c.what;
    EXPECT_EQ(reader.frames(), c.sequences.size()) << c.what;
    EXPECT_EQ(reader.dropped(), c.dropped) << c.what;
    // Every byte is in a frame taken, dropped, or in the frame begun.
    EXPECT_EQ(reader.frames() * kSerialFrameSize + reader.dropped() + reader.pending(), c.bytes.size()) << c.what;
  }
}

// A pty pair: the transport writes to the slave (a real tty), the test reads the master.
struct Pty {
  int master = -1;
  std::string slave;
  Pty() {
    master = posix_openpt(O_RDWR | O_NOCTTY);
    EXPECT_GE(master, 0);
    EXPECT_EQ(grantpt(master), 0);
    EXPECT_EQ(unlockpt(master), 0);
    slave = ptsname(master);
  }
  ~Pty() { close_master(); }
  void close_master() {
    if (master >= 0) ::close(master);
    master = -1;
  }
  std::vector<unsigned char> read_bytes(std::size_t n, int timeout_ms = 2000) const {
    std::vector<unsigned char> out;
    const std::int64_t end = rt::monotonic_ns() + std::int64_t{timeout_ms} * 1'000'000;
    while (out.size() < n && rt::monotonic_ns() < end) {
      pollfd p{master, POLLIN, 0};
      if (::poll(&p, 1, 50) <= 0) continue;
      unsigned char buf[512];
      const ssize_t k = ::read(master, buf, std::min(sizeof buf, n - out.size()));
      if (k > 0) out.insert(out.end(), buf, buf + k);
    }
    return out;
  }
};

TEST(SerialBridge, FramesArriveOnARealPty) {
  Pty pty;
  SerialBridgeTransport link(pty.slave, 115200, 5);
  ASSERT_EQ(link.error(), "");
  std::vector<shm::Command> sent;
  for (int i = 0; i < 50; ++i) {
    shm::Command c = velocity(static_cast<float>(10 * i), -static_cast<float>(i), 0.01F * static_cast<float>(i));
    c.sequence = static_cast<std::uint64_t>(i);
    sent.push_back(c);
    ASSERT_EQ(link.write(c), rt::WriteStatus::ok);
  }
  const auto bytes = pty.read_bytes(50 * kSerialFrameSize);
  ASSERT_EQ(bytes.size(), 50 * kSerialFrameSize) << "raw mode: no byte added, changed or lost";
  for (int i = 0; i < 50; ++i) {
    SerialFrame d;
    ASSERT_EQ(decode_serial_frame(std::span<const unsigned char>(&bytes[static_cast<std::size_t>(i) * kSerialFrameSize],
                                                                  kSerialFrameSize), d),
              FrameError::none);
    EXPECT_EQ(d.robot_id, 5);
    EXPECT_EQ(d.sequence, i);
    EXPECT_EQ(d.vx, 10 * i);
    EXPECT_EQ(d.vy, -i);
    EXPECT_EQ(d.omega_mrad, 10 * i);
  }
}

TEST(SerialBridge, WritesAllocateNothing) {
  Pty pty;
  SerialBridgeTransport link(pty.slave, 57600, 1);
  {
    test::CountAllocations counting;
    for (int i = 0; i < 20; ++i) ASSERT_EQ(link.write(velocity(1, 2, 3)), rt::WriteStatus::ok);
  }
  EXPECT_EQ(test::AllocationCounter::count(), 0U);
  test::AllocationCounter::reset();
  EXPECT_EQ(pty.read_bytes(20 * kSerialFrameSize).size(), 20 * kSerialFrameSize);
}

TEST(SerialBridge, MissingDeviceIsReportedAndRetriedWithoutThrowing) {
  SerialBridgeTransport link("/dev/archangel-no-such-tty", 115200, 1);
  EXPECT_NE(link.error().find("cannot open serial device /dev/archangel-no-such-tty"), std::string::npos) << link.error();
  EXPECT_NE(link.error().find("No such file"), std::string::npos) << link.error();
  EXPECT_EQ(link.write(velocity(1, 0, 0)), rt::WriteStatus::failed);
  EXPECT_EQ(link.write(velocity(1, 0, 0)), rt::WriteStatus::failed);
  EXPECT_EQ(link.failures(), 2U);
}

TEST(SerialBridge, ARegularFileIsNotASerialDevice) {
  char path[] = "/tmp/archangel-not-a-tty-XXXXXX";
  const int fd = mkstemp(path);
  ASSERT_GE(fd, 0);
  ::close(fd);
  SerialBridgeTransport link(path, 115200, 1);
  EXPECT_NE(link.error().find("is not a serial device"), std::string::npos) << link.error();
  ::unlink(path);
}

TEST(SerialBridge, UnsupportedBaudIsAStartUpError) {
  EXPECT_THROW(SerialBridgeTransport("/dev/null", 12345, 1), std::runtime_error);
  EXPECT_TRUE(supported_baud(2400));
  EXPECT_TRUE(supported_baud(921600));
  EXPECT_FALSE(supported_baud(0));
}

TEST(SerialBridge, AHungUpPeerIsAWriteErrorNotAHang) {
  Pty pty;
  SerialBridgeTransport link(pty.slave, 115200, 1);
  ASSERT_EQ(link.write(velocity(1, 0, 0)), rt::WriteStatus::ok);
  pty.close_master();  // the bridge was unplugged
  const std::int64_t t0 = rt::monotonic_ns();
  EXPECT_EQ(link.write(velocity(1, 0, 0)), rt::WriteStatus::failed);
  EXPECT_EQ(link.write(velocity(1, 0, 0)), rt::WriteStatus::failed);
  EXPECT_LT(rt::monotonic_ns() - t0, 1'000'000'000) << "bounded by the write timeout";
  EXPECT_GE(link.failures(), 2U);
}

// A bridge that stops reading (its firmware hung, a USB CDC device that does not drain): the tty's
// buffer fills. A write that finds it full discards what it holds, the commands the bridge never
// read, and writes on, so every write is taken. When the bridge reads again it gets what came since
// the last discard, in order, up to the newest. Before that, only what had already reached the far
// end's own buffer, which no discard on this side reaches: here the pty master's line buffer of
// 4 KiB, at most the oldest 215 frames; a USB serial chip's FIFO. When the buffer was kept, the bridge got
// all it held first: some 20 KiB here, 1 100 frames, 11 s of stale commands at 100 Hz.
TEST(SerialBridge, ABridgeThatStopsReadingGetsTheNewestCommandsNotTheStaleOnes) {
  Pty pty;
  SerialBridgeTransport link(pty.slave, 115200, 3);
  ASSERT_EQ(link.error(), "");
  std::vector<int> since_discard;  // the sequences written since the last discard
  std::uint64_t sequence = 0;
  std::int64_t longest = 0;
  const auto write = [&]() {
    shm::Command c = velocity(static_cast<float>(sequence % 300), 0, 0);
    c.sequence = ++sequence;
    const std::uint64_t discards = link.stale_discards();
    const std::int64_t t0 = rt::monotonic_ns();
    const rt::WriteStatus s = link.write(c);
    longest = std::max(longest, rt::monotonic_ns() - t0);
    if (link.stale_discards() != discards) since_discard.clear();
    if (s == rt::WriteStatus::ok) since_discard.push_back(static_cast<int>(c.sequence & 0xFF));
    return s;
  };
  // Nobody reads: until the buffer has filled, and been emptied, twice.
  while (link.stale_discards() < 2 && sequence < 100'000) ASSERT_EQ(write(), rt::WriteStatus::ok) << sequence;
  for (int i = 0; i < 50; ++i) ASSERT_EQ(write(), rt::WriteStatus::ok);
  EXPECT_EQ(link.stale_discards(), 2U);
  EXPECT_GT(sequence, 1000U) << "the pty buffers some kilobytes";
  EXPECT_LT(longest, 200'000'000) << "a write is bounded by the 5 ms write timeout";
  EXPECT_EQ(link.failures(), 0U);
  EXPECT_EQ(link.error(), "") << "a full buffer is no open error";

  SerialFrameReader bridge;
  std::vector<int> read = read_sequences(pty.read_bytes(std::size_t{1} << 20, 300), bridge);
  for (int i = 0; i < 20; ++i) ASSERT_EQ(write(), rt::WriteStatus::ok) << "the bridge reads again";
  const auto more = read_sequences(pty.read_bytes(20 * kSerialFrameSize), bridge);
  read.insert(read.end(), more.begin(), more.end());
  ASSERT_GE(read.size(), since_discard.size());
  const std::size_t stale = read.size() - since_discard.size();
  EXPECT_EQ(std::vector<int>(read.begin() + static_cast<std::ptrdiff_t>(stale), read.end()), since_discard)
      << "what came since the last discard, whole and in order, up to the newest";
  EXPECT_LE(stale * kSerialFrameSize, 4096U) << "before it, only what the far end's own buffer held";
  // The stale frames: from frame 1 on, in order, but for a jump where a discard before the last
  // dropped what the far end had not yet taken. The kernel moves a pty's bytes into the far end's
  // buffer on its own time, so how much of them got there before a discard varies: in about one
  // run in six here, an early discard that found the tty full for a moment dropped the first ~90
  // frames, all of them or all but frame 1; in others no stale frame was left at all.
  std::uint64_t jumps = 0;
  int previous = 0;  // before frame 1
  for (std::size_t k = 0; k < stale; ++k) {
    if (read[k] != ((previous + 1) & 0xFF)) ++jumps;
    previous = read[k];
  }
  EXPECT_LT(jumps, link.stale_discards()) << "in order, but where a discard before the last dropped some";
  EXPECT_LT(bridge.dropped(), kSerialFrameSize) << "the frame cut where the far end's buffer ended";
  EXPECT_EQ(bridge.pending(), 0U);
}

// A failing link does not hold up the others on the same sender thread.
TEST(SerialBridge, AMissingDeviceKeepsTheOtherRobotsRunning) {
  UdpReceiver rx(UdpEndpoint{"127.0.0.1", 0, "0.0.0.0"});
  GrSimTransport good(UdpEndpoint{"127.0.0.1", rx.port(), "0.0.0.0"}, shm::Team::blue, 0);
  SerialBridgeTransport missing("/dev/archangel-no-such-tty", 115200, 1);
  rt::RobotCommandQueue q0, q1;
  rt::Sender sender("s", 10'000'000, {{0, &q0, &missing, {}}, {1, &q1, &good, {}}});
  std::int64_t now = 1'000'000'000;
  for (int i = 0; i < 10; ++i) {
    shm::Command a = velocity(100, 0, 0);
    a.robot = 0;
    a.sequence = static_cast<std::uint64_t>(i + 1);
    shm::Command b = a;
    b.robot = 1;
    q0.push(a);
    q1.push(b);
    sender.tick(now);
    now += 10'000'000;
  }
  EXPECT_GE(sender.stats(0).failed.load(), 10U);
  EXPECT_EQ(sender.stats(1).writes.load(), 10U);
  int received = 0;
  unsigned char buf[128];
  while (rx.receive(buf, sizeof buf, 200).ready) ++received;
  EXPECT_EQ(received, 10);
}

// ---- Power Functions -----------------------------------------------------------------------

TEST(PowerFunctions, TimingsAreTheProtocolsCyclesAt38kHz) {
  // 6, 10, 21 and 39 cycles of 1/38 kHz = 26.3 us.
  EXPECT_NEAR(pf::kMarkUs, 6e6 / 38000, 1);
  EXPECT_NEAR(pf::kLowSpaceUs, 10e6 / 38000, 1);
  EXPECT_NEAR(pf::kHighSpaceUs, 21e6 / 38000, 1);
  EXPECT_NEAR(pf::kStartStopSpaceUs, 39e6 / 38000, 1);
}

TEST(PowerFunctions, ComboPwmMessageAndLrc) {
  // The protocol document's example: Combo PWM, channel 1, A forward step 2, B forward step 2.
  EXPECT_EQ(pf::combo_pwm(0, 2, 2), 0x422B);
  EXPECT_TRUE(pf::lrc_ok(0x422B));
  EXPECT_FALSE(pf::lrc_ok(0x422A));
  // Channel 4, A backward step 1 (15), B brake (8).
  const std::uint16_t w = pf::combo_pwm(3, pf::pwm_nibble(-1), pf::pwm_nibble(0, true));
  EXPECT_EQ(w >> 12, 0x7);
  EXPECT_EQ((w >> 8) & 0xF, 8);
  EXPECT_EQ((w >> 4) & 0xF, 15);
  EXPECT_TRUE(pf::lrc_ok(w));
  for (std::uint8_t ch = 0; ch < 4; ++ch) {
    for (std::uint8_t a = 0; a < 16; ++a) {
      for (std::uint8_t b = 0; b < 16; ++b) EXPECT_TRUE(pf::lrc_ok(pf::combo_pwm(ch, a, b)));
    }
  }
}

TEST(PowerFunctions, PwmSteps) {
  EXPECT_EQ(pf::pwm_nibble(0), 0);      // float
  EXPECT_EQ(pf::pwm_nibble(0, true), 8);  // brake
  EXPECT_EQ(pf::pwm_nibble(1), 1);
  EXPECT_EQ(pf::pwm_nibble(7), 7);
  EXPECT_EQ(pf::pwm_nibble(-7), 9);
  EXPECT_EQ(pf::pwm_nibble(-1), 15);
  EXPECT_EQ(pf::pwm_nibble(99), 7);  // saturated
}

TEST(PowerFunctions, MessageIsStartSixteenBitsMsbFirstAndStop) {
  std::array<std::uint32_t, pf::kTimingsPerMessage> t{};
  const std::uint16_t word = 0x422B;
  ASSERT_EQ(pf::message_timings(word, t), pf::kTimingsPerMessage);
  EXPECT_EQ(t.size() % 2, 1U) << "LIRC wants an odd count that ends with a pulse";
  EXPECT_EQ(t[0], pf::kMarkUs);
  EXPECT_EQ(t[1], pf::kStartStopSpaceUs);
  for (int i = 0; i < 16; ++i) {
    EXPECT_EQ(t[2 + 2 * static_cast<std::size_t>(i)], pf::kMarkUs);
    const bool high = ((word >> (15 - i)) & 1) != 0;
    EXPECT_EQ(t[3 + 2 * static_cast<std::size_t>(i)], high ? pf::kHighSpaceUs : pf::kLowSpaceUs) << "bit " << i;
  }
  EXPECT_EQ(t.back(), pf::kMarkUs);
  const auto total = std::accumulate(t.begin(), t.end(), 0U);
  EXPECT_LT(total, pf::kMaxMessageUs) << "no message is longer than Tm = 16 ms";
}

TEST(PowerFunctions, FiveRepeatsKeepTheChannelsPauses) {
  std::array<std::uint32_t, pf::kMaxTimings> t{};
  const std::uint8_t channel = 2;  // channel 3
  const std::size_t n = pf::transmission_timings(pf::combo_pwm(channel, 3, 4), channel, 5, t);
  ASSERT_EQ(n, 5 * pf::kTimingsPerMessage + 4);
  EXPECT_EQ(n % 2, 1U);
  // Start-to-start distances: 5, 5, 6 + 2 Ch, 6 + 2 Ch times Tm, with Ch = 3.
  const std::uint32_t expect_tm[4] = {5, 5, 12, 12};
  std::size_t at = 0;
  for (int k = 0; k < 4; ++k) {
    std::uint32_t start_to_start = 0;
    for (std::size_t i = 0; i < pf::kTimingsPerMessage + 1; ++i) start_to_start += t[at + i];
    EXPECT_EQ(start_to_start, expect_tm[k] * pf::kMaxMessageUs) << "gap " << k;
    at += pf::kTimingsPerMessage + 1;
  }
  EXPECT_EQ(pf::transmission_timings(0x422B, 0, 1, t), pf::kTimingsPerMessage);
}

TEST(PowerFunctions, MissingOrWrongDeviceIsReported) {
  PowerFunctionsTransport missing("/dev/lirc-archangel-missing", 0, false);
  EXPECT_NE(missing.error().find("cannot open LIRC device /dev/lirc-archangel-missing"), std::string::npos)
      << missing.error();
  EXPECT_EQ(missing.write(velocity(1, 0, 0)), rt::WriteStatus::failed);
  EXPECT_EQ(missing.failures(), 1U);
  PowerFunctionsTransport not_lirc("/dev/null", 0, false);
  EXPECT_NE(not_lirc.error().find("/dev/null is not a LIRC device"), std::string::npos) << not_lirc.error();
  EXPECT_THROW(PowerFunctionsTransport("/dev/null", 3, true), std::runtime_error) << "channel 4 has no next channel";
  EXPECT_THROW(PowerFunctionsTransport("/dev/null", 4, false), std::runtime_error);
}

TEST(PowerFunctions, AirtimeOfTheLongestTransmission) {
  // Start 158 + 1026, sixteen high bits of 158 + 553, the stop mark 158 and its space 1026.
  EXPECT_EQ(pf::worst_transmission_us(0, 1), 1184U + 16U * 711U + 158U + 1026U);
  PowerFunctionsTransport two("/dev/null", 0, true);
  EXPECT_EQ(two.airtime_ns(), 2 * 13'744'000) << "a four-motor robot: two receivers, two messages";
  // Five repeats on channel 1: 5 + 5 + 8 + 8 Tm between starts, then the last message.
  EXPECT_EQ(pf::worst_transmission_us(0, 5), 26U * 16'000U + 13'744U);
}

TEST(SerialBridge, AirtimeIsTheFramesBitsAtTheBaud) {
  Pty pty;
  SerialBridgeTransport link(pty.slave, 115200, 1);
  EXPECT_EQ(link.airtime_ns(), 19LL * 10 * 1'000'000'000 / 115200);
  RcxTransport tower(pty.slave);
  EXPECT_GT(tower.airtime_ns(), 200'000'000) << "a full RCX motor update at 2400 baud takes a while";
}

// ---- RCX -----------------------------------------------------------------------------------------

TEST(Rcx, FrameIsHeaderBytesWithComplementsAndChecksum) {
  const std::uint8_t payload[] = {0x13, 0x01, 0x02, 0x07};  // set power of A to 7
  std::array<unsigned char, rcx::kMaxMessage> out{};
  const std::size_t n = rcx::frame(payload, out);
  const std::vector<unsigned char> expect{0x55, 0xFF, 0x00, 0x13, 0xEC, 0x01, 0xFE, 0x02, 0xFD,
                                          0x07, 0xF8, 0x1D, 0xE2};
  EXPECT_EQ(std::vector<unsigned char>(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(n)), expect);
  std::array<std::uint8_t, rcx::kMaxPayload> back{};
  ASSERT_EQ(rcx::unframe(std::span<const unsigned char>(out.data(), n), back), 4U);
  EXPECT_EQ(back[0], 0x13);
  EXPECT_EQ(back[3], 0x07);
  auto bad = out;
  bad[6] ^= 0x01;  // a complement that is not one
  EXPECT_EQ(rcx::unframe(std::span<const unsigned char>(bad.data(), n), back), 0U);
  bad = out;
  bad[11] ^= 0x01;  // checksum
  bad[12] ^= 0x01;
  EXPECT_EQ(rcx::unframe(std::span<const unsigned char>(bad.data(), n), back), 0U);
  EXPECT_EQ(rcx::frame(std::span<const std::uint8_t>(), out), 0U);
}

// Splits a byte stream into RCX payloads.
std::vector<std::vector<std::uint8_t>> messages(std::span<const unsigned char> bytes) {
  std::vector<std::vector<std::uint8_t>> out;
  std::size_t at = 0;
  while (at < bytes.size()) {
    for (std::size_t len = 7; at + len <= bytes.size(); len += 2) {
      std::array<std::uint8_t, rcx::kMaxPayload> p{};
      const std::size_t k = rcx::unframe(bytes.subspan(at, len), p);
      if (k > 0) {
        out.emplace_back(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(k));
        at += len;
        goto next;
      }
    }
    ADD_FAILURE() << "unframed bytes at " << at;
    return out;
  next:;
  }
  return out;
}

TEST(Rcx, MotorMessagesSetPowerDirectionAndOnOffAndSendOnlyChanges) {
  std::array<unsigned char, rcx::kMaxMotorBytes> buf{};
  rcx::Toggle toggle;
  std::size_t n = rcx::motor_messages({5, -3, 0}, {0, 0, 0}, false, toggle, buf);
  auto m = messages(std::span<const unsigned char>(buf.data(), n));
  // Power A 5, power B 3 (bit 3 toggled: same opcode twice), A forward, B reverse, A+B on, C off.
  ASSERT_EQ(m.size(), 6U);
  EXPECT_EQ(m[0], (std::vector<std::uint8_t>{0x13, 0x01, 0x02, 0x05}));
  EXPECT_EQ(m[1], (std::vector<std::uint8_t>{0x1B, 0x02, 0x02, 0x03}));
  EXPECT_EQ(m[2], (std::vector<std::uint8_t>{0xE9, 0x81}));
  EXPECT_EQ(m[3], (std::vector<std::uint8_t>{0xE1, 0x02}));
  EXPECT_EQ(m[4][1], 0x83);
  EXPECT_EQ(m[5][1], 0x44);
  // Unchanged: nothing to send. A changes speed only: one power message.
  EXPECT_EQ(rcx::motor_messages({5, -3, 0}, {5, -3, 0}, true, toggle, buf), 0U);
  n = rcx::motor_messages({6, -3, 0}, {5, -3, 0}, true, toggle, buf);
  m = messages(std::span<const unsigned char>(buf.data(), n));
  ASSERT_EQ(m.size(), 1U);
  EXPECT_EQ(m[0][1], 0x01);
  EXPECT_EQ(m[0][3], 6);
}

TEST(Rcx, TransportWritesTheTowerBytesAndStopsWithABrake) {
  Pty pty;
  RcxTransport link(pty.slave);
  ASSERT_EQ(link.error(), "");
  shm::Command c = velocity(0, 0, 0);
  c.motor = {7, 7, 0, 0};
  ASSERT_EQ(link.write(c), rt::WriteStatus::ok);
  shm::Command stop;
  stop.kind = shm::CommandKind::stop;
  ASSERT_EQ(link.write(stop), rt::WriteStatus::ok);
  std::vector<unsigned char> bytes;
  for (auto part = pty.read_bytes(4096, 500); !part.empty(); part = pty.read_bytes(4096, 200)) {
    bytes.insert(bytes.end(), part.begin(), part.end());
  }
  const auto m = messages(bytes);
  ASSERT_GE(m.size(), 2U);
  EXPECT_EQ(m.back()[0] & ~0x08, rcx::kSetOnOff);
  EXPECT_EQ(m.back()[1], 0x47) << "every output off (brake)";
}

// A tower whose tty does not drain (a pty nobody reads; a real UART drains at its baud, so only a
// stalled USB adapter would do this): the write that finds the buffer full waits out its timeout
// (400 ms, generous at 2400 baud) and fails, cutting no more than its own message, and the device
// stays open. Once the tower reads again, the next command sends every motor's whole state, not
// only what changed since the last one that was written.
TEST(Rcx, ATowerThatDoesNotDrainFailsAWriteAtItsTimeoutAndThenGetsTheWholeState) {
  Pty pty;
  RcxTransport link(pty.slave);
  ASSERT_EQ(link.error(), "");
  shm::Command c = velocity(0, 0, 0);
  rt::WriteStatus s = rt::WriteStatus::ok;
  int written = 0;
  std::int64_t failed_after_ns = 0;
  for (int i = 0; i < 20'000 && s == rt::WriteStatus::ok; ++i) {
    // Every motor changes every time: the most a write can carry.
    const auto level = static_cast<std::int8_t>(i % 2 == 0 ? 7 : -7);
    c.motor = {level, static_cast<std::int8_t>(-level), level, 0};
    const std::int64_t t0 = rt::monotonic_ns();
    s = link.write(c);
    if (s == rt::WriteStatus::ok) ++written;
    failed_after_ns = rt::monotonic_ns() - t0;
  }
  ASSERT_NE(s, rt::WriteStatus::ok) << "the pty's buffer never filled in " << written << " writes";
  EXPECT_GT(written, 10);
  EXPECT_GE(failed_after_ns, 390'000'000) << "it waited for room";
  EXPECT_LT(failed_after_ns, 2'000'000'000) << "no longer than its timeout (and a loaded machine's delay)";
  EXPECT_EQ(link.error(), "") << "a full buffer is not a device that failed";
  EXPECT_EQ(link.failures(), 1U);
  // The tower reads again: what the buffer held goes (the tower's RCX would resynchronise on the
  // next message's header after a cut one).
  while (!pty.read_bytes(4096, 100).empty()) {
  }
  c.motor = {3, -5, 0, 0};
  ASSERT_EQ(link.write(c), rt::WriteStatus::ok);
  std::vector<unsigned char> bytes;
  for (auto part = pty.read_bytes(4096, 500); !part.empty(); part = pty.read_bytes(4096, 200)) {
    bytes.insert(bytes.end(), part.begin(), part.end());
  }
  const auto m = messages(bytes);
  // Power A 3, power B 5, directions A forward and B reverse, A and B on, C off: all of it, though
  // A's and B's directions and C's state were the same in the last command written whole.
  ASSERT_EQ(m.size(), 6U) << "the whole state";
  EXPECT_EQ(m[0], (std::vector<std::uint8_t>{0x13, 0x01, 0x02, 0x03}));
  EXPECT_EQ(m[1][3], 5);
  EXPECT_EQ(m[4][1], 0x83) << "A and B on";
  EXPECT_EQ(m[5][1], 0x44) << "C off";
}

TEST(Rcx, MissingTowerIsReported) {
  RcxTransport link("/dev/archangel-no-tower");
  EXPECT_NE(link.error().find("cannot open serial device /dev/archangel-no-tower"), std::string::npos);
  EXPECT_EQ(link.write(velocity(1, 0, 0)), rt::WriteStatus::failed);
}

// ---- factory -------------------------------------------------------------------------------------

TEST(LinkFactory, MakesTheConfiguredTransport) {
  config::RobotKindConfig kind;
  config::RobotConfig r;
  r.name = "r";
  r.id = 2;
  r.link.type = config::LinkType::grsim;
  r.link.port = 20011;
  EXPECT_NE(std::string(make_link_transport(r, kind)->describe()).find("grSim 127.0.0.1:20011 blue 2"), std::string::npos);
  r.link.type = config::LinkType::serial;
  r.link.device = "/dev/archangel-none";
  EXPECT_NE(make_link_transport(r, kind)->error(), "");
  r.link.type = config::LinkType::sim;
  EXPECT_THROW((void)make_link_transport(r, kind), std::runtime_error);
  r.link.type = config::LinkType::grsim;
  r.link.address = "not-an-address";
  EXPECT_THROW((void)make_link_transport(r, kind), std::runtime_error);
  // The SSL simulation protocol: the team's port unless <link port> says another.
  r.link.type = config::LinkType::ssl_sim;
  r.link.address = "127.0.0.1";
  EXPECT_EQ(std::string(make_link_transport(r, kind)->describe()), "SSL simulation 127.0.0.1:10301 blue 2");
  r.team = shm::Team::yellow;
  EXPECT_EQ(std::string(make_link_transport(r, kind)->describe()), "SSL simulation 127.0.0.1:10302 yellow 2");
  r.link.port_set = true;
  EXPECT_EQ(std::string(make_link_transport(r, kind)->describe()), "SSL simulation 127.0.0.1:20011 yellow 2");
}

}  // namespace
}  // namespace archangel::drivers
