// SSL-Vision decoding: hand-made bytes (not only our own encoder), the frame transform and scale,
// capture times, geometry, caps on objects, everything malformed counted and dropped; then the
// receiver on a real UDP socket on 127.0.0.1, and cameras merged by the perceptual filter.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <archangel/drivers/ssl_vision.hpp>
#include <archangel/drivers/udp.hpp>
#include <archangel/drivers/vision_receiver.hpp>
#include <archangel/rt/clock.hpp>

#include "alloc_counter.hpp"

namespace archangel::drivers {
namespace {

constexpr std::int64_t kSecond = 1'000'000'000;

// A wrapper packet as ssl-vision sends it, encoded by hand from the field numbers (camera 2,
// frame 7, captured at 1.0 s and sent at 1.004 s; a ball at (100, -50) with confidence 0.9; blue
// robot 3 at (-1000, 500) facing +y).
const unsigned char kHandMade[] = {
    0x0a, 0x53, 0x08, 0x07, 0x11, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xf0, 0x3f, 0x19, 0xaa, 0xf1, 0xd2,
    0x4d, 0x62, 0x10, 0xf0, 0x3f, 0x20, 0x02, 0x2a, 0x19, 0x0d, 0x66, 0x66, 0x66, 0x3f, 0x1d, 0x00, 0x00,
    0xc8, 0x42, 0x25, 0x00, 0x00, 0x48, 0xc2, 0x35, 0x00, 0x00, 0xc8, 0x42, 0x3d, 0x00, 0x00, 0x48, 0xc2,
    0x3a, 0x20, 0x0d, 0x00, 0x00, 0x80, 0x3f, 0x10, 0x03, 0x1d, 0x00, 0x00, 0x7a, 0xc4, 0x25, 0x00, 0x00,
    0xfa, 0x43, 0x2d, 0xdb, 0x0f, 0xc9, 0x3f, 0x35, 0x00, 0x00, 0x7a, 0xc4, 0x3d, 0x00, 0x00, 0xfa, 0x43};

TEST(SslDecoder, DecodesAHandMadePacketIntoTheBehaviourFrame) {
  SslDecoder dec({2740, 1520, 1, false});
  RawDetection d;
  ASSERT_EQ(dec.decode(kHandMade, sizeof kHandMade, 50 * kSecond, d), SslDecoder::Result::detection);
  EXPECT_EQ(d.camera, 2u);
  EXPECT_EQ(d.frame_number, 7u);
  EXPECT_EQ(d.capture_ns, 50 * kSecond - 4'000'000);  // arrival minus the sender's own 4 ms
  ASSERT_EQ(d.ball_count, 1);
  EXPECT_FLOAT_EQ(d.balls[0].x, 1370 + 100);  // centre origin -> corner origin
  EXPECT_FLOAT_EQ(d.balls[0].y, 760 - 50);
  EXPECT_NEAR(d.balls[0].confidence, 0.9, 1e-6);
  ASSERT_EQ(d.blue_count, 1);
  EXPECT_EQ(d.yellow_count, 0);
  EXPECT_EQ(d.blue[0].id, 3u);
  EXPECT_FLOAT_EQ(d.blue[0].x, 370);
  EXPECT_FLOAT_EQ(d.blue[0].y, 1260);
  EXPECT_NEAR(d.blue[0].theta, std::numbers::pi / 2, 1e-6);
  EXPECT_EQ(d.blue[0].has_theta, 1);
  EXPECT_EQ(dec.stats().detections, 1u);
  EXPECT_EQ(dec.stats().cameras, 1u << 2);
}

TEST(SslDecoder, FlipTurnsTheFieldHalfRoundAndScaleShrinksIt) {
  SslDecoder flipped({2740, 1520, 0.5F, true});
  RawDetection d;
  ASSERT_EQ(flipped.decode(kHandMade, sizeof kHandMade, kSecond, d), SslDecoder::Result::detection);
  EXPECT_FLOAT_EQ(d.balls[0].x, 1370 - 50);   // -(100) * 0.5
  EXPECT_FLOAT_EQ(d.balls[0].y, 760 + 25);    // -(-50) * 0.5
  EXPECT_FLOAT_EQ(d.blue[0].x, 1370 + 500);   // -(-1000) * 0.5
  EXPECT_NEAR(d.blue[0].theta, -std::numbers::pi / 2, 1e-6);  // facing +y, seen from the other end
}

TEST(SslDecoder, GeometryPacketsSetTheFieldAndFitTheScale) {
  SslDecoder dec({2740, 1520, 0, false});  // scale 0: fit from the geometry
  EXPECT_FLOAT_EQ(dec.scale(), 1);
  SslScene s;
  s.with_geometry = true;
  s.geometry.field_length = 12000;
  s.geometry.field_width = 9000;
  s.geometry.goal_width = 1800;
  s.geometry.goal_depth = 180;
  s.geometry.boundary_width = 300;
  s.geometry.ball_radius = 21.5F;
  s.balls.push_back({0, 6000, 0, 0, 1});  // on their goal line
  RawDetection d;
  // Before any geometry, a detection is dropped, not taken at scale 1 (counted).
  s.with_geometry = false;
  const std::string early = encode_ssl(s);
  EXPECT_EQ(dec.decode(early.data(), early.size(), kSecond, d), SslDecoder::Result::nothing);
  EXPECT_EQ(dec.stats().unfitted, 1u);
  EXPECT_EQ(dec.stats().detections, 0u);
  s.with_geometry = true;
  const std::string bytes = encode_ssl(s);
  ASSERT_EQ(dec.decode(bytes.data(), bytes.size(), kSecond, d), SslDecoder::Result::detection);
  EXPECT_EQ(dec.decode(early.data(), early.size(), kSecond, d), SslDecoder::Result::detection);
  EXPECT_EQ(dec.stats().unfitted, 1u);
  EXPECT_TRUE(dec.geometry().valid);
  EXPECT_EQ(dec.geometry().field_length, 12000);
  EXPECT_EQ(dec.geometry().goal_width, 1800);
  EXPECT_FLOAT_EQ(dec.geometry().ball_radius, 21.5F);
  EXPECT_EQ(dec.geometry().updates, 1u);
  EXPECT_FLOAT_EQ(dec.scale(), 2740.0F / 12000.0F);
  EXPECT_NEAR(d.balls[0].x, 2740, 1e-3);  // their goal line maps onto ours
  (void)dec.decode(bytes.data(), bytes.size(), kSecond, d);
  EXPECT_EQ(dec.geometry().updates, 1u);  // the same geometry again is no change
  EXPECT_EQ(dec.stats().geometry, 2u);
}

// What a geometry means for the behaviour frame is said once, and again when it changes.
// What a first geometry of a vision field `length` x `width` says at `scale` (0: fitted); "-" for nothing.
std::string geometry_said(std::int32_t length, std::int32_t width, float scale) {
  SslGeometry g;
  g.valid = length > 0;
  g.field_length = length;
  g.field_width = width;
  g.updates = 1;
  std::uint32_t said = 0;
  const auto news = geometry_news(g, {2740, 1520, scale, false}, said);
  return news ? (news->warning ? "warning: " : "") + news->line : "-";
}

TEST(SslDecoder, AGeometrySaysTheScaleItIsFittedAtOrThatTheConfiguredOneDoesNotFit) {
  EXPECT_EQ(geometry_said(12000, 9000, 0),  // grSim's division A
            "the vision field is 12000 x 9000 mm (geometry packet): fitted onto the behaviour field, 2740 x 1520 mm, "
            "at scale 0.228; its width is 2055 mm there, the behaviour field's 1520 (the fields are not the same shape)");
  EXPECT_EQ(geometry_said(5480, 3040, 0), "the vision field is 5480 x 3040 mm (geometry packet): fitted onto the "
                                          "behaviour field, 2740 x 1520 mm, at scale 0.5");
  // Configured: the common mistake, grSim's field at scale 1, is a warning with the scale that fits.
  EXPECT_EQ(geometry_said(12000, 9000, 1),
            "warning: the vision field is 12000 x 9000 mm (geometry packet): at <vision scale=\"1\"> it is 12000 x "
            "9000 mm in the behaviour frame, whose <field> is 2740 x 1520 mm: scale=\"0.228\" puts its length onto it, "
            "scale=\"0\" fits it from the geometry");
  EXPECT_EQ(geometry_said(2750, 1500, 1),  // within 10 %
            "the vision field is 2750 x 1500 mm (geometry packet): at scale 1, the behaviour field's 2740 x 1520 mm");
  // A fit no frame takes (a field of a millimetre) is a warning; an invalid geometry is nothing.
  EXPECT_EQ(geometry_said(1, 1, 0), "warning: the vision field is 1 x 1 mm (geometry packet): the behaviour field, "
                                    "2740 x 1520 mm, would take a scale of 2740, outside 0.001 to 1000: is the "
                                    "geometry packet right? <vision scale> gives one instead of the fit");
  EXPECT_EQ(geometry_said(0, 0, 0), "-");
  // Said once, and again when the geometry changes.
  SslGeometry g;
  g.valid = true;
  g.field_length = 12000;
  g.field_width = 9000;
  g.updates = 1;
  std::uint32_t said = 0;
  EXPECT_TRUE(geometry_news(g, {2740, 1520, 0, false}, said));
  EXPECT_EQ(said, 1u);
  EXPECT_FALSE(geometry_news(g, {2740, 1520, 0, false}, said));
  g.updates = 2;
  g.field_length = 9000;
  g.field_width = 6000;
  const auto news = geometry_news(g, {2740, 1520, 0, false}, said);
  ASSERT_TRUE(news);
  EXPECT_NE(news->line.find("9000 x 6000 mm"), std::string::npos) << news->line;
}

TEST(SslDecoder, KeepsWhatADetectionCanHoldAndCountsTheRest) {
  SslDecoder dec({});
  SslScene s;
  for (int i = 0; i < 12; ++i) s.balls.push_back({0, static_cast<float>(i), 0, 0, 0.05F * static_cast<float>(i)});
  s.blue.push_back({3, 0, 0, 0, 1});
  s.blue.push_back({16, 0, 0, 0, 1});  // no such robot slot: ids are 0..15
  s.yellow.push_back({15, 0, 0, 0, 1});
  const std::string bytes = encode_ssl(s);
  RawDetection d;
  ASSERT_EQ(dec.decode(bytes.data(), bytes.size(), kSecond, d), SslDecoder::Result::detection);
  ASSERT_EQ(d.ball_count, 8);
  for (int k = 0; k < 8; ++k) {  // the most confident first
    EXPECT_NEAR(d.balls[k].confidence, 0.05 * (11 - k), 1e-6) << k;
  }
  EXPECT_EQ(d.blue_count, 1);
  EXPECT_EQ(d.yellow_count, 1);
  EXPECT_EQ(dec.stats().dropped_objects, 4u + 1u);
  // Balls of equal confidence keep the sender's order.
  SslScene same;
  for (int i = 0; i < 5; ++i) same.balls.push_back({0, 100.0F * static_cast<float>(i), 0, 0, i == 3 ? 0.9F : 0.5F});
  const std::string same_bytes = encode_ssl(same);
  ASSERT_EQ(dec.decode(same_bytes.data(), same_bytes.size(), kSecond, d), SslDecoder::Result::detection);
  ASSERT_EQ(d.ball_count, 5);
  const float order[] = {300, 0, 100, 200, 400};
  const float half = 2740.0F / 2;  // the behaviour frame's origin is at a corner
  for (int k = 0; k < 5; ++k) EXPECT_FLOAT_EQ(d.balls[k].x - half, order[k]) << k;
}

// The vision thread is not real-time, yet nothing on its way need allocate once protobuf's reused
// message has grown to what the packets hold: not the decode (std::stable_sort of the balls took
// a heap buffer for every packet with a ball), not the perceptual filter.
TEST(SslDecoder, AStreamOfPacketsAllocatesNothingOnceTheMessageHasGrown) {
  std::vector<std::string> packets;
  for (int f = 0; f < 60; ++f) {
    SslScene s;
    s.camera_id = static_cast<std::uint32_t>(f % 4);
    s.t_capture = f / 60.0;
    s.t_sent = s.t_capture + 0.004;
    for (int b = 0; b < f % 4; ++b) s.balls.push_back({0, 10.0F * static_cast<float>(f + b), 0, 0, 0.2F * static_cast<float>(b + 1)});
    for (std::uint32_t id = 0; id < static_cast<std::uint32_t>(f % 9); ++id) {
      s.blue.push_back({id, 100.0F * static_cast<float>(id), 5.0F * static_cast<float>(f), 0.1F * static_cast<float>(f), 1});
      s.yellow.push_back({id, -100.0F * static_cast<float>(id), 5.0F * static_cast<float>(f), 0, 0.8F});
    }
    packets.push_back(encode_ssl(s));
  }
  SslDecoder dec({});
  PerceptualFilter filter{config::PerceptionConfig{}};
  RawDetection d;
  const auto stream = [&](std::int64_t from_ns) {
    for (std::size_t i = 0; i < packets.size(); ++i) {
      const std::int64_t now = from_ns + static_cast<std::int64_t>(i) * kSecond / 60;
      if (dec.decode(packets[i].data(), packets[i].size(), now, d) == SslDecoder::Result::detection) filter.add(d);
      const shm::WorldFrame w = filter.frame(now);
      ASSERT_LE(w.frame_number, 2 * packets.size());
    }
  };
  stream(kSecond);  // the message grows
  test::AllocationCounter::reset();
  {
    test::CountAllocations counting;
    stream(3 * kSecond);
  }
  EXPECT_EQ(test::AllocationCounter::count(), 0U);
}

// Finite numbers in a packet can still be no place on a field: a geometry packet that says the
// field is 1 mm long scales every coordinate by 2740, and a robot at 1e36 mm overflows. Objects
// whose coordinates or orientation are not finite or absurd once transformed are dropped and counted.
TEST(SslDecoder, ObjectsThatAreNoPlaceOnAFieldAreDroppedAndCounted) {
  SslDecoder dec({2740, 1520, 0, false});
  SslScene s;
  s.with_geometry = true;
  s.geometry.field_length = 1;
  s.geometry.field_width = 1;
  s.balls.push_back({0, 1e36F, 0, 0, 1});   // overflows once scaled
  s.balls.push_back({0, 100, 0, 0, 0.5F});  // 274 mm from the centre: kept
  s.blue.push_back({1, 0, 0, 0, 1});
  s.blue.push_back({2, 0, 0, std::numeric_limits<float>::infinity(), 1});  // no orientation at all
  s.yellow.push_back({3, 1e5F, 0, 0, 1});  // 274 km: absurd
  const std::string bytes = encode_ssl(s);
  RawDetection d;
  ASSERT_EQ(dec.decode(bytes.data(), bytes.size(), kSecond, d), SslDecoder::Result::detection);
  ASSERT_EQ(d.ball_count, 1);
  EXPECT_FLOAT_EQ(d.balls[0].x, 1370 + 274000);
  ASSERT_EQ(d.blue_count, 1);
  EXPECT_EQ(d.blue[0].id, 1u);
  EXPECT_EQ(d.yellow_count, 0);
  EXPECT_EQ(dec.stats().dropped_objects, 3u);
}

TEST(SslDecoder, EverythingMalformedIsCountedAndDropped) {
  SslDecoder dec({});
  RawDetection d;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255);
  int malformed = 0;
  for (int i = 0; i < 200; ++i) {
    std::string junk(1 + static_cast<std::size_t>(i % 97), '\0');
    for (auto& c : junk) c = static_cast<char>(byte(rng));
    if (dec.decode(junk.data(), junk.size(), kSecond, d) == SslDecoder::Result::malformed) ++malformed;
  }
  EXPECT_GT(malformed, 190);  // a random byte string is almost never a valid wrapper
  const std::size_t before = dec.stats().malformed;
  std::size_t cuts = 0;
  for (std::size_t cut = 1; cut < sizeof kHandMade; cut += 7, ++cuts) {  // truncated packets
    EXPECT_EQ(dec.decode(kHandMade, cut, kSecond, d), SslDecoder::Result::malformed) << cut;
  }
  EXPECT_EQ(dec.decode("", 0, kSecond, d), SslDecoder::Result::malformed);  // an empty wrapper
  // A detection without its required camera id.
  const unsigned char no_camera[] = {0x0a, 0x02, 0x08, 0x07};
  EXPECT_EQ(dec.decode(no_camera, sizeof no_camera, kSecond, d), SslDecoder::Result::malformed);
  EXPECT_GT(dec.stats().malformed, before + 10);
  EXPECT_EQ(dec.stats().packets, 200u + cuts + 2);
}

TEST(VisionReceiver, ReceivesOn127001MergesCamerasAndDropsWhatIsWrong) {
  VisionReceiverConfig cfg;
  cfg.endpoint = {"127.0.0.1", 0, "0.0.0.0"};  // any free port
  cfg.max_datagram = 512;
  VisionReceiver rx(cfg);
  UdpSender tx({"127.0.0.1", rx.port(), "0.0.0.0"});
  // grSim style: one frame seen by two cameras; robot 3 near the axis is in both.
  for (std::uint32_t cam = 0; cam < 2; ++cam) {
    SslScene s;
    s.camera_id = cam;
    s.frame_number = 1;
    s.t_capture = 10.0;
    s.t_sent = 10.002;
    s.blue.push_back({3, 10.0F + static_cast<float>(cam) * 2, 0, 0, 1});
    s.balls.push_back({0, 500, 200, 0, 0.95F});
    if (cam == 1) s.yellow.push_back({1, -800, -300, 3.1F, 1});
    const std::string bytes = encode_ssl(s);
    ASSERT_TRUE(tx.send(bytes.data(), bytes.size()));
  }
  const std::string junk = "not a protobuf at all";
  ASSERT_TRUE(tx.send(junk.data(), junk.size()));
  const std::string big(2000, 'x');
  ASSERT_TRUE(tx.send(big.data(), big.size()));
  bool news = false;
  for (int i = 0; i < 20 && rx.stats().ssl.packets + rx.stats().oversized < 4; ++i) news |= rx.poll(50);
  EXPECT_TRUE(news);
  EXPECT_EQ(rx.stats().ssl.detections, 2u);
  EXPECT_EQ(rx.stats().ssl.malformed, 1u);
  EXPECT_EQ(rx.stats().oversized, 1u);
  EXPECT_EQ(rx.stats().ssl.cameras, 0b11u);
  const auto f = rx.frame(rt::monotonic_ns());
  EXPECT_EQ(f.blue[3].found, 1);
  EXPECT_NEAR(f.blue[3].x, 1370 + 11, 1.5);  // one robot, where the two cameras saw it
  EXPECT_EQ(f.yellow[1].found, 1);
  EXPECT_EQ(f.ball.found, 1);
  EXPECT_NEAR(f.ball.x, 1870, 1);
  int robots = 0;
  for (const auto& r : f.blue) robots += r.found;
  EXPECT_EQ(robots, 1);
}

// A frame says the scale its coordinates were made with, so motion can drive the robot in its own
// units: the configured one, or the one fitted from the geometry. A scale to be fitted makes no
// frame before a geometry came: at scale 1 its coordinates would be wrong by the fit.
TEST(VisionReceiver, FramesSayTheScaleTheirCoordinatesWereMadeWith) {
  const auto receive = [](VisionReceiver& rx, UdpSender& tx, bool geometry) {
    SslScene s;
    s.frame_number = 1;
    s.t_capture = s.t_sent = 10.0;
    s.blue.push_back({3, 1200, 0, 0, 1});
    s.with_geometry = geometry;
    s.geometry.field_length = 12000;
    s.geometry.field_width = 9000;
    const std::string bytes = encode_ssl(s);
    ASSERT_TRUE(tx.send(bytes.data(), bytes.size()));
    const std::uint64_t before = rx.stats().ssl.packets;
    for (int i = 0; i < 20 && rx.stats().ssl.packets == before; ++i) (void)rx.poll(50);
    ASSERT_EQ(rx.stats().ssl.packets, before + 1);
  };
  VisionReceiverConfig cfg;
  cfg.endpoint = {"127.0.0.1", 0, "0.0.0.0"};
  cfg.transform.scale = 0;  // fit
  VisionReceiver fitted(cfg);
  UdpSender to_fitted({"127.0.0.1", fitted.port(), "0.0.0.0"});
  receive(fitted, to_fitted, false);
  EXPECT_EQ(fitted.stats().frames, 0u);
  EXPECT_EQ(fitted.stats().ssl.unfitted, 1u);
  EXPECT_EQ(fitted.stats().ssl.detections, 0u);
  EXPECT_EQ(fitted.frame(rt::monotonic_ns()).blue[3].found, 0);
  receive(fitted, to_fitted, true);  // grSim's geometry, every 120th frame
  auto f = fitted.frame(rt::monotonic_ns());
  EXPECT_EQ(fitted.stats().frames, 1u);
  EXPECT_FLOAT_EQ(f.scale, 2740.0F / 12000.0F);
  EXPECT_NEAR(f.blue[3].x, 1370 + 1200 * 2740.0F / 12000.0F, 0.5);
  cfg.transform.scale = 0.5F;  // configured: a geometry packet does not change it
  VisionReceiver fixed(cfg);
  UdpSender to_fixed({"127.0.0.1", fixed.port(), "0.0.0.0"});
  receive(fixed, to_fixed, true);
  f = fixed.frame(rt::monotonic_ns());
  EXPECT_EQ(f.scale, 0.5F);
  EXPECT_NEAR(f.blue[3].x, 1370 + 600, 0.5);
}

// A flood on the vision port cannot hold the vision thread (its frames, its stop): one poll takes
// at most kPerPoll datagrams, and the rest wait for the next. Before, a sender faster than the
// decoding kept one poll from ever returning.
TEST(VisionReceiver, OnePollTakesABoundedNumberOfDatagrams) {
  VisionReceiverConfig cfg;
  cfg.endpoint = {"127.0.0.1", 0, "0.0.0.0"};
  VisionReceiver rx(cfg);
  UdpSender tx({"127.0.0.1", rx.port(), "0.0.0.0"});
  SslScene s;
  s.t_capture = 10.0;
  s.t_sent = 10.002;
  s.balls.push_back({0, 500, 200, 0, 0.95F});
  for (int i = 0; i < 100; ++i) {
    s.frame_number = static_cast<std::uint32_t>(i);
    const std::string bytes = encode_ssl(s);
    ASSERT_TRUE(tx.send(bytes.data(), bytes.size()));
  }
  EXPECT_TRUE(rx.poll(0));
  EXPECT_EQ(rx.stats().ssl.packets, static_cast<std::uint64_t>(VisionReceiver::kPerPoll));
  EXPECT_TRUE(rx.poll(0));
  EXPECT_EQ(rx.stats().ssl.packets, 100U) << "the rest at the next poll";
  EXPECT_FALSE(rx.poll(0));
}

// Two vision systems on one group and port (two fields of one lab): the frames come from one
// sender only, by address (a restarted ssl-vision sends from another port); the other's
// datagrams are counted and dropped and its address kept. Loopback has all of 127/8, so the
// senders are 127.0.0.2, .3 and .4, each sending to 127.0.0.1.
TEST(VisionReceiver, TakesTheFramesOfOneVisionSystemAndDropsAnothersOnTheSameGroup) {
  const auto scene = [](float ball_x, std::uint32_t frame = 1) {
    SslScene s;
    s.frame_number = frame;
    s.t_capture = s.t_sent = frame;
    s.balls.push_back({0, ball_x, 0, 0, 1});
    return encode_ssl(s);
  };
  const auto drain = [](VisionReceiver& rx, std::uint64_t datagrams) {
    for (int i = 0; i < 40; ++i) {
      const auto& st = rx.stats();
      if (st.ssl.packets + st.oversized + st.foreign >= datagrams) break;
      (void)rx.poll(50);
    }
  };
  VisionReceiverConfig cfg;
  cfg.endpoint = {"127.0.0.1", 0, "0.0.0.0"};
  {
    VisionReceiver rx(cfg);
    EXPECT_EQ(rx.stats().sender, 0u);
    UdpSender garbage({"127.0.0.1", rx.port(), "127.0.0.3"});
    UdpSender ours({"127.0.0.1", rx.port(), "127.0.0.2"});
    UdpSender theirs({"127.0.0.1", rx.port(), "127.0.0.4"});
    // Garbage first does not choose the sender; the first wrapper packet does.
    ASSERT_TRUE(garbage.send("junk", 4));
    drain(rx, 1);
    EXPECT_EQ(rx.stats().ssl.malformed, 1u);
    EXPECT_EQ(rx.stats().sender, 0u);
    const std::string a = scene(100);
    ASSERT_TRUE(ours.send(a.data(), a.size()));
    drain(rx, 2);
    EXPECT_EQ(rx.stats().sender, 0x7f000002u);
    EXPECT_FALSE(rx.stats().sender_configured);
    const std::string b = scene(-900);
    for (int i = 0; i < 3; ++i) ASSERT_TRUE(theirs.send(b.data(), b.size()));
    ASSERT_TRUE(garbage.send("junk", 4));
    drain(rx, 6);
    EXPECT_EQ(rx.stats().foreign, 4u);
    EXPECT_EQ(rx.stats().other_sender, 0x7f000003u);  // the latest other sender
    EXPECT_EQ(rx.stats().ssl.detections, 1u);           // theirs were not decoded
    EXPECT_EQ(rx.stats().ssl.malformed, 1u);
    EXPECT_NEAR(rx.frame(rt::monotonic_ns()).ball.x, 1370 + 100, 1);
    // Ours restarted: another socket, another port, the same address: taken.
    UdpSender restarted({"127.0.0.1", rx.port(), "127.0.0.2"});
    const std::string c = scene(100, 2);
    ASSERT_TRUE(restarted.send(c.data(), c.size()));
    drain(rx, 7);
    EXPECT_EQ(rx.stats().ssl.detections, 2u);
    EXPECT_EQ(rx.stats().foreign, 4u);
    EXPECT_EQ(describe_sender(rx.stats().sender, false), "127.0.0.2 (the first heard)");
    EXPECT_EQ(describe_foreign(rx.stats().foreign, rx.stats().other_sender, rx.stats().sender, false),
              "4 datagrams from another sender (127.0.0.3) dropped: two vision systems send to this group and "
              "port, and the frames come from the first heard (127.0.0.2); say which is this field's with "
              "<vision sender=\"...\">");
  }
  {
    // The configured sender only, even when another is heard first.
    cfg.sender = "127.0.0.4";
    VisionReceiver rx(cfg);
    EXPECT_EQ(rx.stats().sender, 0x7f000004u);
    EXPECT_TRUE(rx.stats().sender_configured);
    UdpSender ours({"127.0.0.1", rx.port(), "127.0.0.2"});
    UdpSender theirs({"127.0.0.1", rx.port(), "127.0.0.4"});
    const std::string a = scene(100);
    const std::string b = scene(-900);
    ASSERT_TRUE(ours.send(a.data(), a.size()));
    ASSERT_TRUE(theirs.send(b.data(), b.size()));
    drain(rx, 2);
    EXPECT_EQ(rx.stats().foreign, 1u);
    EXPECT_EQ(rx.stats().ssl.detections, 1u);
    EXPECT_NEAR(rx.frame(rt::monotonic_ns()).ball.x, 1370 - 900, 1);
    EXPECT_EQ(describe_foreign(1, 0x7f000002u, 0x7f000004u, true),
              "1 datagram from another sender (127.0.0.2) dropped: not the configured <vision sender=\"127.0.0.4\">");
  }
  // Each other sender is warned about once, however their datagrams interleave.
  ForeignSenders said;
  EXPECT_TRUE(said.first_time(0x7f000003u));
  EXPECT_TRUE(said.first_time(0x7f000004u));
  EXPECT_FALSE(said.first_time(0x7f000003u));
  EXPECT_FALSE(said.first_time(0x7f000004u));
  for (std::uint32_t a = 10; a < 10 + ForeignSenders::kKept; ++a) (void)said.first_time(a);
  EXPECT_FALSE(said.first_time(0x0a000001u)) << "past the kept ones, no more";
  cfg.sender = "vision-pc";
  EXPECT_THROW(VisionReceiver{cfg}, std::runtime_error);
  EXPECT_EQ(describe_sender(0, false), "none yet");
  try {
    UdpSender nowhere({"127.0.0.1", 9, "192.0.2.1"});  // an address this machine does not have
    ADD_FAILURE() << "bound to an address that is not this machine's";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot send from 192.0.2.1"), std::string::npos) << e.what();
  }
}

// A camera that stops while the others send is said, by id; so are all of them stopping.
TEST(VisionReceiver, ACameraThatStopsSendingIsSaidByItsId) {
  VisionReceiverConfig cfg;
  cfg.endpoint = {"127.0.0.1", 0, "0.0.0.0"};
  VisionReceiver rx(cfg);
  UdpSender tx({"127.0.0.1", rx.port(), "0.0.0.0"});
  for (std::uint32_t cam : {0u, 3u}) {
    SslScene s;
    s.camera_id = cam;
    s.frame_number = 1;
    s.t_capture = s.t_sent = 1.0;
    const std::string bytes = encode_ssl(s);
    ASSERT_TRUE(tx.send(bytes.data(), bytes.size()));
  }
  for (int i = 0; i < 20 && rx.stats().ssl.detections < 2; ++i) (void)rx.poll(50);
  const std::int64_t now = rt::monotonic_ns();
  EXPECT_EQ(rx.stats().cameras, 0b1001u);
  EXPECT_EQ(silent_cameras(rx.stats(), now), 0u);
  // Camera 3 last sent 1.5 s before camera 0.
  VisionStats s = rx.stats();
  s.camera_last_ns[0] = now;
  s.camera_last_ns[3] = now - 1'500'000'000;
  EXPECT_EQ(silent_cameras(s, now), 0b1000u);
  EXPECT_EQ(describe_silent_cameras(0b1000u, s.cameras, 1000),
            "camera 3 has sent no detection for over 1 s while the others send: its part of the field is not seen "
            "(a camera stopped: its cable, its driver, ssl-vision's capture of it)");
  EXPECT_EQ(silent_cameras(s, now + 1'000'000'000), 0b1001u);
  EXPECT_EQ(describe_silent_cameras(0b1001u, 0b1001u, 1000),
            "cameras 0 3 silent for over 1 s: the vision system sends no detections (is ssl-vision running, its "
            "capture started?)");
  EXPECT_EQ(describe_silent_cameras(0, 0b1001u, 1000), "");
  EXPECT_EQ(camera_list(0), "none");
}

// <vision camera_silent_ms> is what makes a camera silent, and what the warning says.
TEST(VisionReceiver, ACameraIsSilentAfterTheConfiguredTime) {
  config::SystemConfig sys;
  sys.vision.address = "127.0.0.1";
  sys.vision.port = 0;
  sys.vision.camera_silent_us = 2'500'000;
  VisionReceiver rx(vision_receiver_config(sys));
  EXPECT_EQ(rx.stats().camera_silent_ns, 2'500'000'000);
  VisionStats s = rx.stats();
  s.cameras = 0b11u;
  const std::int64_t now = 100'000'000'000;
  s.camera_last_ns[0] = now;
  s.camera_last_ns[1] = now - 2'000'000'000;  // silent after 1 s, not after 2.5 s
  EXPECT_EQ(silent_cameras(s, now), 0u);
  s.camera_last_ns[1] = now - 2'500'000'000;
  EXPECT_EQ(silent_cameras(s, now), 0b10u);
  EXPECT_EQ(describe_silent_cameras(0b10u, 0b11u, 2500).rfind("camera 1 has sent no detection for over 2.5 s while", 0),
            0U);
  EXPECT_EQ(describe_silent_cameras(0b11u, 0b11u, 500).rfind("cameras 0 1 silent for over 0.5 s: ", 0), 0U);
  EXPECT_EQ(seconds_text(2000), "2 s");
  EXPECT_EQ(seconds_text(2250), "2.25 s");
  EXPECT_EQ(seconds_text(60'000), "60 s");
}

TEST(Udp, MulticastIsRecognisedAndBadAddressesAreRefusedClearly) {
  EXPECT_TRUE(is_multicast("224.5.23.2"));
  EXPECT_FALSE(is_multicast("127.0.0.1"));
  EXPECT_FALSE(is_multicast("not an address"));
  try {
    UdpReceiver r({"localhost", 10006, "0.0.0.0"});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'localhost' is not an IPv4 address"), std::string::npos) << e.what();
  }
  // A multicast group is joined on the interface named by its address (nothing is sent): one that
  // is no interface of this machine is said so.
  UdpReceiver group({"224.5.23.2", 0, "127.0.0.1"});
  EXPECT_GT(group.port(), 0);
  try {
    UdpReceiver r({"224.5.23.2", 0, "192.0.2.1"});  // TEST-NET-1: no interface here
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot join multicast group 224.5.23.2 on interface 192.0.2.1 (is it the address "
                                     "of one of this machine's network interfaces? `ip -4 addr` lists them): No such "
                                     "device");
  }
  UdpReceiver first({"127.0.0.1", 0, "0.0.0.0"});
  EXPECT_GT(first.port(), 0);
  EXPECT_NE(first.describe().find("UDP 127.0.0.1:"), std::string::npos);
  // A port another process holds without sharing it: said, with how to find that process.
  const int taken = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(taken, 0);
  sockaddr_in at{};
  at.sin_family = AF_INET;
  at.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(taken, reinterpret_cast<const sockaddr*>(&at), sizeof at), 0);
  socklen_t len = sizeof at;
  ASSERT_EQ(::getsockname(taken, reinterpret_cast<sockaddr*>(&at), &len), 0);
  const std::uint16_t port = ntohs(at.sin_port);
  try {
    UdpReceiver second({"127.0.0.1", port, "0.0.0.0"});
    ADD_FAILURE() << "bound a port that is taken";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot listen on UDP 127.0.0.1:" + std::to_string(port) +
                                         ": Address already in use (another process has the port without sharing it: "
                                         "`ss -ulpn 'sport = :" + std::to_string(port) + "'` names it)");
  }
  ::close(taken);
}

}  // namespace
}  // namespace archangel::drivers
