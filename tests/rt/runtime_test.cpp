// The runtime with its real threads: commands flow from the control thread through the queues to
// the sender threads and their transports; stale vision stops every robot within one period after
// the timeout; stopping writes a stop to every robot. Timing bounds are tolerant (shared machine).
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <vector>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/parse.hpp>
#include <archangel/drivers/command_generators.hpp>
#include <archangel/rt/clock.hpp>
#include <archangel/rt/runtime.hpp>

#include "tables.hpp"

namespace archangel::rt {
namespace {

constexpr std::int64_t kMs = 1'000'000;

using test::table_of;

// Frames with both robots on the field; fresh (captured 5 ms ago) until cut() is called, after which
// it keeps handing out the last one, which ages.
class TestVision final : public VisionSource {
 public:
  bool latest(shm::WorldFrame& out) noexcept override {
    if (!cut_.load(std::memory_order_acquire)) {
      frame_.capture_time_ns = monotonic_ns() - 5 * kMs;
      ++frame_.frame_number;
      last_capture_.store(frame_.capture_time_ns, std::memory_order_release);
    }
    out = frame_;
    return true;
  }
  void cut() noexcept { cut_.store(true, std::memory_order_release); }
  [[nodiscard]] std::int64_t last_capture() const noexcept { return last_capture_.load(std::memory_order_acquire); }
  TestVision() {
    frame_.blue[0] = {1, 0, 0, 0, 500, 760, 0, 0, 0, 0};
    frame_.blue[1] = {1, 0, 0, 1, 500, 300, 0, 0, 0, 0};
  }

