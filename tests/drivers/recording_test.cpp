// Recordings: what the writer writes the reader reads back exactly; every kind of damage is
// reported with where and what, keeping the intact frames; replay is deterministic.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <stdexcept>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/parse.hpp>
#include <archangel/config/system.hpp>
#include <archangel/drivers/command_generators.hpp>
#include <archangel/drivers/recording.hpp>
#include <archangel/rt/controller.hpp>

#include "file_size_limit.hpp"
#include "test_paths.hpp"
#include "text_files.hpp"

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

// A file of its own for each TempFile, so two in one test do not share one.
std::string temp_recording_path() {
  static int made = 0;
  return (fs::temp_directory_path() /
          ("archangel-rec-" + std::to_string(::getpid()) + "-" + std::to_string(++made) + ".rec"))
      .string();
}

struct TempFile {
  std::string path = temp_recording_path();
  ~TempFile() { fs::remove(path); }
  std::vector<unsigned char> bytes() const {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
  }
  void write(const std::vector<unsigned char>& b) const {
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  }
};

// A node at `path` of the memory device `minor` (3: /dev/null's, 7: /dev/full's), so that a test that
// a writer leaves a device alone would, failing, remove its own node and not the machine's. Empty
// when it can be written; else why not (not root, a nodev file system), and no node is left.
std::string make_device_node(const std::string& path, unsigned minor) {
  if (::mknod(path.c_str(), S_IFCHR | 0600, ::makedev(1, minor)) != 0) return "mknod needs root";
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd >= 0) {
    ::close(fd);
    return "";
  }
  fs::remove(path);
  return "a device node cannot be opened in " + fs::temp_directory_path().string() + " (nodev)";
}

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
  EXPECT_NE(error_with(8, 9).find("x.rec: byte 8: recording version 9: expected 1 or 4 (world frames), 2 or 3 "
                                  "(control cycles)"),
            std::string::npos);
  EXPECT_NE(error_with(12, 0x05).find("byte 12: recorded on a machine of the other byte order"), std::string::npos);
  EXPECT_NE(error_with(16, 0x01).find("byte 16: frames of"), std::string::npos);
  EXPECT_NE(parse_recording(std::span<const unsigned char>(good.data(), 7), "x.rec").error.find("too short"),
            std::string::npos);
  EXPECT_NE(read_recording("/nonexistent/x.rec").error.find("cannot read recording /nonexistent/x.rec"),
            std::string::npos);
  EXPECT_EQ(read_recording("/tmp").error, "/tmp: not a regular file");
  EXPECT_THROW(RecordingWriter("/nonexistent/dir/x.rec"), std::runtime_error);
}

// `archangel record` writes version 4: the frames of version 1 after an origin that says what
// recorded them, when and where. The frames are the same; damage in the origin or the frames is
// located from where the records start.
TEST(Recording, WorldFramesSayWhereTheyComeFrom) {
  TempFile t;
  RecordingOrigin o;
  o.recorder = "archangel record";
  o.version = "0.1.0";
  o.started = "2026-12-17T01:00:00Z";
  o.host = "control-pc";
  {
    RecordingWriter w(t.path, o);
    for (std::uint64_t i = 0; i < 3; ++i) ASSERT_TRUE(w.write(frame(i))) << w.error();
    ASSERT_TRUE(w.close());
  }
  {
    TempFile other;
    RecordingWriter w(other.path, o);
    EXPECT_FALSE(w.write(rt::CycleReport{}, nullptr)) << "a recording of world frames takes frames";
    EXPECT_NE(w.error().find("for a recording of frames"), std::string::npos) << w.error();
  }
  const auto good = t.bytes();
  const Recording r = parse_recording(good, "f.rec");
  ASSERT_EQ(r.error, "");
  EXPECT_EQ(r.version, kFrameRecordingVersion);
  EXPECT_FALSE(r.of_cycles());
  EXPECT_EQ(r.origin.recorder, o.recorder);
  EXPECT_EQ(r.origin.version, o.version);
  EXPECT_EQ(r.origin.started, o.started);
  EXPECT_EQ(r.origin.host, o.host);
  EXPECT_EQ(r.origin.behaviours_hash, 0U);
  std::uint32_t origin_size = 0;
  std::memcpy(&origin_size, good.data() + kRecordingHeaderBytes, 4);
  EXPECT_EQ(r.records_at, kRecordingHeaderBytes + 8 + origin_size);
  EXPECT_EQ(good.size(), r.records_at + 3 * kRecordBytes);
  ASSERT_EQ(r.frames.size(), 3U);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto want = frame(i);
    EXPECT_EQ(std::memcmp(&r.frames[i], &want, sizeof want), 0) << i;
  }
  // The same frames replay the same as from a recording of version 1.
  TempFile v1;
  {
    RecordingWriter w(v1.path);
    for (std::uint64_t i = 0; i < 3; ++i) ASSERT_TRUE(w.write(frame(i)));
  }
  const Recording old = read_recording(v1.path);
  ASSERT_EQ(old.frames.size(), 3U);
  EXPECT_EQ(old.origin.recorder, "");
  EXPECT_EQ(std::memcmp(old.frames.data(), r.frames.data(), 3 * sizeof(shm::WorldFrame)), 0);

  auto cut = good;
  cut.resize(kRecordingHeaderBytes + 8 + origin_size / 2);
  EXPECT_EQ(parse_recording(cut, "f.rec").error,
            "f.rec: byte 32: truncated: the recording's origin of " + std::to_string(origin_size) +
                " bytes ends at byte " + std::to_string(r.records_at) + ", the file at " + std::to_string(cut.size()));
  auto bent = good;
  bent[kRecordingHeaderBytes + 8] ^= 0x20;
  EXPECT_EQ(parse_recording(bent, "f.rec").error, "f.rec: byte 32: the recording's origin is corrupt (CRC mismatch)");
  auto tail = good;
  tail.resize(tail.size() - 10);
  const Recording short_tail = parse_recording(tail, "f.rec");
  EXPECT_EQ(short_tail.frames.size(), 2U);
  EXPECT_EQ(short_tail.error.substr(0, short_tail.error.find(':', 7)),
            "f.rec: byte " + std::to_string(r.records_at + 2 * kRecordBytes));
  auto broken = good;
  broken[r.records_at + kRecordBytes + 100] ^= 0x10;
  EXPECT_NE(parse_recording(broken, "f.rec")
                .error.find("byte " + std::to_string(r.records_at + kRecordBytes) + ": frame 1 is corrupt"),
            std::string::npos);
  RecordingOrigin bad = o;
  bad.host = "two\nlines";
  EXPECT_THROW(RecordingWriter(t.path, bad), std::invalid_argument);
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

