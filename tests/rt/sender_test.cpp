// Sender threads' work, one interval at a time (tick() with chosen times): durations hold back the
// next command, keep-alive and stop on starvation, latest-only sequencing, several robots on one
// sender, and the stops written at shutdown.
#include <gtest/gtest.h>

#include <vector>

#include <archangel/rt/sender.hpp>

namespace archangel::rt {
namespace {

constexpr std::int64_t kMs = 1'000'000;

// Records what it is asked to write; can be told to refuse.
class RecordingTransport final : public Transport {
 public:
  WriteStatus write(const shm::Command& c) noexcept override {
    if (refuse > 0) {
      --refuse;
      return WriteStatus::would_block;
    }
    written.push_back(c);
    return WriteStatus::ok;
  }
  [[nodiscard]] const char* describe() const noexcept override { return "recording"; }
  std::vector<shm::Command> written;
  int refuse = 0;
};

shm::Command cmd(std::uint64_t seq, std::uint16_t robot = 0, std::uint32_t duration_us = 0) {
  shm::Command c;
  c.kind = shm::CommandKind::velocity;
  c.sequence = seq;
  c.robot = robot;
  c.duration_us = duration_us;
  c.vx = 100;
  return c;
}

struct Rig {
  explicit Rig(SequencerConfig seq = {0, 500 * kMs, 1000 * kMs}, std::size_t robots = 1) {
    std::vector<SenderRobot> spec;
    for (std::size_t i = 0; i < robots; ++i) {
      queues.push_back(std::make_unique<RobotCommandQueue>());
      spec.push_back({i, queues.back().get(), &transport, seq});
    }
    sender = std::make_unique<Sender>("tx", 20 * kMs, spec);
  }
  RecordingTransport transport;
  std::vector<std::unique_ptr<RobotCommandQueue>> queues;
  std::unique_ptr<Sender> sender;
};

TEST(Sender, SendsTheLatestCommandEachInterval) {
  Rig rig;
  rig.queues[0]->push(cmd(1));
  rig.queues[0]->push(cmd(2));  // two control cycles per sender interval: latest only
  rig.sender->tick(0);
  ASSERT_EQ(rig.transport.written.size(), 1u);
  EXPECT_EQ(rig.transport.written[0].sequence, 2u);
  rig.queues[0]->push(cmd(3));
  rig.sender->tick(20 * kMs);
  ASSERT_EQ(rig.transport.written.size(), 2u);
  EXPECT_EQ(rig.transport.written[1].sequence, 3u);
  EXPECT_EQ(rig.sender->stats(0).writes.load(), 2u);
}

TEST(Sender, ADurationHoldsBackTheNextCommandUntilItHasRun) {
  Rig rig;
  rig.queues[0]->push(cmd(1, 0, 150'000));  // a 150 ms kick
  rig.sender->tick(0);
  for (std::int64_t t = 20; t < 150; t += 20) {
    rig.queues[0]->push(cmd(static_cast<std::uint64_t>(t)));
    rig.sender->tick(t * kMs);
  }
  ASSERT_EQ(rig.transport.written.size(), 1u);  // nothing while the kick runs
  rig.sender->tick(160 * kMs);
  ASSERT_EQ(rig.transport.written.size(), 2u);
  EXPECT_EQ(rig.transport.written[1].sequence, 140u);  // the newest waiting one (latest only)
}

TEST(Sender, WithSequencingQueuedCommandsRunInOrder) {
  Rig rig({3, 500 * kMs, 1000 * kMs});
  rig.queues[0]->push(cmd(1, 0, 40'000));
  rig.queues[0]->push(cmd(2, 0, 40'000));
  rig.queues[0]->push(cmd(3, 0, 40'000));
  for (std::int64_t t = 0; t <= 120; t += 20) rig.sender->tick(t * kMs);
  ASSERT_EQ(rig.transport.written.size(), 3u);
  EXPECT_EQ(rig.transport.written[0].sequence, 1u);
  EXPECT_EQ(rig.transport.written[1].sequence, 2u);
  EXPECT_EQ(rig.transport.written[2].sequence, 3u);
}

TEST(Sender, StarvationSendsKeepAlivesThenAStop) {
  Rig rig({0, 300 * kMs, 1000 * kMs});
  rig.queues[0]->push(cmd(1));
  for (std::int64_t t = 0; t <= 1200; t += 20) rig.sender->tick(t * kMs);
  const auto& w = rig.transport.written;
  ASSERT_GE(w.size(), 4u);
  EXPECT_EQ(w[0].kind, shm::CommandKind::velocity);
  EXPECT_EQ(w[1].kind, shm::CommandKind::keep_alive);  // at 300 ms
  EXPECT_EQ(w.back().kind, shm::CommandKind::stop);    // at 1 s without a new command
  EXPECT_EQ(rig.sender->stats(0).keep_alives.load(), 3u);  // 300, 600, 900 ms
  EXPECT_EQ(rig.sender->stats(0).starvation_stops.load(), 1u);
  const auto n = w.size();
  rig.sender->tick(1300 * kMs);  // a stopped robot is not sent anything more
  EXPECT_EQ(w.size(), n);
}

TEST(Sender, OneSenderServesSeveralRobotsAndStopsThemAllAtShutdown) {
  Rig rig({0, 500 * kMs, 1000 * kMs}, 3);
  for (std::uint16_t r = 0; r < 3; ++r) rig.queues[r]->push(cmd(10 + r, r));
  rig.sender->tick(0);
  ASSERT_EQ(rig.transport.written.size(), 3u);
  rig.transport.refuse = 2;  // the tower is busy twice: retried
  rig.sender->write_stops(5 * kMs);
  const auto& w = rig.transport.written;
  ASSERT_EQ(w.size(), 6u);
  for (std::uint16_t r = 0; r < 3; ++r) {
    const auto& stop = w[3 + r];
    EXPECT_EQ(stop.kind, shm::CommandKind::stop);
    EXPECT_EQ(stop.robot, r);
    EXPECT_EQ(stop.sequence, 11u + r);  // after the robot's last command
    EXPECT_EQ(rig.sender->stats(r).final_stop_written.load(), 1);
  }
  EXPECT_EQ(rig.sender->stats(0).would_block.load(), 2u);
}

}  // namespace
}  // namespace archangel::rt