 private:
  shm::WorldFrame frame_{};
  std::atomic<bool> cut_{false};
  std::atomic<std::int64_t> last_capture_{0};
};

// Written by one sender thread, read by the test after the runtime has joined.
class RecordingTransport final : public Transport {
 public:
  WriteStatus write(const shm::Command& c) noexcept override {
    written.push_back(c);
    return WriteStatus::ok;
  }
  [[nodiscard]] const char* describe() const noexcept override { return "recording"; }
  std::vector<shm::Command> written;
};

struct Rig {
  Rig(std::int64_t period_ns, std::int64_t timeout_ns)
      : table(table_of(R"(<behaviour name="g"><applicability value="1"/><execute><goto><absolute_position x="2000" y="760"/></goto></execute></behaviour>)")),
        gen(kind),
        controller(table, timeout_ns) {
    behaviours::RobotContext ctx;
    behaviours::set_field(config::FieldConfig{}, ctx);
    behaviours::set_kind(kind, ctx);
    for (std::uint32_t id = 0; id < 2; ++id) {
      ctx.id = id;
      controller.add_robot("r" + std::to_string(id), ctx, behaviours::motion_params(kind, config::FieldConfig{}), gen);
      transports[id].written.reserve(100'000);
      links.push_back({&transports[id], SequencerConfig{0, 500 * kMs, 1000 * kMs}, "", 5 * kMs});
    }
    cfg.control = {period_ns, 0, Overrun::skip, 0};
    cfg.fifo_allowed = false;  // the test machine's scheduling is not what is tested here
  }
  behaviours::Table table;
  config::RobotKindConfig kind;
  drivers::KindCommandGenerator gen;
  Controller controller;
  TestVision vision;
  RecordingTransport transports[2];
  std::vector<RobotLink> links;
  RuntimeConfig cfg;
};

TEST(Runtime, CommandsFlowToEveryTransportAndStoppingStopsEveryRobot) {
  Rig rig(2 * kMs, 200 * kMs);
  Runtime rt(rig.controller, rig.vision, rig.links, rig.cfg);
  const std::int64_t started = monotonic_ns();
  EXPECT_TRUE(rt.start().empty());
  sleep_until(monotonic_ns() + 300 * kMs);
  rt.stop_and_join();
  // The stop takes effect by the end of stop_and_join(); this thread may itself wake late from
  // its sleep (a loaded machine), so the upper bound is the time that really passed.
  const std::int64_t elapsed = monotonic_ns() - started;
  const auto cycles = rt.control_stats().cycles.load();
  EXPECT_GT(cycles, 100u);  // 300 ms at 2 ms
  EXPECT_LE(cycles, static_cast<std::uint64_t>(elapsed / (2 * kMs)) + 1) << "never more cycles than periods";
  for (const auto& t : rig.transports) {
    ASSERT_GT(t.written.size(), 30u);  // a sender every 5 ms
    std::uint64_t last = 0;
    for (std::size_t i = 0; i + 1 < t.written.size(); ++i) {
      EXPECT_EQ(t.written[i].kind, shm::CommandKind::velocity);
      EXPECT_GT(t.written[i].sequence, last);  // latest only, never backwards
      last = t.written[i].sequence;
    }
    EXPECT_EQ(t.written.back().kind, shm::CommandKind::stop);  // written at shutdown
  }
  EXPECT_EQ(rig.transports[0].written.front().robot, 0);
  EXPECT_EQ(rig.transports[1].written.front().robot, 1);
  for (const auto& s : rt.senders()) EXPECT_EQ(s->stats(0).final_stop_written.load(), 1);
  EXPECT_NE(rt.summary().find("final stop written"), std::string::npos);
  EXPECT_EQ(rt.summary().find("NOT written"), std::string::npos);
}

TEST(Runtime, StaleVisionStopsEveryRobotWithinOnePeriodAfterTheTimeout) {
  constexpr std::int64_t kPeriod = 5 * kMs;
  constexpr std::int64_t kTimeout = 50 * kMs;
  Rig rig(kPeriod, kTimeout);
  Runtime rt(rig.controller, rig.vision, rig.links, rig.cfg);
  (void)rt.start();
  auto report = std::make_unique<CycleReport>();
  // Drain the reports while it runs; cut the vision after 100 ms.
  const std::int64_t cut_at = monotonic_ns() + 100 * kMs;
  bool cut = false;
  std::int64_t first_stale_wake = 0;
  std::uint64_t fresh_before = 0;
  const std::int64_t give_up = monotonic_ns() + 2000 * kMs;
  while (first_stale_wake == 0 && monotonic_ns() < give_up) {
    if (!cut && monotonic_ns() >= cut_at) {
      rig.vision.cut();
      cut = true;
    }
    while (rt.pop_report(*report)) {
      if (report->header.stale == 0) {
        ++fresh_before;
        continue;
      }
      if (first_stale_wake == 0) {
        first_stale_wake = report->header.wake_ns;
        ASSERT_EQ(report->header.robot_count, 2);
        for (int i = 0; i < 2; ++i) {
          EXPECT_EQ(report->robots[i].command.kind, shm::CommandKind::stop);
          EXPECT_EQ(report->robots[i].stopped, 1);
        }
      }
    }
    sleep_until(monotonic_ns() + 1 * kMs);
  }
  sleep_until(monotonic_ns() + 30 * kMs);  // let the senders send the stops
  rt.stop_and_join();
  ASSERT_GT(first_stale_wake, 0) << "never stopped";
  EXPECT_GT(fresh_before, 10u);
  const std::int64_t expired = rig.vision.last_capture() + kTimeout;  // the frame is too old from here
  EXPECT_GE(first_stale_wake, expired);
  // Within one period after the timeout (plus the wake-up latency of this shared machine).
  EXPECT_LE(first_stale_wake - expired, kPeriod + 5 * kMs);
  // The senders wrote stops (before shutdown's own stop) once the robots were stopped.
  for (const auto& t : rig.transports) {
    ASSERT_GE(t.written.size(), 2u);
    EXPECT_EQ(t.written[t.written.size() - 2].kind, shm::CommandKind::stop);
  }
  EXPECT_GT(rig.controller.stale_cycles(), 0u);
}

// Recording's input: with attach_frames a report carries its cycle's frame exactly when that frame
// is new (the first cycle that used it), so every cycle's input can be rebuilt from the reports.
TEST(Runtime, WithAttachFramesEachFrameIsCarriedOnceByTheFirstCycleThatUsedIt) {
  Rig rig(2 * kMs, 1000 * kMs);
  rig.cfg.attach_frames = true;
  Runtime rt(rig.controller, rig.vision, rig.links, rig.cfg);
  (void)rt.start();
  auto report = std::make_unique<CycleReport>();
  auto frame = std::make_unique<shm::WorldFrame>();
  std::uint64_t current = 0;  // frame_number of the newest frame carried
  std::uint64_t carried = 0;
  std::uint64_t reused = 0;   // cycles after the cut: they used the last frame again
  std::uint64_t distinct = 0;
  std::uint64_t last_number = ~0ULL;
  const std::int64_t cut_at = monotonic_ns() + 100 * kMs;
  const std::int64_t end = cut_at + 100 * kMs;
  bool cut = false;
  while (monotonic_ns() < end) {
    if (!cut && monotonic_ns() >= cut_at) {
      rig.vision.cut();
      cut = true;
    }
    while (rt.pop_report(*report, frame.get())) {
      const CycleHeader& h = report->header;
      ASSERT_EQ(h.have_frame, 1);
      if (h.frame_number != last_number) ++distinct;
      last_number = h.frame_number;
      if (h.frame_attached != 0) {
        ++carried;
        EXPECT_EQ(frame->frame_number, h.frame_number);
        EXPECT_NE(frame->frame_number, current) << "carried twice";
        current = frame->frame_number;
      } else {
        EXPECT_EQ(h.frame_number, current) << "a cycle used a frame no report carried";
        ++reused;
      }
    }
    sleep_until(monotonic_ns() + 1 * kMs);
  }
  rt.stop_and_join();
  EXPECT_EQ(rt.reports_dropped(), 0u);
  EXPECT_GT(carried, 20u);
  EXPECT_EQ(carried, distinct);
  EXPECT_GT(reused, 20u) << "after the cut every cycle uses the same frame";
}

// The rule behind it, and behind the lockstep recorder: no frame, nothing to carry; a frame until a
// report carried it (one that was not kept, as when the ring is full, leaves it to the next); then
// only another frame.
TEST(FrameAttacher, WantsEachFrameUntilAReportCarriedIt) {
  FrameAttacher a;
  EXPECT_FALSE(a.wants(nullptr));
  shm::WorldFrame f{};
  f.frame_number = 1;
  EXPECT_TRUE(a.wants(&f));
  EXPECT_TRUE(a.wants(&f)) << "not carried yet: the next report carries it";
  a.carried(f);
  EXPECT_FALSE(a.wants(&f));
  shm::WorldFrame g = f;
  g.ball.x += 1;
  EXPECT_TRUE(a.wants(&g)) << "any byte that differs is another frame";
  a.carried(g);
  EXPECT_TRUE(a.wants(&f));
}

TEST(Runtime, RefusesLinksThatDoNotFit) {
  Rig rig(2 * kMs, 200 * kMs);
  auto links = rig.links;
  links.pop_back();
  EXPECT_THROW(Runtime(rig.controller, rig.vision, links, rig.cfg), std::invalid_argument);
  links = rig.links;
  links[0].sender = links[1].sender = "tower";
  links[1].interval_ns = 7 * kMs;
  try {
    Runtime rt(rig.controller, rig.vision, links, rig.cfg);
    FAIL() << "different intervals on one sender were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sender 'tower' have different intervals"), std::string::npos) << e.what();
  }
  links[1].interval_ns = links[0].interval_ns;
  Runtime shared(rig.controller, rig.vision, links, rig.cfg);
  ASSERT_EQ(shared.senders().size(), 1u);
  EXPECT_EQ(shared.senders()[0]->robot_count(), 2u);
}

}  // namespace
}  // namespace archangel::rt
