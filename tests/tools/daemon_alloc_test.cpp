// The daemon's real-time threads allocate nothing after start: the control thread (taking frames
// from iceoryx, stepping the engine, pushing commands and reports) and the sender threads (grSim
// packets over UDP; the SSL simulation protocol's commands, reading the simulator's answers back),
// counted over 4000 cycles at 1 kHz while SSL-Vision packets arrive on 127.0.0.1. The vision and
// main threads are not real-time and are not counted.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/parse.hpp>
#include <archangel/config/system.hpp>
#include <archangel/drivers/control_pc.hpp>
#include <archangel/drivers/links.hpp>
#include <archangel/drivers/ssl_vision.hpp>
#include <archangel/drivers/udp.hpp>
#include <archangel/rt/clock.hpp>

#include "alloc_counter.hpp"
#include "ssl_simulation_robot_control.pb.h"
#include "test_paths.hpp"
#include "udp_peer.hpp"

namespace archangel {
namespace {

using test::AllocationCounter;

TEST(DaemonRealtimeThreads, AllocateNothingOverThousandsOfCycles) {
  drivers::UdpReceiver grsim(drivers::UdpEndpoint{"127.0.0.1", 0, "0.0.0.0"});
  test::UdpPeer simulator;  // answers every command with an error and the robot's feedback
  std::uint16_t vision_port = 0;
  {
    drivers::UdpReceiver probe(drivers::UdpEndpoint{"127.0.0.1", 0, "0.0.0.0"});
    vision_port = probe.port();
  }
  const std::string src = test::source_dir();
  config::Diagnostics diags;
  auto cfg = config::parse_config("alloc.xml", R"(<archangel>
  <include file=")" + src + R"(/config/defaults.xml"/>
  <behaviours path=")" + src + R"(/behaviours/library/goal_scoring"/>
  <vision source="udp" address="127.0.0.1" port=")" + std::to_string(vision_port) + R"("/>
  <shm roudi="in_process" app_name="archangel_alloc"/>
  <control period_us="1000" vision_timeout_ms="200"/>
  <robot name="striker" team="blue" id="0" kind="ssl" root="shooting">
    <link type="grsim" address="127.0.0.1" port=")" + std::to_string(grsim.port()) + R"(" interval_ms="2"/>
  </robot>
  <robot name="keeper" team="blue" id="1" kind="ssl" root="shooting">
    <link type="ssl_sim" address="127.0.0.1" port=")" + std::to_string(simulator.port()) + R"(" interval_ms="2"/>
  </robot>
</archangel>)",
                                  "", diags);
  ASSERT_TRUE(cfg);
  const auto set = behaviours::load_behaviour_set(cfg->behaviour_paths, diags);
  const auto table = behaviours::compile(set, diags, {});
  ASSERT_TRUE(table);

  drivers::ControlPcOptions options;
  options.config_name = "alloc.xml";
  static std::atomic<int> armed_threads{0};
  options.on_rt_thread_start = [] {
    armed_threads.fetch_add(1);
    AllocationCounter::arm();
  };
  options.on_rt_thread_stop = [] { AllocationCounter::disarm(); };
  AllocationCounter::reset();
  drivers::ControlPc pc(*cfg, *table, options);
  (void)pc.start();
  sslsim::RobotControlResponse answer;
  answer.add_errors()->set_code("TEST");
  answer.add_feedback()->set_id(1);
  answer.mutable_feedback(0)->set_dribbler_ball_contact(true);
  std::atomic<bool> answering{true};
  std::thread sim([&] {
    const std::string bytes = answer.SerializeAsString();
    while (answering.load()) {
      if (simulator.receive(20)) simulator.answer(bytes);
    }
  });
  std::size_t news = 0;
  drivers::UdpSender vision(drivers::UdpEndpoint{"127.0.0.1", vision_port, "0.0.0.0"});
  const std::int64_t start = rt::monotonic_ns();
  std::uint32_t frame = 0;
  while (pc.runtime().control_stats().cycles.load() < 4000 && rt::monotonic_ns() - start < 20'000'000'000) {
    drivers::SslScene s;
    s.frame_number = ++frame;
    s.t_capture = static_cast<double>(rt::monotonic_ns() - start) * 1e-9;
    s.t_sent = s.t_capture;
    s.balls.push_back({0, 130, 0, 0, 1});
    s.blue.push_back({0, -670.0F + static_cast<float>(frame % 100), 0, 0, 1});
    const std::string bytes = drivers::encode_ssl(s);
    ASSERT_TRUE(vision.send(bytes.data(), bytes.size()));
    (void)pc.service();
    news += pc.link_news().size();
    rt::sleep_until(start + static_cast<std::int64_t>(frame) * 16'666'667);
  }
  pc.stop();
  answering = false;
  sim.join();
  EXPECT_EQ(AllocationCounter::count(), 0U);
  EXPECT_EQ(armed_threads.load(), 3) << "the control thread and the two senders were counted";
  EXPECT_GT(pc.status().robots[1].answers, 1000U) << "the simulator's answers were read";
  EXPECT_EQ(pc.status().robots[1].answer_errors, pc.status().robots[1].answers);
  EXPECT_EQ(pc.status().robots[1].ball_contact, static_cast<std::uint8_t>(drivers::BallContact::yes));
  EXPECT_EQ(news, 1U) << "the error, said once";
  EXPECT_GE(pc.status().cycles, 4000U);
  EXPECT_LT(pc.status().stale_cycles, 300U) << "frames arrived: the engine really ran";
  EXPECT_GT(pc.status().vision_frames, 100U);
  EXPECT_GT(pc.status().robots[0].writes, 1000U);
  int packets = 0;
  unsigned char buf[256];
  while (grsim.receive(buf, sizeof buf, 0).ready) ++packets;
  EXPECT_GT(packets, 1000);
}

}  // namespace
}  // namespace archangel