// The goal-scoring set with kickForward allowed only within 150 mm of the ball, not 200.
std::optional<behaviours::Table> kicking_closer() {
  const fs::path dir = fs::temp_directory_path() / ("archangel-against-" + std::to_string(::getpid()));
  const std::string within = "<robot within=\"200\">";
  bool found = false;
  test::copy_edited(test::library_dir() + "/goal_scoring", dir, [&](const std::string& name, std::string& text) {
    if (name != "kickForward.xml" || text.find(within) == std::string::npos) return;
    found = true;
    text = test::replace_all(text, within, "<robot within=\"150\">");
  });
  if (!found) {
    fs::remove_all(dir);
    return std::nullopt;
  }
  config::Diagnostics d;
  const std::vector<std::string> paths{dir.string()};
  auto changed = behaviours::compile(behaviours::load_behaviour_set(paths, d), d, {});
  fs::remove_all(dir);
  return changed;
}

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
  const ReplayDifference same = first_difference(*g.cfg, *g.table, *g.table, cycle_inputs(frames));
  EXPECT_FALSE(same.differs);
  EXPECT_EQ(same.frames, 300U);

  const auto changed = kicking_closer();
  ASSERT_TRUE(changed);

  const ReplayDifference r = first_difference(*g.cfg, *g.table, *changed, cycle_inputs(frames));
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

// ---- recordings of control cycles (version 2) ----

// Control cycles as the daemon's control thread makes them (rt::Runtime::control_step with
// attach_frames): one every 10 ms on the newest frame, none for the first two cycles, then a new
// frame every third cycle, carried by the first report that uses it. `skip` (a cycle number that
// carries no frame) is left out, as a full telemetry ring would; `alter` changes that cycle's
// recorded command. Returns what was written, report by report.
std::vector<rt::CycleReport> record_cycles(const GoalScoring& g, const std::string& path, std::uint64_t cycles,
                                           std::uint64_t skip = 0, std::uint64_t alter = 0) {
  rt::Controller controller(*g.table, static_cast<std::int64_t>(g.cfg->control.vision_timeout_us) * 1000,
                            actuation_delay_ns(*g.cfg));
  std::vector<std::unique_ptr<rt::CommandGenerator>> generators;
  add_robots(*g.cfg, *g.table, controller, generators);
  std::vector<std::string> names;
  for (const auto& r : g.cfg->robots) names.push_back(r.name);
  RecordingWriter w(path, names, RecordingOrigin::of(*g.cfg, *g.table, "recording_test"));
  std::vector<rt::CycleReport> written;
  shm::WorldFrame f;
  bool have = false;
  for (std::uint64_t n = 0; n < cycles; ++n) {
    const std::int64_t now = 1'000'000'000 + static_cast<std::int64_t>(n) * 10'000'000;
    const bool attach = n >= 2 && n % 3 == 2;
    if (attach) {
      f = frame((n - 2) / 3);
      f.capture_time_ns = now - 5'000'000;
      have = true;
    }
    const auto outcome = controller.cycle(have ? &f : nullptr, now);
    rt::CycleReport r;
    rt::report_cycle(controller, outcome, have ? &f : nullptr, now, now, r);
    r.header.step_end_ns = now + 20'000;
    r.header.frame_attached = attach ? 1 : 0;
    if (r.header.cycle == alter) r.robots[0].command.vx += 1;
    if (r.header.cycle == skip) {
      EXPECT_FALSE(attach) << "a skipped cycle's frame would be carried by the next";
      continue;
    }
    EXPECT_TRUE(w.write(r, attach ? &f : nullptr)) << w.error();
    written.push_back(r);
  }
  EXPECT_TRUE(w.close());
  EXPECT_EQ(w.cycles(), written.size());
  EXPECT_EQ(w.missing_cycles(), skip != 0 && skip <= cycles ? 1U : 0U);
  return written;
}

TEST(CycleRecording, RoundTripsEveryCycleFrameAndDecision) {
  const GoalScoring g;
  TempFile t;
  const auto written = record_cycles(g, t.path, 90);
  const Recording r = read_recording(t.path);
  EXPECT_EQ(r.error, "");
  EXPECT_EQ(r.version, kCycleRecordingVersion);
  EXPECT_EQ(r.robots, std::vector<std::string>{"striker"});
  EXPECT_NE(g.table->source_hash, 0U);
  EXPECT_EQ(r.origin.behaviours_hash, g.table->source_hash) << "which behaviours decided";
  ASSERT_EQ(r.cycles.size(), 90U);
  EXPECT_EQ(r.frames.size(), 30U) << "each frame once";
  std::vector<rt::RobotReport> robots;
  std::size_t used_frames = 0;
  for (std::size_t n = 0; n < r.cycles.size(); ++n) {
    const auto& c = r.cycles[n];
    EXPECT_EQ(std::memcmp(&c.header, &written[n].header, sizeof c.header), 0) << n;
    if (n < 2) {
      EXPECT_EQ(c.frame, -1) << n;
    } else {
      ASSERT_GE(c.frame, 0) << n;
      EXPECT_EQ(r.frames[static_cast<std::size_t>(c.frame)].frame_number, (n - 2) / 3) << n;
      used_frames += c.header.frame_attached;
    }
    r.robots_of(c, robots);
    ASSERT_EQ(robots.size(), 1U);
    const auto& want = written[n].robots[0];
    const auto& got = robots[0];
    EXPECT_EQ(std::memcmp(&got.command, &want.command, sizeof got.command), 0) << n;
    EXPECT_EQ(got.stopped, want.stopped);
    const auto& a = got.decision;
    const auto& b = want.decision;
    EXPECT_EQ(std::memcmp(&a.intent, &b.intent, sizeof a.intent), 0) << n;
    ASSERT_EQ(a.path_length, b.path_length);
    ASSERT_EQ(a.candidate_count, b.candidate_count);
    ASSERT_EQ(a.draw_count, b.draw_count);
    for (std::size_t k = 0; k < a.path_length; ++k) {
      EXPECT_EQ(a.path[k], b.path[k]);
      EXPECT_EQ(a.state[k], b.state[k]);
    }
    EXPECT_EQ(std::memcmp(a.candidates.data(), b.candidates.data(), a.candidate_count * sizeof a.candidates[0]), 0);
    EXPECT_EQ(std::memcmp(a.draw.data(), b.draw.data(), a.draw_count * sizeof a.draw[0]), 0);
    EXPECT_EQ(a.tests_evaluated, b.tests_evaluated);
  }
  EXPECT_EQ(used_frames, 30U);
  EXPECT_GT(r.cycles[80].robots_at, 0U);
}

