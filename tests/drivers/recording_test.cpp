// Recordings: what the writer writes the reader reads back exactly; every kind of damage is
// reported with where and what, keeping the intact frames; replay is deterministic.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/parse.hpp>
#include <archangel/config/system.hpp>
#include <archangel/drivers/recording.hpp>

#include "test_paths.hpp"

namespace archangel::drivers {
namespace {

namespace fs = std::filesystem;

shm::WorldFrame frame(std::uint64_t n) {
  shm::WorldFrame f;
  f.frame_number = n;
  f.capture_time_ns = 1'000'000'000 + static_cast<std::int64_t>(n) * 16'666'667;
  f.ball.found = 1;
  f.ball.x = 1500.0F + static_cast<float>(n);
  f.ball.y = 760;
  f.blue[0].found = 1;
  f.blue[0].x = 700.0F + 5.0F * static_cast<float>(n);
  f.blue[0].y = 760;
  return f;
}

// The scene's first n frames.
std::vector<shm::WorldFrame> first_frames(std::uint64_t n) {
  std::vector<shm::WorldFrame> v;
  for (std::uint64_t i = 0; i < n; ++i) v.push_back(frame(i));
  return v;
}

struct TempFile {
  std::string path = (fs::temp_directory_path() / ("archangel-rec-" + std::to_string(::getpid()) + ".rec")).string();
  ~TempFile() { fs::remove(path); }
  std::vector<unsigned char> bytes() const {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
  }
  void write(const std::vector<unsigned char>& b) const {
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  }
};

void record(const TempFile& t, int n) {
  RecordingWriter w(t.path);
  for (int i = 0; i < n; ++i) ASSERT_TRUE(w.write(frame(static_cast<std::uint64_t>(i))));
  ASSERT_TRUE(w.close());
  EXPECT_EQ(w.frames(), static_cast<std::uint64_t>(n));
}

TEST(Recording, RoundTripsEveryByte) {
  TempFile t;
  record(t, 20);
  const Recording r = read_recording(t.path);
  EXPECT_EQ(r.error, "");
  ASSERT_EQ(r.frames.size(), 20U);
  for (std::size_t i = 0; i < 20; ++i) {
    const auto want = frame(i);
    EXPECT_EQ(std::memcmp(&r.frames[i], &want, sizeof want), 0) << i;
  }
  EXPECT_EQ(fs::file_size(t.path), kRecordingHeaderBytes + 20 * kRecordBytes);
}

TEST(Recording, ATruncatedTailKeepsTheCompleteFramesAndSaysWhere) {
  TempFile t;
  record(t, 5);
  auto b = t.bytes();
  b.resize(b.size() - 10);
  t.write(b);
  const Recording r = read_recording(t.path);
  EXPECT_EQ(r.frames.size(), 4U);
  EXPECT_EQ(r.error, t.path + ": byte " + std::to_string(kRecordingHeaderBytes + 4 * kRecordBytes) +
                         ": truncated: the last frame has " + std::to_string(kRecordBytes - 10) + " of its " +
                         std::to_string(kRecordBytes) + " bytes; the 4 complete frames before it are kept");
}

TEST(Recording, ACorruptFrameStopsThereAndKeepsTheFramesBefore) {
  TempFile t;
  record(t, 5);
  auto b = t.bytes();
  b[kRecordingHeaderBytes + 2 * kRecordBytes + 100] ^= 0x10;
  t.write(b);
  const Recording r = read_recording(t.path);
  EXPECT_EQ(r.frames.size(), 2U);
  EXPECT_NE(r.error.find("byte " + std::to_string(kRecordingHeaderBytes + 2 * kRecordBytes) +
                         ": frame 2 is corrupt (CRC mismatch)"),
            std::string::npos)
      << r.error;
}

TEST(Recording, HeadersThatAreNotOursAreRefused) {
  TempFile t;
  record(t, 1);
  const auto good = t.bytes();
  const auto error_with = [&](std::size_t at, unsigned char v) {
    auto b = good;
    b[at] = v;
    return parse_recording(b, "x.rec").error;
  };
  EXPECT_EQ(error_with(0, 'X'), "x.rec: not a recording (expected the magic \"ARCHREC\" at byte 0)");
  EXPECT_NE(error_with(8, 9).find("x.rec: byte 8: recording version 9: expected 1"), std::string::npos);
  EXPECT_NE(error_with(12, 0x05).find("byte 12: recorded on a machine of the other byte order"), std::string::npos);
  EXPECT_NE(error_with(16, 0x01).find("byte 16: frames of"), std::string::npos);
  EXPECT_NE(parse_recording(std::span<const unsigned char>(good.data(), 7), "x.rec").error.find("too short"),
            std::string::npos);
  EXPECT_NE(read_recording("/nonexistent/x.rec").error.find("cannot read recording /nonexistent/x.rec"),
            std::string::npos);
  EXPECT_EQ(read_recording("/tmp").error, "/tmp: not a regular file");
  EXPECT_THROW(RecordingWriter("/nonexistent/dir/x.rec"), std::runtime_error);
}

TEST(Recording, Crc32IsIeee) {
  const std::string check = "123456789";
  EXPECT_EQ(crc32(std::span<const unsigned char>(reinterpret_cast<const unsigned char*>(check.data()), check.size())),
            0xCBF43926U);
}

// The goal-scoring scenario and its behaviours, as replay is given them.
struct GoalScoring {
  std::optional<config::SystemConfig> cfg;
  std::optional<behaviours::Table> table;
  GoalScoring() {
    config::Diagnostics d;
    cfg = config::load_config(test::source_dir() + "/config/challenges/goal_scoring.xml", d);
    if (!cfg) throw std::runtime_error("goal_scoring.xml does not load");
    table = behaviours::compile(behaviours::load_behaviour_set(cfg->behaviour_paths, d), d, {});
    if (!table) throw std::runtime_error("the goal-scoring behaviours do not compile");
  }
};

TEST(Replay, SameFramesSameCommandsBitForBit) {
  const GoalScoring g;
  const auto& cfg = g.cfg;
  const auto& table = g.table;
  auto frames = first_frames(300);
  const ReplayResult a = replay(*cfg, *table, frames);
  const ReplayResult b = replay(*cfg, *table, frames);
  EXPECT_EQ(a.frames, 300U);
  EXPECT_EQ(a.hash, b.hash);
  EXPECT_EQ(a.moving, b.moving);
  EXPECT_GT(a.moving[0], 100U) << "the robot is driven";
  frames[150].ball.x += 1;  // one frame differs by a millimetre
  EXPECT_NE(replay(*cfg, *table, frames).hash, a.hash);
}

// A recording whose CRCs are intact can still be hostile (a bad writer, a crafted file): frames
// with NaN or absurd objects, capture times that go back or overflow. Replay counts what the
// controller refused and stays deterministic (fuzz_world_frames checks every command is finite).
TEST(Replay, HostileFramesAreCountedAndReplayStaysDeterministic) {
  const GoalScoring g;
  const auto& cfg = g.cfg;
  const auto& table = g.table;
  auto frames = first_frames(60);
  frames[10].ball.x = std::numeric_limits<float>::quiet_NaN();
  frames[11].blue[0].y = std::numeric_limits<float>::infinity();
  frames[12].obstacles[3] = {1, 0, 0, 3, 1e9F, 0, 0, 0, 0, 0};
  frames[20].capture_time_ns = frames[5].capture_time_ns;  // back in time: 233 ms before the last cycle
  frames[30].capture_time_ns = std::numeric_limits<std::int64_t>::min();
  const ReplayResult a = replay(*cfg, *table, frames);
  EXPECT_EQ(a.frames, 60U);
  EXPECT_EQ(a.implausible_objects, 3U);
  EXPECT_EQ(a.stale_cycles, 2U);  // the frame from the past and the one from before time
  EXPECT_EQ(a.future_frames, 0U);  // replay's cycle time is the capture time: never ahead
  EXPECT_EQ(replay(*cfg, *table, frames).hash, a.hash);
  EXPECT_GT(a.moving[0], 30U) << "the other frames still drive the robot";
}

// A behaviour author's question: where does my changed set first decide otherwise on this
// recording, and why? Here kickForward may kick only within 150 mm of the ball, not 200: the
// robot, closing in on the ball 4 mm a frame, kicks later.
TEST(Replay, AgainstAChangedBehaviourSetFindsTheFirstCycleThatDiffersAndWhy) {
  const GoalScoring g;
  const auto frames = first_frames(300);
  const ReplayDifference same = first_difference(*g.cfg, *g.table, *g.table, frames);
  EXPECT_FALSE(same.differs);
  EXPECT_EQ(same.frames, 300U);

  const fs::path dir = fs::temp_directory_path() / ("archangel-against-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const auto& e : fs::directory_iterator(test::library_dir() + "/goal_scoring")) {
    std::ifstream in(e.path());
    std::ostringstream whole;
    whole << in.rdbuf();
    std::string text = whole.str();
    if (e.path().filename() == "kickForward.xml") {
      const auto at = text.find("<robot within=\"200\">");
      ASSERT_NE(at, std::string::npos);
      text.replace(at, 21, "<robot within=\"150\">");
    }
    std::ofstream(dir / e.path().filename()) << text;
  }
  config::Diagnostics d;
  const std::vector<std::string> paths{dir.string()};
  const auto changed = behaviours::compile(behaviours::load_behaviour_set(paths, d), d, {});
  fs::remove_all(dir);
  ASSERT_TRUE(changed);

  const ReplayDifference r = first_difference(*g.cfg, *g.table, *changed, frames);
  ASSERT_TRUE(r.differs);
  EXPECT_EQ(r.robot, "striker");
  EXPECT_EQ(r.capture_time_ns, frames[r.cycle].capture_time_ns);
  EXPECT_EQ(r.frames, r.cycle + 1);
  // The first: every command before it is the same on both sides, and that cycle's is not.
  const auto at = frames.begin() + static_cast<std::ptrdiff_t>(r.cycle);
  const std::vector<shm::WorldFrame> before(frames.begin(), at);
  EXPECT_EQ(replay(*g.cfg, *g.table, before).hash, replay(*g.cfg, *changed, before).hash);
  const std::vector<shm::WorldFrame> through(frames.begin(), at + 1);
  EXPECT_NE(replay(*g.cfg, *g.table, through).hash, replay(*g.cfg, *changed, through).hash);
  // Why: the configured set kicks, the changed one still aims; kickForward's candidate says so.
  ASSERT_FALSE(r.a.path.empty());
  ASSERT_FALSE(r.b.path.empty());
  EXPECT_EQ(r.a.path.back(), "kickForward/kick");
  EXPECT_NE(r.b.path.back(), "kickForward/kick");
  EXPECT_NE(r.a.intent.find("kick forward"), std::string::npos) << r.a.intent;
  const auto kick = [](const DecisionView& v) {
    for (const auto& c : v.candidates) {
      if (c.behaviour == "kickForward") return c.applicability;
    }
    return -1.0F;
  };
  EXPECT_FLOAT_EQ(kick(r.a), 0.45F);
  EXPECT_FLOAT_EQ(kick(r.b), 0.0F);
}

}  // namespace
}  // namespace archangel::drivers