TEST(CycleRecording, ReplayReproducesEveryCycleAndFindsTheFirstThatIsNotAsRecorded) {
  const GoalScoring g;
  TempFile t;
  record_cycles(g, t.path, 600);
  const Recording r = read_recording(t.path);
  ASSERT_EQ(r.error, "");
  const ReplayResult a = replay(*g.cfg, *g.table, r);
  EXPECT_EQ(a.frames, 600U);
  EXPECT_EQ(a.verified, 600U);
  EXPECT_FALSE(a.mismatch);
  EXPECT_EQ(a.missing_cycles, 0U);
  EXPECT_EQ(a.stale_cycles, 2U) << "the two cycles before the first frame";
  EXPECT_GT(a.kicks[0], 0U) << "the scene gets the robot to kick";
  EXPECT_EQ(replay(*g.cfg, *g.table, r).hash, a.hash);

  // The recording says one command was other than the controller makes: found, and nothing before it.
  TempFile altered;
  record_cycles(g, altered.path, 600, 0, 250);
  const ReplayResult b = replay(*g.cfg, *g.table, read_recording(altered.path));
  ASSERT_TRUE(b.mismatch);
  EXPECT_EQ(b.verified, 249U);
  EXPECT_EQ(b.first_mismatch.index, 249U);
  EXPECT_EQ(b.first_mismatch.cycle, 250U);
  EXPECT_EQ(b.first_mismatch.now_ns, 1'000'000'000 + 249 * 10'000'000LL);
  EXPECT_EQ(b.first_mismatch.robot, "striker");
  EXPECT_EQ(b.first_mismatch.what, "command");
  EXPECT_EQ(b.first_mismatch.recorded.command.vx, b.first_mismatch.replayed.command.vx + 1);
  EXPECT_EQ(b.first_mismatch.recorded.path, b.first_mismatch.replayed.path);
  EXPECT_EQ(b.frames, 250U) << "it stops there";

  // Another behaviour set than the one recorded decides otherwise somewhere: the first such cycle.
  const auto changed = kicking_closer();
  ASSERT_TRUE(changed);
  const ReplayResult c = replay(*g.cfg, *changed, r);
  ASSERT_TRUE(c.mismatch);
  EXPECT_EQ(c.verified, c.first_mismatch.index);
  EXPECT_NE(c.first_mismatch.recorded.path, c.first_mismatch.replayed.path);
  EXPECT_EQ(c.first_mismatch.what, "decision and command");
  EXPECT_EQ(c.first_mismatch.recorded.path.back(), "kickForward/kick");
  // And first_difference on the recording's cycles agrees on where.
  const ReplayDifference d = first_difference(*g.cfg, *g.table, *changed, cycle_inputs(r));
  ASSERT_TRUE(d.differs);
  EXPECT_EQ(d.cycle, c.first_mismatch.index);
  EXPECT_EQ(d.capture_time_ns, c.first_mismatch.now_ns);
}

// What `archangel replay` does: stream a recording a record at a time. It reads what reading the
// whole file into memory reads, replays the same, and says the same of damage.
void expect_same_replay(const ReplayResult& a, const ReplayResult& b) {
  EXPECT_EQ(a.frames, b.frames);
  EXPECT_EQ(a.hash, b.hash);
  EXPECT_EQ(a.verified, b.verified);
  EXPECT_EQ(a.mismatch, b.mismatch);
  EXPECT_EQ(a.first_mismatch.index, b.first_mismatch.index);
  EXPECT_EQ(a.first_mismatch.what, b.first_mismatch.what);
  EXPECT_EQ(a.missing_cycles, b.missing_cycles);
  EXPECT_EQ(a.stale_cycles, b.stale_cycles);
  EXPECT_EQ(a.kicks, b.kicks);
}

TEST(CycleRecording, AStreamedReplayIsTheReplayOfTheWholeFile) {
  const GoalScoring g;
  TempFile t;
  record_cycles(g, t.path, 1500);
  TempFile altered;
  record_cycles(g, altered.path, 600, 0, 250);
  TempFile gap;
  record_cycles(g, gap.path, 100, 40);
  TempFile frames;
  record(frames, 300);
  const auto changed = kicking_closer();
  ASSERT_TRUE(changed);
  // Whole, with a command other than replayed, with a gap, of world frames, and each cut short.
  TempFile cut;
  auto b = t.bytes();
  b.resize(b.size() * 2 / 3);
  cut.write(b);
  TempFile cut_frames;
  b = frames.bytes();
  b.resize(b.size() - 100);
  cut_frames.write(b);
  for (const TempFile* f : {&t, &altered, &gap, &frames, &cut, &cut_frames}) {
    SCOPED_TRACE(f->path);
    const Recording whole = read_recording(f->path);
    for (const behaviours::Table* table : {&*g.table, &*changed}) {
      RecordingReader reader(f->path);
      expect_same_replay(replay(*g.cfg, *table, reader), replay(*g.cfg, *table, whole));
      if (whole.error.empty()) {
        EXPECT_EQ(reader.error(), "");
      }
      RecordingReader again(f->path);
      const ReplayDifference d = first_difference(*g.cfg, *g.table, *table, again);
      const ReplayDifference e = first_difference(*g.cfg, *g.table, *table, cycle_inputs(whole));
      EXPECT_EQ(d.differs, e.differs);
      EXPECT_EQ(d.cycle, e.cycle);
      EXPECT_EQ(d.frames, e.frames);
      if (d.differs && whole.of_cycles()) {
        EXPECT_EQ(d.recorded_cycle, whole.cycles[d.cycle].header.cycle);
      }
    }
    const RecordingSummary s = summarize_recording(f->path);
    EXPECT_EQ(s.version, whole.version);
    EXPECT_EQ(s.error, whole.error);
    EXPECT_EQ(s.robots, whole.robots);
    EXPECT_EQ(s.cycles, whole.cycles.size());
    EXPECT_EQ(s.frames, whole.frames.size());
    EXPECT_EQ(s.bytes, fs::file_size(f->path));
    EXPECT_EQ(s.first_ns, whole.of_cycles() ? whole.cycles.front().header.wake_ns : whole.frames.front().capture_time_ns);
    EXPECT_EQ(s.last_number, whole.of_cycles() ? whole.cycles.back().header.cycle : whole.frames.back().frame_number);
  }
  EXPECT_NE(summarize_recording(cut.path).error.find("truncated: cycle record"), std::string::npos);
  EXPECT_NE(summarize_recording(cut_frames.path).error.find("truncated: the last frame has"), std::string::npos);
}

TEST(CycleRecording, ARewoundReaderReadsTheSameAndSaysAFileCutUnderIt) {
  const GoalScoring g;
  TempFile t;
  record_cycles(g, t.path, 3000);
  const std::uint64_t size = fs::file_size(t.path);
  ASSERT_GT(size, 1'000'000U) << "more than the reader reads ahead at a time";
  const Recording whole = read_recording(t.path);
  ASSERT_EQ(whole.error, "");
  RecordingReader reader(t.path);
  // A recording still being written, or replaced: a second pass reads the file and bytes the first read.
  const RecordingSummary first = summarize_recording(reader);
  EXPECT_EQ(first.cycles, whole.cycles.size());
  EXPECT_EQ(first.error, "");
  std::ofstream(t.path, std::ios::binary | std::ios::app) << std::string(5000, 'x');  // more is written
  reader.rewind();
  const RecordingSummary again = summarize_recording(reader);
  EXPECT_EQ(again.cycles, first.cycles);
  EXPECT_EQ(again.error, "") << "what was written after it was opened is not read";
  TempFile other;
  record_cycles(g, other.path, 10);
  fs::rename(other.path, t.path);  // another recording takes its name
  reader.rewind();
  EXPECT_EQ(summarize_recording(reader).cycles, whole.cycles.size()) << "the file opened is still read";
  EXPECT_EQ(summarize_recording(t.path).cycles, 10U);

  // Cut (truncated) while a reader reads it: said where, with what was read before it kept.
  record_cycles(g, t.path, 3000);
  RecordingReader cut(t.path);
  ASSERT_TRUE(cut.next());
  fs::resize_file(t.path, fs::file_size(t.path) / 2);
  std::uint64_t read = 1;
  while (cut.next()) ++read;
  EXPECT_LT(read, whole.cycles.size());
  EXPECT_NE(cut.error().find("it was cut while being read"), std::string::npos) << cut.error();
  EXPECT_EQ(cut.error().rfind(t.path + ": byte ", 0), 0U) << cut.error();
  EXPECT_FALSE(cut.next()) << "nothing more after the damage";
  // A reader of a file that is not a recording cannot be rewound into one.
  TempFile junk;
  junk.write(std::vector<unsigned char>(100, 7));
  RecordingReader bad(junk.path);
  const std::string why = bad.error();
  EXPECT_NE(why.find("not a recording"), std::string::npos) << why;
  bad.rewind();
  EXPECT_FALSE(bad.next());
  EXPECT_EQ(bad.error(), why);
}

TEST(CycleRecording, AGapStopsTheReplayWhereTheEngineStateBecomesUnknown) {
  const GoalScoring g;
  TempFile t;
  record_cycles(g, t.path, 100, 40);
  const Recording r = read_recording(t.path);
  ASSERT_EQ(r.error, "");
  ASSERT_EQ(r.cycles.size(), 99U);
  const ReplayResult a = replay(*g.cfg, *g.table, r);
  EXPECT_FALSE(a.mismatch);
  EXPECT_EQ(a.verified, 39U);
  EXPECT_EQ(a.missing_after, 39U);
  EXPECT_EQ(a.missing_cycles, 1U);
}

TEST(CycleRecording, AConfigurationOfOtherRobotsIsRefused) {
  GoalScoring g;
  TempFile t;
  record_cycles(g, t.path, 10);
  g.cfg->robots[0].name = "keeper";
  try {
    (void)replay(*g.cfg, *g.table, read_recording(t.path));
    FAIL() << "replayed with other robots";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "the recording's robots (striker) are not the configuration's (keeper): replay "
                                     "it with the configuration it was recorded with");
  }
}

TEST(CycleRecording, DamageIsLocatedAndTheIntactCyclesKept) {
  const GoalScoring g;
  TempFile t;
  record_cycles(g, t.path, 10);
  const auto good = t.bytes();
  const std::size_t first = parse_recording(good, "c.rec").records_at;  // the first cycle record
  ASSERT_GT(first, kRecordingHeaderBytes + kRobotNameBytes + 4 + 8) << "after the names and the origin";
  const auto record_at = [&](std::size_t k) {  // where cycle record k starts
    std::size_t at = first;
    for (std::size_t i = 0; i < k; ++i) {
      std::uint32_t size = 0;
      std::memcpy(&size, good.data() + at, 4);
      at += 8 + size;
    }
    return at;
  };
  const auto parse = [](const std::vector<unsigned char>& b) { return parse_recording(b, "c.rec"); };
  {  // cut inside the last record: the nine before it
    auto b = good;
    b.resize(b.size() - 5);
    const Recording r = parse(b);
    EXPECT_EQ(r.cycles.size(), 9U);
    EXPECT_NE(r.error.find("c.rec: byte " + std::to_string(record_at(9)) + ": truncated: cycle record 9 has"),
              std::string::npos)
        << r.error;
    EXPECT_NE(r.error.find("the 9 cycles before it are kept"), std::string::npos) << r.error;
  }
  {  // cut inside the last record's own header (its size and CRC)
    auto b = good;
    b.resize(record_at(9) + 3);
    const Recording r = parse(b);
    EXPECT_EQ(r.cycles.size(), 9U);
    EXPECT_NE(r.error.find("c.rec: byte " + std::to_string(record_at(9)) +
                           ": truncated: cycle record 9 has 3 of its 8 header bytes; the 9 cycles before it are kept"),
              std::string::npos)
        << r.error;
  }
  {  // a flipped bit in record 5
    auto b = good;
    b[record_at(5) + 100] ^= 0x04;
    const Recording r = parse(b);
    EXPECT_EQ(r.cycles.size(), 5U);
    EXPECT_NE(r.error.find("byte " + std::to_string(record_at(5)) + ": cycle record 5 is corrupt (CRC mismatch)"),
              std::string::npos)
        << r.error;
    EXPECT_EQ(r.frames.size(), 1U) << "only the frame of a kept cycle";
  }
  {  // an absurd size
    auto b = good;
    const std::uint32_t huge = 0x7FFFFFFF;
    std::memcpy(b.data() + record_at(3), &huge, 4);
    const Recording r = parse(b);
    EXPECT_EQ(r.cycles.size(), 3U);
    EXPECT_NE(r.error.find("cycle record 3 says it has 2147483647 bytes"), std::string::npos) << r.error;
  }
  {  // the names: cut, corrupt
    const std::vector<unsigned char> cut(good.begin(), good.begin() + kRecordingHeaderBytes + 10);
    EXPECT_NE(parse(cut).error.find("truncated: the names of the 1 robots"), std::string::npos) << parse(cut).error;
    auto b = good;
    b[kRecordingHeaderBytes + 2] ^= 0x01;
    EXPECT_NE(parse(b).error.find("the robots' names are corrupt"), std::string::npos) << parse(b).error;
    b = good;
    const std::uint32_t many = 300;
    std::memcpy(b.data() + 20, &many, 4);
    EXPECT_NE(parse(b).error.find("byte 20: 300 robots"), std::string::npos) << parse(b).error;
  }
  // Records whose CRC is right but whose content is not (a bad writer, a crafted file).
  const std::vector<unsigned char> head(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(first));
  const auto with = [&](const rt::CycleReport& report, const shm::WorldFrame* frame) {
    auto b = head;
    append_cycle_record(report, frame, b);
    return parse(b).error;
  };
  rt::CycleReport report;
  report.header.cycle = 1;
  report.header.robot_count = 2;
  EXPECT_NE(with(report, nullptr).find("(control cycle 1) has 2 robots, the recording 1"), std::string::npos);
  report.header.robot_count = 1;
  report.header.have_frame = 1;
  EXPECT_NE(with(report, nullptr).find("used a frame the recording does not hold"), std::string::npos);
  report.header.have_frame = 0;
  report.header.frame_attached = 1;
  const shm::WorldFrame f;
  EXPECT_NE(with(report, &f).find("impossible flags"), std::string::npos);
  report.header.frame_attached = 0;
  EXPECT_EQ(with(report, nullptr), "");
  report.robots[0].stopped = 2;
  EXPECT_NE(with(report, nullptr).find("robot 'striker': a robot's safe-stop flag is 2"), std::string::npos);
  report.robots[0].stopped = 0;
  report.robots[0].decision.candidate_count = 200;
  EXPECT_NE(with(report, nullptr).find("claims more than a report holds"), std::string::npos);
}

// A cycle run with reloaded behaviours ends the recording: a replay runs one behaviour set. The
// cycles before it are whole.
TEST(CycleRecording, ACycleOfReloadedBehavioursEndsTheRecording) {
  TempFile t;
  RecordingWriter w(t.path, {"a"}, {});
  rt::CycleReport r;
  r.header.robot_count = 1;
  for (std::uint64_t n = 1; n <= 3; ++n) {
    r.header.cycle = n;
    ASSERT_TRUE(w.write(r, nullptr)) << w.error();
  }
  r.header.cycle = 4;
  r.header.behaviours_generation = 1;
  EXPECT_FALSE(w.write(r, nullptr));
  EXPECT_NE(w.error().find("behaviours reloaded at cycle 4: the recording ends with cycle 3"), std::string::npos)
      << w.error();
  r.header.cycle = 5;
  EXPECT_FALSE(w.write(r, nullptr)) << "nothing more after it";
  EXPECT_FALSE(w.close());
  const Recording rec = read_recording(t.path);
  EXPECT_EQ(rec.error, "");
  EXPECT_EQ(rec.cycles.size(), 3U);
}

// A daemon restarted after a failure records into a new file, not over the failed run's.
TEST(CycleRecording, ADirectoryGetsANewFilePerRun) {
  const fs::path dir = fs::temp_directory_path() / ("archangel-recdir-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  // 2026-12-16 19:33:34 UTC
  EXPECT_EQ(recording_path(dir.string(), 1797449614, 4242), dir.string() + "/archangel-20261216-193334-4242.rec");
  EXPECT_EQ(recording_path(dir.string() + "/", 1797449614, 7), dir.string() + "/archangel-20261216-193334-7.rec");
  EXPECT_NE(recording_path(dir.string(), 1797449614, 7), recording_path(dir.string(), 1797449615, 7));
  EXPECT_EQ(recording_path("/no/such/dir/", 0, 1), "/no/such/dir/archangel-19700101-000000-1.rec")
      << "a path ending in / names a directory even before it exists (the writer then says it cannot write)";
  EXPECT_EQ(recording_path((dir / "run.rec").string(), 1797449614, 1), (dir / "run.rec").string());
  fs::remove_all(dir);
}

// --record DIR --record-max-mb N: the oldest earlier recordings go first, only as the new one
// needs their room; nothing else in the directory is touched; when nothing is left to delete, the
// recording ends whole, and reads back whole.
// `archangel record --max-mb`: a recording of world frames ends, whole, at its limit, and says so in
// the option's name.
TEST(Recording, ASpaceLimitEndsARecordingOfFramesWhole) {
  TempFile t;
  RecordingWriter w(t.path, RecordingOrigin{});
  w.limit_space(20'000, {}, "--max-mb");
  std::uint64_t n = 0;
  while (w.write(frame(n))) ++n;
  EXPECT_TRUE(w.full());
  EXPECT_GT(n, 5U) << w.error();
  EXPECT_EQ(w.frames(), n);
  EXPECT_EQ(w.error(), "recording " + t.path + ": the recordings reached their limit of 20 kB (--max-mb): this one ends "
                                               "after " + std::to_string(n) + " frames");
  EXPECT_FALSE(w.close()) << "it ended early";
  EXPECT_TRUE(w.full()) << "and all it holds was written";
  EXPECT_LE(fs::file_size(t.path), 20'000U);
  EXPECT_GT(fs::file_size(t.path) + kRecordBytes, 20'000U) << "it ends at the frame that would not fit";
  const Recording back = read_recording(t.path);
  EXPECT_EQ(back.error, "");
  EXPECT_EQ(back.frames.size(), n);
}

using test::FileSizeLimit;

// A write that fails (a full disk, a file size limit) leaves a whole recording: the file is cut
// back to its last whole frame, and the writer says how far it got, counting only what the file
// holds.
TEST(Recording, AWriteThatFailsEndsTheRecordingWholeAtItsLastWholeFrame) {
  TempFile t;
  std::uint64_t n = 0;
  std::string error;
  {
    RecordingWriter w(t.path, RecordingOrigin{});
    const FileSizeLimit limit(50'000);
    ASSERT_TRUE(limit.ok());
    while (n < 1000 && w.write(frame(n))) ++n;
    error = w.error();
    EXPECT_EQ(error, "cannot write recording " + t.path + ": File too large: the recording ends, whole, after " +
                         std::to_string(w.frames()) + " frames");
    EXPECT_LT(w.frames(), n) << "stdio's buffer held the frames after the last the file took whole";
    EXPECT_GT(w.frames(), 20U);
    EXPECT_FALSE(w.write(frame(n))) << "it stays ended";
    EXPECT_FALSE(w.close());
    EXPECT_EQ(w.error(), error) << "closing adds nothing";
    n = w.frames();
  }
  EXPECT_LE(fs::file_size(t.path), 50'000U);
  EXPECT_GT(fs::file_size(t.path) + kRecordBytes, 50'000U) << "the file ends at the frame the limit cut";
  const Recording back = read_recording(t.path);
  EXPECT_EQ(back.error, "");
  ASSERT_EQ(back.frames.size(), n);
  for (std::uint64_t i = 0; i < n; ++i) {
    const shm::WorldFrame want = frame(i);
    EXPECT_EQ(std::memcmp(&back.frames[i], &want, sizeof want), 0) << i;
  }
}

// The same when it is the last flush, at close, that fails: the cycles still in stdio's buffer
// are not in the file, and the recording ends, whole, with the last cycle it holds.
TEST(CycleRecording, AFlushThatFailsAtCloseEndsTheRecordingWholeAtItsLastWholeCycle) {
  TempFile t;
  RecordingWriter w(t.path, {"a"}, RecordingOrigin{});
  rt::CycleReport r;
  r.header.robot_count = 1;
  std::uint64_t n = 0;
  // Until the file has some of the cycles, and stdio's buffer holds more, not in the file yet.
  while (n < 1000 && (fs::file_size(t.path) == 0 || w.bytes() == fs::file_size(t.path))) {
    r.header.cycle = ++n;
    r.robots[0].command.vx = static_cast<float>(n);
    ASSERT_TRUE(w.write(r, nullptr)) << w.error();
  }
  const std::uint64_t on_disk = fs::file_size(t.path);
  ASSERT_LT(on_disk, w.bytes());
  {
    const FileSizeLimit limit(on_disk);
    ASSERT_TRUE(limit.ok());
    EXPECT_FALSE(w.close());
  }
  const std::uint64_t whole = w.cycles();
  EXPECT_LT(whole, n);
  EXPECT_GT(whole, 0U);
  EXPECT_EQ(w.error(), "cannot write recording " + t.path + ": File too large: the recording ends, whole, with cycle " +
                           std::to_string(whole));
  EXPECT_EQ(w.holds(), std::to_string(whole) + " cycles and 0 frames");
  EXPECT_EQ(w.kept(), w.holds() + " into " + t.path);
  EXPECT_LE(fs::file_size(t.path), on_disk);
  const Recording back = read_recording(t.path);
  EXPECT_EQ(back.error, "");
  ASSERT_EQ(back.cycles.size(), whole);
  EXPECT_EQ(back.cycles.back().header.cycle, whole);
}

// A disk that takes not even the header (the first flush fails): the file would hold nothing a
// replay reads, so it is removed, and the writer says so and counts nothing.
TEST(CycleRecording, ARecordingWhoseHeaderNeverReachedTheFileIsRemoved) {
  TempFile t;
  RecordingWriter w(t.path, {"a", "b"}, RecordingOrigin{});
  ASSERT_EQ(fs::file_size(t.path), 0U) << "the header waits in stdio's buffer";
  rt::CycleReport r;
  r.header.robot_count = 2;
  std::uint64_t n = 0;
  {
    const FileSizeLimit limit(20);  // the header's first 20 bytes go, no more
    ASSERT_TRUE(limit.ok());
    bool ok = true;
    while (n < 1000 && ok) {
      r.header.cycle = ++n;
      ok = w.write(r, nullptr);
    }
    EXPECT_FALSE(ok);
  }
  EXPECT_GT(n, 1U) << "the first cycles went into stdio's buffer";
  EXPECT_EQ(w.error(), "cannot write recording " + t.path +
                           ": File too large: not even its header reached the file, which is removed");
  EXPECT_FALSE(fs::exists(t.path));
  EXPECT_EQ(w.holds(), "0 cycles and 0 frames");
  EXPECT_EQ(w.kept(), "nothing kept") << "not 'into' a file that is gone";
  EXPECT_FALSE(w.close());
  EXPECT_FALSE(fs::exists(t.path)) << "closing writes nothing again";
}

// The same for a header longer than stdio's buffer (a long origin), which goes out as it is written:
// the writer cannot be made, and leaves no file.
TEST(CycleRecording, AHeaderTheDiskDoesNotTakeLeavesNoFile) {
  TempFile t;
  RecordingOrigin origin;
  origin.recorder = std::string(12'000, 'r');
  const FileSizeLimit limit(1000);
  ASSERT_TRUE(limit.ok());
  try {
    RecordingWriter w(t.path, {"a"}, origin);
    ADD_FAILURE() << "a header of " << w.bytes() << " bytes was taken";
  } catch (const RecordingError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write recording " + t.path +
                                         ": File too large: not even its header reached the file, which is removed");
  }
  EXPECT_FALSE(fs::exists(t.path));
}

// ... but never a device: a writer onto a full one (a node of /dev/full's, made here so that a
// fault would remove it and not /dev/full) fails with the device in place.
TEST(CycleRecording, AHeaderThatADeviceDoesNotTakeLeavesTheDevice) {
  const std::string node = temp_recording_path() + ".full";
  if (const std::string no = make_device_node(node, 7); !no.empty()) GTEST_SKIP() << no;
  RecordingOrigin origin;
  origin.recorder = std::string(12'000, 'r');
  try {
    RecordingWriter w(node, {"a"}, origin);
    ADD_FAILURE() << "a full device took the header";
  } catch (const RecordingError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write recording " + node + ": No space left on device");
  }
  EXPECT_TRUE(fs::is_character_file(node));
  fs::remove(node);
}

// A start-up that fails discards the empty recording it made: the file, never a device it was
// given (`run --record /dev/null`; a node of /dev/null's, made here, so that a fault would remove it
// and not /dev/null).
TEST(CycleRecording, AnEmptyRecordingIsDiscardedButADeviceIsNot) {
  {
    TempFile t;
    RecordingWriter w(t.path, {"a"}, RecordingOrigin{});
    ASSERT_TRUE(fs::exists(t.path));
    w.discard_if_empty();
    EXPECT_FALSE(fs::exists(t.path));
  }
  const std::string node = temp_recording_path() + ".null";
  if (const std::string no = make_device_node(node, 3); !no.empty()) GTEST_SKIP() << no;
  {
    RecordingWriter w(node, {"a"}, RecordingOrigin{});
    w.discard_if_empty();
  }
  EXPECT_TRUE(fs::is_character_file(node)) << "the device is still there";
  fs::remove(node);
}

TEST(CycleRecording, ASpaceLimitDeletesTheOldestRecordingsFirstThenEndsWhole) {
  const fs::path dir = fs::temp_directory_path() / ("archangel-reclimit-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto old = [&](const std::string& name, std::size_t bytes) {
    std::ofstream((dir / name).string(), std::ios::binary) << std::string(bytes, 'x');
    return (dir / name).string();
  };
  const std::string oldest = old("archangel-20260101-000000-7.rec", 30'000);
  const std::string older = old("archangel-20260102-000000-8.rec", 30'000);
  const std::string newer = old("archangel-20260103-000000-9.rec", 30'000);
  const std::string notes = old("notes.rec.txt", 50'000);
  fs::create_directories(dir / "archangel-20250101-000000-1.rec");  // a directory: not a recording
  const std::string path = recording_path(dir.string(), 1797449614, 4242);
  auto found = recordings_in(dir.string(), path);
  ASSERT_EQ(found.size(), 3U);
  EXPECT_EQ(found[0].path, oldest);
  EXPECT_EQ(found[0].bytes, 30'000U);
  EXPECT_EQ(found[2].path, newer);

  RecordingWriter w(path, {"a"}, RecordingOrigin{});
  EXPECT_EQ(recordings_in(dir.string(), path).size(), 3U) << "its own file is not one of the others";
  w.limit_space(100'000, std::move(found));
  EXPECT_TRUE(w.deletions().empty()) << "90 kB of old recordings and a header fit in 100 kB";
  rt::CycleReport r;
  r.header.robot_count = 1;
  std::uint64_t n = 0;
  while (w.error().empty() && n < 100'000) {
    r.header.cycle = ++n;
    r.robots[0].command.vx = static_cast<float>(n);
    if (!w.write(r, nullptr)) break;
    EXPECT_LE(w.bytes() + (fs::exists(oldest) ? 30'000U : 0U) + (fs::exists(older) ? 30'000U : 0U) +
                  (fs::exists(newer) ? 30'000U : 0U),
              100'000U);
  }
  const std::uint64_t written = w.cycles();
  ASSERT_EQ(n, written + 1) << "the cycle that did not fit is not written";
  EXPECT_FALSE(fs::exists(oldest));
  EXPECT_FALSE(fs::exists(older));
  EXPECT_FALSE(fs::exists(newer));
  EXPECT_TRUE(fs::exists(notes)) << "only archangel-*.rec files are recordings";
  EXPECT_TRUE(fs::is_directory(dir / "archangel-20250101-000000-1.rec"));
  ASSERT_EQ(w.deletions().size(), 3U);
  EXPECT_EQ(w.deletions()[0], "deleted the oldest recording " + oldest + " (30 kB) to keep the recordings within 100 kB");
  EXPECT_EQ(w.error(), "recording " + path + ": the recordings reached their limit of 100 kB (--record-max-mb): this "
                                            "one ends with cycle " + std::to_string(written));
  EXPECT_FALSE(w.write(r, nullptr)) << "it stays ended";
  EXPECT_FALSE(w.close()) << "a recording that ended early is not whole";
  EXPECT_LE(fs::file_size(path), 100'000U);
  const Recording back = read_recording(path);
  EXPECT_TRUE(back.error.empty()) << back.error;
  EXPECT_EQ(back.cycles.size(), written);

  // One that cannot be deleted is said, and its space stays counted.
  const std::string second = (dir / "second.rec").string();
  RecordingWriter v(second, {"a"}, RecordingOrigin{});
  const std::string stuck = notes + "/archangel-20260104-000000-1.rec";  // "below" a file: ENOTDIR
  v.limit_space(60'000, {{stuck, 40'000}});
  EXPECT_TRUE(v.deletions().empty()) << "40 kB and a header fit";
  std::uint64_t m = 0;
  r.header.cycle = 1;
  while (v.write(r, nullptr)) r.header.cycle = ++m + 1;
  ASSERT_EQ(v.deletions().size(), 1U);
  EXPECT_EQ(v.deletions()[0], "cannot delete the old recording " + stuck + ": Not a directory");
  EXPECT_LE(v.bytes(), 20'000U) << "the 40 kB it could not delete still count";
  EXPECT_GT(v.bytes(), 15'000U);
  fs::remove_all(dir);
}

// Three cycles of robot "a" from `origin`: the file's bytes.
std::vector<unsigned char> three_cycles(const TempFile& t, const RecordingOrigin& origin) {
  RecordingWriter w(t.path, {"a"}, origin);
  rt::CycleReport r;
  r.header.robot_count = 1;
  for (std::uint64_t n = 1; n <= 3; ++n) {
    r.header.cycle = n;
    r.robots[0].command.vx = static_cast<float>(n);
    EXPECT_TRUE(w.write(r, nullptr)) << w.error();
  }
  EXPECT_TRUE(w.close()) << w.error();
  return t.bytes();
}

// A recording says where it comes from (version 3): the configuration and behaviours, the
// command that made it; a version 2 file (which says only the behaviours) is still read; a damaged
// origin is located, and a key of a later version is skipped.
// A recording names its configuration absolute, so a replay from another directory finds it.
TEST(CycleRecording, TheOriginNamesItsConfigurationAbsolute) {
  EXPECT_EQ(origin_path(""), "");
  EXPECT_EQ(origin_path("/etc/archangel/./include/../control-pc.xml"), "/etc/archangel/control-pc.xml");
  EXPECT_EQ(origin_path("config/control-pc.xml"), (fs::current_path() / "config/control-pc.xml").string());
  config::SystemConfig cfg;
  cfg.files = {"config/challenges/passing.xml"};
  behaviours::Table table;
  EXPECT_EQ(RecordingOrigin::of(cfg, table, "recording_test").configuration,
            (fs::current_path() / "config/challenges/passing.xml").string());
}

TEST(CycleRecording, TheOriginSaysWhereItComesFromAndVersion2IsStillRead) {
  TempFile t;
  RecordingOrigin o;
  o.behaviours_hash = 0xbe4a;
  o.configuration = "config/challenges/passing.xml";
  o.configuration_hash = 0xc0ff1e;
  o.recorder = "archangel sim --challenge passing --seed 9";
  o.version = "0.1.0";
  o.started = "2026-12-16T22:00:00Z";
  o.host = "control-pc";
  const auto good = three_cycles(t, o);
  const Recording r = parse_recording(good, "o.rec");
  ASSERT_EQ(r.error, "");
  EXPECT_EQ(r.version, kCycleRecordingVersion);
  EXPECT_EQ(r.origin.behaviours_hash, o.behaviours_hash);
  EXPECT_EQ(r.origin.configuration, o.configuration);
  EXPECT_EQ(r.origin.configuration_hash, o.configuration_hash);
  EXPECT_EQ(r.origin.recorder, o.recorder);
  EXPECT_EQ(r.origin.version, o.version);
  EXPECT_EQ(r.origin.started, o.started);
  EXPECT_EQ(r.origin.host, o.host);
  ASSERT_EQ(r.cycles.size(), 3U);
  const std::size_t origin_at = kRecordingHeaderBytes + kRobotNameBytes + 4;
  std::uint32_t origin_size = 0;
  std::memcpy(&origin_size, good.data() + origin_at, 4);
  EXPECT_EQ(r.records_at, origin_at + 8 + origin_size);

  // Version 2: the same without the origin.
  std::vector<unsigned char> v2(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(origin_at));
  v2.insert(v2.end(), good.begin() + static_cast<std::ptrdiff_t>(r.records_at), good.end());
  const std::uint32_t two = kCycleRecordingVersion2;
  std::memcpy(v2.data() + 8, &two, 4);
  const Recording old = parse_recording(v2, "v2.rec");
  ASSERT_EQ(old.error, "");
  EXPECT_EQ(old.origin.behaviours_hash, o.behaviours_hash);
  EXPECT_EQ(old.origin.configuration, "");
  EXPECT_EQ(old.origin.configuration_hash, 0U);
  ASSERT_EQ(old.cycles.size(), 3U);
  std::vector<rt::RobotReport> new_robots;
  std::vector<rt::RobotReport> old_robots;
  for (std::size_t k = 0; k < 3; ++k) {
    r.robots_of(r.cycles[k], new_robots);
    old.robots_of(old.cycles[k], old_robots);
    EXPECT_EQ(std::memcmp(&new_robots[0].command, &old_robots[0].command, sizeof new_robots[0].command), 0) << k;
  }

  // Damage: the whole origin is refused, with where and what.
  const auto error_of = [](const std::vector<unsigned char>& b) { return parse_recording(b, "o.rec").error; };
  const std::string at_origin = "o.rec: byte " + std::to_string(origin_at) + ": ";
  {
    const std::vector<unsigned char> cut(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(origin_at + 20));
    EXPECT_NE(error_of(cut).find(at_origin + "truncated: the recording's origin of " + std::to_string(origin_size) +
                                 " bytes ends at byte"),
              std::string::npos)
        << error_of(cut);
    EXPECT_TRUE(parse_recording(cut, "o.rec").robots.empty());
    auto flipped = good;
    flipped[origin_at + 8 + 3] ^= 0x20;
    EXPECT_EQ(error_of(flipped), at_origin + "the recording's origin is corrupt (CRC mismatch)");
    auto huge = good;
    const std::uint32_t size = 1U << 20;
    std::memcpy(huge.data() + origin_at, &size, 4);
    EXPECT_EQ(error_of(huge), at_origin + "the recording's origin says it has 1048576 bytes: at most 16384");
  }
  // Text whose CRC is right but which is not an origin (a bad writer, a crafted file); a key this
  // version does not know is skipped.
  const auto with_text = [&](const std::string& text) {
    std::vector<unsigned char> b(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(origin_at));
    const std::uint32_t size = static_cast<std::uint32_t>(text.size());
    const std::uint32_t crc = crc32(std::span<const unsigned char>(
        reinterpret_cast<const unsigned char*>(text.data()), text.size()));
    b.insert(b.end(), reinterpret_cast<const unsigned char*>(&size), reinterpret_cast<const unsigned char*>(&size) + 4);
    b.insert(b.end(), reinterpret_cast<const unsigned char*>(&crc), reinterpret_cast<const unsigned char*>(&crc) + 4);
    b.insert(b.end(), text.begin(), text.end());
    b.insert(b.end(), good.begin() + static_cast<std::ptrdiff_t>(r.records_at), good.end());
    return parse_recording(b, "o.rec");
  };
  const std::string at_text = "o.rec: byte " + std::to_string(origin_at + 8) + ": the recording's origin: ";
  EXPECT_EQ(with_text("recorder=x\nno equals sign\n").error, at_text + "line 2 is not key=value");
  EXPECT_EQ(with_text("recorder=x").error, at_text + "line 1 does not end");
  for (const char* hash : {"xyz", "-1", " 1f", "0x1f", "", "10000000000000000"}) {
    EXPECT_EQ(with_text(std::string("configuration-hash=") + hash + "\n").error,
              at_text + "line 1: configuration-hash is not 1 to 16 hex digits")
        << hash;
  }
  EXPECT_EQ(with_text("configuration-hash=00c0ffee\n").origin.configuration_hash, 0xc0ffeeU);
  const Recording later = with_text("camera-calibration=2027-01\nrecorder=y\n");
  EXPECT_EQ(later.error, "");
  EXPECT_EQ(later.origin.recorder, "y");
  EXPECT_EQ(later.cycles.size(), 3U);
  const Recording empty = with_text("");
  EXPECT_EQ(empty.error, "");
  EXPECT_EQ(empty.cycles.size(), 3U);

  // The writer takes no text that would break a line.
  RecordingOrigin broken;
  broken.recorder = "two\nlines";
  EXPECT_THROW(RecordingWriter(t.path, {"a"}, broken), std::invalid_argument);
  broken.recorder = std::string(kMaxOriginBytes, 'x');
  EXPECT_THROW(RecordingWriter(t.path, {"a"}, broken), std::invalid_argument);
}

TEST(CycleRecording, TheWriterRefusesWhatDoesNotFit) {
  TempFile t;
  RecordingWriter w(t.path, {"a", "b"}, {});
  EXPECT_FALSE(w.write(shm::WorldFrame{}));
  EXPECT_NE(w.error().find("takes cycles, not frames"), std::string::npos) << w.error();
  RecordingWriter v(t.path, {"a", "b"}, {});
  rt::CycleReport r;
  r.header.cycle = 1;
  r.header.robot_count = 1;
  EXPECT_FALSE(v.write(r, nullptr));
  EXPECT_NE(v.error().find("a cycle of 1 robots for a recording of 2 robots"), std::string::npos) << v.error();
  RecordingWriter frames(t.path);
  EXPECT_FALSE(frames.write(r, nullptr));
  EXPECT_THROW(RecordingWriter(t.path, {std::string(40, 'x')}, {}), std::invalid_argument);
  EXPECT_THROW(RecordingWriter(t.path, {""}, {}), std::invalid_argument);
  EXPECT_THROW(RecordingWriter(t.path, std::vector<std::string>(17, "r"), {}), std::invalid_argument);
}

}  // namespace
}  // namespace archangel::drivers
