#pragma once
// Recordings (DESIGN.md, determinism and replay), for CI and for behaviour authors:
//
// - versions 1 and 4, world frames: `archangel record` writes what the vision side publishes, and
//   `archangel replay` runs the controller over it, one cycle per frame at its capture time;
// - versions 2 and 3, control cycles: `archangel run --record` writes every cycle the control thread
//   ran, with its cycle time, the frame it used and every robot's command and decision (the
//   cycle report), and `archangel replay` runs the controller over the same inputs and checks
//   that it decides and commands the same, bit for bit, cycle by cycle.
//
// With `--against` either kind shows where another behaviour set first decides otherwise.
//
// Version 1:
//   header, 32 bytes: magic "ARCHREC\0", version (1), byte-order mark 0x01020304, frame size
//                     (sizeof(shm::WorldFrame)), 12 reserved bytes (0)
//   records:          CRC-32 (IEEE, of the frame's bytes), then the frame's bytes
// Version 2:
//   header, 32 bytes: as version 1 with version 2, then at byte 20 the robot count, at byte 24 the
//                     source hash of the behaviour set that decided (behaviours::Table::source_hash;
//                     0: not said, as in the first recordings of this version)
//   the robots:       each one's name in 32 bytes (zero-padded), then the CRC-32 of those names
//   records:          payload size, CRC-32 of the payload, the payload: the cycle's rt::CycleHeader;
//                     the frame it used when the header says frame_attached (a frame is recorded
//                     once, with the first cycle that used it); then per robot its shm::Command,
//                     `stopped` and 7 zero bytes, and its decision without the unused ends of its
//                     arrays: the bytes up to the candidates, candidate_count candidates,
//                     draw_count primitives, marked_count ids, then the two counters
// Version 3 (what `run --record` and `sim --record` write): as version 2 with version 3, and
//   between the robots and the records its origin: size, CRC-32, then that many bytes of text
//   lines `key=value` (RecordingOrigin; a reader skips keys it does not know)
// Version 4 (what `archangel record` writes): as version 1 with version 4, and between the header
//   and the records the origin as in version 3 (its behaviours_hash not said: 0)
//
// Integers are in the writing machine's byte order; the mark says which (a recording from a
// machine of the other order is refused). The reader checks everything and says where a file is
// wrong: a truncated tail keeps every complete record before it; a bad CRC stops at that record.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <archangel/behaviours/table.hpp>
#include <archangel/config/system.hpp>
#include <archangel/rt/telemetry.hpp>
#include <archangel/shm/messages.hpp>

namespace archangel::rt {
class Controller;
}

namespace archangel::drivers {

inline constexpr char kRecordingMagic[8] = {'A', 'R', 'C', 'H', 'R', 'E', 'C', '\0'};
inline constexpr std::uint32_t kRecordingVersion = 1;       // world frames, no origin
inline constexpr std::uint32_t kFrameRecordingVersion = 4;  // world frames, with their origin
inline constexpr std::uint32_t kCycleRecordingVersion = 3;  // control cycles, with their origin
inline constexpr std::uint32_t kCycleRecordingVersion2 = 2;  // control cycles (read, no longer written)
inline constexpr std::size_t kRecordingHeaderBytes = 32;
inline constexpr std::size_t kRecordBytes = 4 + sizeof(shm::WorldFrame);  // versions 1 and 4
inline constexpr std::size_t kRobotNameBytes = 32;                         // version 2
inline constexpr std::size_t kMaxOriginBytes = 16 * 1024;                  // versions 3 and 4

// CRC-32 (IEEE 802.3), as behaviours::crc32 computes it (slicing by 8).
[[nodiscard]] std::uint32_t crc32(std::span<const unsigned char> bytes) noexcept;

// Where a run records: `given` itself, or, when it names a directory (one that exists, or any path
// ending in '/'), a new file in it named for the run, archangel-YYYYMMDD-HHMMSS-PID.rec (UTC), so
// a daemon restarted after a failure does not overwrite the recording of the run that failed.
[[nodiscard]] std::string recording_path(const std::string& given, std::int64_t unix_seconds, long pid);

// The recordings a run made in `directory` (regular files named archangel-*.rec, as
// recording_path names them) but `except`, oldest first (by name: their UTC time), with their sizes.
struct RecordingFile {
  std::string path;
  std::uint64_t bytes = 0;
};
[[nodiscard]] std::vector<RecordingFile> recordings_in(const std::string& directory, const std::string& except = {});

// Where a recording comes from: what `replay` checks it is given the same inputs with (control
// cycles), and what a person who finds the file wants to know. Empty and 0 mean "not said" (world
// frames say only the recorder, its version, when and where, and the configuration they are for
// when it was given).
struct RecordingOrigin {
  std::uint64_t behaviours_hash = 0;  // the behaviour set that decided (behaviours::Table::source_hash)
  std::string configuration;          // its configuration file (origin_path of what the recorder was given)
  std::uint64_t configuration_hash = 0;  // config::SystemConfig::source_hash
  std::string recorder;               // what recorded it: "archangel run", "archangel sim --challenge ..."
  std::string version;                // the recorder's version (ARCHANGEL_VERSION)
  std::string started;                // UTC, ISO 8601, for runs on the wall clock (not lockstep)
  std::string host;                   // the machine, with `started`

  // Of a run of this configuration and behaviour set (recorder, started and host left to the caller).
  [[nodiscard]] static RecordingOrigin of(const config::SystemConfig& cfg, const behaviours::Table& table,
                                          std::string recorder);
  // Of frames for this configuration, which no behaviours decided (behaviours_hash not said).
  [[nodiscard]] static RecordingOrigin of(const config::SystemConfig& cfg, std::string recorder);
  // Sets `started` (now, UTC) and `host`: for runs on the wall clock.
  void stamp_wall_clock();
};

// A file as a recording's origin names it: absolute and normalised, so a replay from another
// directory finds it; as given when it cannot be made absolute.
[[nodiscard]] std::string origin_path(const std::string& file);

// Versions 2 and 3: appends to `out` the record of one cycle (as RecordingWriter writes it).
void append_cycle_record(const rt::CycleReport& report, const shm::WorldFrame* frame, std::vector<unsigned char>& out);

// What RecordingWriter throws when it cannot create or write its file (a std::runtime_error).
class RecordingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class RecordingWriter {
 public:
  // Creates (truncates) `path` and writes the header: a recording of world frames (version 1, no
  // origin). Throws RecordingError when it cannot.
  explicit RecordingWriter(const std::string& path);
  // A recording of world frames from `origin` (version 4; its behaviours_hash is not written).
  // Throws std::invalid_argument (an origin with a line break or NUL, or too long) or RecordingError.
  RecordingWriter(const std::string& path, const RecordingOrigin& origin);
  // A recording of the control cycles of these robots (version 3; at most 16, names of 1 to 31
  // bytes), from `origin` (its text without line breaks or NUL). Throws std::invalid_argument or
  // RecordingError.
  RecordingWriter(const std::string& path, const std::vector<std::string>& robots, const RecordingOrigin& origin);
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;
  ~RecordingWriter();
  // World frames: appends one frame; false (and error()) when the write failed.
  bool write(const shm::WorldFrame& frame);
  // Control cycles: appends one cycle; `frame` is the frame it carries (report.header.frame_attached),
  // else null. Cycles are expected one after the other: a cycle number that jumps counts the
  // cycles in between as missing (the telemetry ring was full). A cycle run with reloaded
  // behaviours (another behaviours_generation than the first cycle's) ends the recording, since a
  // replay runs one behaviour set: error() says at which cycle. Not for a real-time thread.
  bool write(const rt::CycleReport& report, const shm::WorldFrame* frame);
  // A recording ends, whole, before it would pass the 4 GiB read_recording takes (error() says so).
  // Flushes and closes; false when anything failed on the way or the recording ended early (full()
  // stays true only when it ended at its limit and all it holds was written).
  bool close();
  // Closes and removes the file when it holds no frame and no cycle (a start-up that failed); only a
  // regular file the path still names, never a device.
  void discard_if_empty();
  // What the file holds: after a write that failed (a full disk, a file size limit), only the
  // records it holds whole, for the file is cut back to the last of them.
  [[nodiscard]] std::uint64_t frames() const noexcept { return frames_; }
  [[nodiscard]] std::uint64_t cycles() const noexcept { return cycles_; }
  [[nodiscard]] std::uint64_t missing_cycles() const noexcept { return missing_; }
  // "210 cycles and 64 frames" (a recording of control cycles), "1 frame".
  [[nodiscard]] std::string holds() const;
  // What it holds and where, for the line said at the end: "210 cycles and 64 frames into PATH", or
  // "nothing kept" when the file was removed (not even its header reached it: error() says so).
  [[nodiscard]] std::string kept() const;
  // A write that failed: why, and where the file, cut back to its last whole record, now ends
  // ("...: No space left on device: the recording ends, whole, with cycle 210").
  [[nodiscard]] const std::string& error() const noexcept { return error_; }

  // A limit on the space recordings take (`run --record DIR --record-max-mb N`): this recording and
  // `older` (the other recordings in its directory, oldest first: recordings_in) together stay
  // within `max_bytes`. The oldest of `older` are deleted as this one grows (now, and on later
  // writes); when none is left and the next record would pass the limit, the recording ends there,
  // whole (error() says so, naming `option`, full() is true) and the robots run on.
  void limit_space(std::uint64_t max_bytes, std::vector<RecordingFile> older,
                   std::string option = "--record-max-mb");
  // The recording ended, whole, at the limit of limit_space (what error() says).
  [[nodiscard]] bool full() const noexcept { return full_; }
  // What the limit has done, one line for each recording deleted (or that could not be deleted), in
  // order; only grows.
  [[nodiscard]] const std::vector<std::string>& deletions() const noexcept { return deletions_; }
  [[nodiscard]] std::uint64_t bytes() const noexcept { return bytes_; }

 private:
  void open(std::uint32_t version, const std::vector<std::string>& robots, const RecordingOrigin& origin);
  bool put(const void* data, std::size_t n);
  // A record written whole (into stdio's buffer): where it ends, and what the file holds up to there.
  void mark() noexcept;
  // After a write or flush that failed with `err`: drops what stdio still buffers, cuts the file
  // back to the last record it holds whole (the file system took some prefix of the stream), or
  // removes it when not even the header is whole, closes it, and says so in error() (in place of
  // what it said, with `replace_error`).
  void cut_to_whole(int err, bool replace_error);
  // Unlinks the file open as `fd` when it is a regular file the path still names; true if it did.
  [[nodiscard]] bool remove_written(int fd) const noexcept;
  // Where the recording ends: "with cycle 210", "after 64 frames".
  [[nodiscard]] std::string ends() const;
  // Room for `n` more bytes within the limit, deleting the oldest older recordings as needed, and
  // within the 4 GiB read_recording takes; false (error() set) when there is none.
  bool make_room(std::uint64_t n);

  std::FILE* f_ = nullptr;
  std::string path_;
  bool removed_ = false;  // the file is gone: not even its header reached it
  std::uint32_t version_ = kRecordingVersion;
  std::size_t robots_ = 0;
  std::uint64_t frames_ = 0;
  std::uint64_t cycles_ = 0;
  std::uint64_t last_cycle_ = 0;
  std::uint64_t missing_ = 0;
  int generation_ = -1;                 // control cycles: the first cycle's behaviours_generation
  std::vector<unsigned char> payload_;  // control cycles: the record being written
  std::string error_;
  std::uint64_t bytes_ = 0;      // written so far, header included
  std::uint64_t max_bytes_ = 0;  // limit_space: 0, none
  std::vector<RecordingFile> older_;  // limit_space: not deleted yet, oldest first
  std::size_t next_older_ = 0;
  std::uint64_t older_bytes_ = 0;
  std::uint64_t kept_bytes_ = 0;  // older recordings that could not be deleted
  std::vector<std::string> deletions_;
  std::string limit_option_;
  bool full_ = false;
  // The ends of the last records (a ring; stdio's buffer holds a few records at most, so the file
  // after a failed write ends within the last of them), the header's first.
  struct Mark {
    std::uint64_t bytes = 0;
    std::uint64_t frames = 0;
    std::uint64_t cycles = 0;
    std::uint64_t last_cycle = 0;
    std::uint64_t missing = 0;
  };
  std::array<Mark, 64> marks_{};
  std::size_t marks_made_ = 0;
};

struct Recording {
  std::uint32_t version = 0;
  [[nodiscard]] bool of_cycles() const noexcept {
    return version == kCycleRecordingVersion2 || version == kCycleRecordingVersion;
  }
  std::vector<shm::WorldFrame> frames;  // every complete, intact frame, in order
  // Versions 2 and 3:
  struct Cycle {
    rt::CycleHeader header;
    std::int64_t frame = -1;   // index in `frames` of the frame the cycle used; -1: none had come
    std::size_t robots_at = 0;  // where its robots start in robot_bytes
  };
  std::vector<std::string> robots;         // the robots the cycles are of, in order
  RecordingOrigin origin;                  // version 1: none; 2: only behaviours_hash (0 in the first files)
  std::size_t records_at = 0;              // the byte where the first cycle record starts
  std::vector<Cycle> cycles;               // every complete, intact cycle, in order
  std::vector<unsigned char> robot_bytes;  // the cycles' robots as recorded (checked)
  std::string error;                       // "" when the whole file is good; else where and what

  // A cycle's robots as they were reported (the unused ends of a decision's arrays 0).
  void robots_of(const Cycle& c, std::vector<rt::RobotReport>& out) const;
};

// The controller over a recording, every configured robot stepped (engine, motion, command
// generator) as on the control PC: version 1, one control cycle per frame at its capture time;
// versions 2 and 3, the recorded cycles, each at its cycle time with the frame it used. The same
// recording, configuration and behaviours give the same commands, bit for bit.
struct CycleInput {
  const shm::WorldFrame* frame = nullptr;  // null: the cycle had no frame
  std::int64_t now_ns = 0;
};

// Reads a recording one record at a time, holding one record (a few kilobytes) whatever the size
// of the file: what `replay` streams through, so a recording of a day's run replays in the memory
// of a short one. It checks everything and says where a recording is wrong as Recording does (it
// is what parse_recording and read_recording read with). Never throws, never reads outside.
class RecordingReader {
 public:
  static constexpr std::size_t kReadAhead = 256 * 1024;
  // A file: regular files only, at most 4 GiB; its size when opened is what it reads (so a
  // recording still being written reads the same in every pass). It reads `read_ahead` bytes at a
  // time (or a record, when that is more).
  explicit RecordingReader(const std::string& path, std::size_t read_ahead = kReadAhead);
  // Bytes in memory, which must outlive the reader (`name` for messages).
  RecordingReader(std::span<const unsigned char> bytes, std::string name);
  RecordingReader(const RecordingReader&) = delete;
  RecordingReader& operator=(const RecordingReader&) = delete;
  ~RecordingReader();

  // The head: version 0 when the file is not a recording this build reads (error() says why).
  [[nodiscard]] std::uint32_t version() const noexcept { return version_; }
  [[nodiscard]] bool of_cycles() const noexcept {
    return version_ == kCycleRecordingVersion2 || version_ == kCycleRecordingVersion;
  }
  [[nodiscard]] const std::vector<std::string>& robots() const noexcept { return robots_; }
  [[nodiscard]] const RecordingOrigin& origin() const noexcept { return origin_; }
  [[nodiscard]] std::size_t records_at() const noexcept { return records_at_; }
  [[nodiscard]] std::uint64_t size() const noexcept { return size_; }  // the bytes it reads

  // Reads the next record: true when it is intact; false at the end (error() empty: the recording
  // is whole) or at the first record that is cut or wrong (error() says where and what), after
  // which it reads no more.
  bool next();
  // Back to the first record, for another pass over the same file (the one opened: renamed over or
  // deleted since, it is still what is read) and the same bytes.
  void rewind();
  [[nodiscard]] const std::string& error() const noexcept { return error_; }
  [[nodiscard]] std::uint64_t records() const noexcept { return records_; }  // intact records read
  [[nodiscard]] std::uint64_t frames() const noexcept { return frames_; }    // the frames among them

  // The record next() read. Versions 1 and 4: its frame. Versions 2 and 3: the cycle's header, the
  // frame it used (null: none had come), whether the record carried that frame (its first use),
  // and its robots as they were reported.
  [[nodiscard]] const shm::WorldFrame* frame() const noexcept;
  [[nodiscard]] const rt::CycleHeader& header() const noexcept { return header_; }
  [[nodiscard]] bool frame_attached() const noexcept { return attached_; }
  [[nodiscard]] std::span<const unsigned char> robot_bytes() const noexcept { return robot_bytes_; }
  void robots(std::vector<rt::RobotReport>& out) const;
  [[nodiscard]] CycleInput input() const noexcept;  // the frame (or none) and the time of the cycle

 private:
  bool fetch(std::uint64_t offset, std::size_t n, std::span<const unsigned char>& out);
  void read_head();
  bool read_origin(std::uint64_t& offset);
  bool next_cycle();
  bool next_frame();
  [[nodiscard]] std::string at(std::uint64_t offset) const;

  std::string name_;
  int fd_ = -1;
  std::span<const unsigned char> memory_;
  std::vector<unsigned char> buffer_;  // a file's bytes from window_at_: the record being read, and ahead
  std::uint64_t window_at_ = 0;
  std::size_t read_ahead_ = kReadAhead;
  std::uint64_t size_ = 0;
  std::uint32_t version_ = 0;
  std::vector<std::string> robots_;
  RecordingOrigin origin_;
  std::size_t records_at_ = 0;
  std::uint64_t offset_ = 0;  // where the next record starts
  std::uint64_t records_ = 0;
  std::uint64_t frames_ = 0;
  bool done_ = false;
  bool head_ok_ = false;  // the head was read and is good: rewind() can start again
  std::string error_;
  shm::WorldFrame frame_{};  // the last frame read (the one later cycles without their own use)
  bool have_frame_ = false;  // frame_ holds one
  rt::CycleHeader header_{};
  bool attached_ = false;
  std::span<const unsigned char> robot_bytes_;
};

// Parses a recording held in memory (`name` for messages). Never throws, never reads outside.
[[nodiscard]] Recording parse_recording(std::span<const unsigned char> bytes, const std::string& name);
// Reads a file (regular files only, at most 4 GiB) into memory: every frame and cycle.
[[nodiscard]] Recording read_recording(const std::string& path);

// What a recording holds, from one pass through it in the memory of one record: for `replay --info`
// and for what a replay says before it runs.
struct RecordingSummary {
  std::uint32_t version = 0;  // 0: not a recording this build reads (error says why)
  [[nodiscard]] bool of_cycles() const noexcept {
    return version == kCycleRecordingVersion2 || version == kCycleRecordingVersion;
  }
  std::vector<std::string> robots;
  RecordingOrigin origin;
  std::uint64_t cycles = 0;  // intact cycle records (versions 2 and 3)
  std::uint64_t frames = 0;  // intact frames
  std::int64_t first_ns = 0;  // the first and last cycle times (capture times of frames)
  std::int64_t last_ns = 0;
  std::uint64_t first_number = 0;  // the first and last cycle numbers (frame numbers)
  std::uint64_t last_number = 0;
  std::uint64_t bytes = 0;  // the bytes it read (the file's size when it was opened)
  std::string error;        // "" when the whole file is good; else where and what
};
[[nodiscard]] RecordingSummary summarize_recording(const std::string& path);
// The same from a reader fresh from its head (or rewound), which it reads to its end.
[[nodiscard]] RecordingSummary summarize_recording(RecordingReader& reader);

// The recording's cycles (pointing into it).
[[nodiscard]] std::vector<CycleInput> cycle_inputs(const Recording& r);
[[nodiscard]] std::vector<CycleInput> cycle_inputs(const std::vector<shm::WorldFrame>& frames);

// One robot's decision in one cycle, by name: two behaviour sets number their behaviours apart.
struct DecisionView {
  struct Candidate {
    std::string behaviour;
    std::uint32_t depth = 0;  // the level it competed in (the root's children: 1)
    float applicability = 0;
    float activation = 0;
  };
  std::vector<std::string> path;  // root first; "behaviour" or "behaviour/state"
  std::string intent;             // what the engine wants, in words
  shm::Command command;           // what the link is given
  std::vector<Candidate> candidates;
};

// Control cycles: the first cycle where the replay does not decide or command what was recorded.
struct ReplayMismatch {
  std::uint64_t index = 0;  // among the recording's cycles, from 0
  std::uint64_t cycle = 0;  // the control thread's cycle number
  std::int64_t now_ns = 0;
  std::string robot;
  std::string what;  // which part differs: "decision", "command", "decision and command", "safe stop"
  DecisionView recorded;
  DecisionView replayed;
};

// The hash of a command stream that `replay` prints and `sim --json` gives as command_hash: FNV-1a
// 64 over every command's fields (not its padding), in the order the controller made them, so a
// recorded seed's run and the replay of its recording hash the same.
class CommandHash {
 public:
  void add(const shm::Command& c) noexcept;
  [[nodiscard]] std::uint64_t value() const noexcept { return h_; }

 private:
  template <typename T>
  void bytes(const T& v) noexcept;
  std::uint64_t h_ = config::fnv1a64({});
};

struct ReplayResult {
  std::uint64_t frames = 0;                // cycles run (version 1: one per frame)
  std::uint64_t stale_cycles = 0;          // cycles whose robots got a safe stop
  std::uint64_t future_frames = 0;         // of those, frames dated after their cycle (rt::Controller)
  std::uint64_t implausible_objects = 0;   // found objects taken as not seen (rt::Controller)
  std::uint64_t hash = 0;                  // CommandHash of every command, in order
  std::vector<std::uint64_t> moving;       // per robot: velocity commands with some motion
  std::vector<std::uint64_t> kicks;        // per robot: commands with a kick
  // Control cycles: cycles checked and the same as recorded; the first that is not (the replay stops
  // there); and a jump in the cycle numbers (the daemon's telemetry ring was full), after which
  // the engine's state is unknown, so the replay stops there too.
  std::uint64_t verified = 0;
  bool mismatch = false;
  ReplayMismatch first_mismatch;
  std::uint64_t missing_cycles = 0;  // the gap's length (0: none)
  std::uint64_t missing_after = 0;   // the cycle number before it (0: the recording starts late)
};
// Called after each replayed cycle with its input and the controller that ran it (its robots'
// decisions and commands): for a picture of the replay.
using ReplayObserver = std::function<void(const CycleInput&, const rt::Controller&)>;
// Throws std::runtime_error when the configuration does not fit the table, or (control cycles) its
// robots are not the recording's.
[[nodiscard]] ReplayResult replay(const config::SystemConfig& cfg, const behaviours::Table& table,
                                  const Recording& recording, const ReplayObserver& observe = {});
[[nodiscard]] ReplayResult replay(const config::SystemConfig& cfg, const behaviours::Table& table,
                                  const std::vector<shm::WorldFrame>& frames);
// The same, streamed from a reader fresh from its head (memory that does not grow with the recording).
[[nodiscard]] ReplayResult replay(const config::SystemConfig& cfg, const behaviours::Table& table,
                                  RecordingReader& reader, const ReplayObserver& observe = {});

// Replays a recording with two behaviour sets (the same configuration: robots, roots, timing) and
// finds the first cycle where a robot's decision differs: its running path (behaviours and
// states, by name) or its command. `a` and `b` then hold that cycle's decisions on both sides,
// with every candidate's applicability and activation: why they differ.
struct ReplayDifference {
  std::uint64_t frames = 0;       // cycles compared (all of them when nothing differs)
  bool differs = false;
  std::uint64_t cycle = 0;        // the first that differs, counted from 0
  std::int64_t capture_time_ns = 0;  // its cycle time (version 1: the frame's capture time)
  std::uint64_t recorded_cycle = 0;  // control cycles from a RecordingReader: the control thread's number of it
  std::string robot;
  DecisionView a;
  DecisionView b;
};
// Throws std::runtime_error when the configuration does not fit a table (a root it lacks).
[[nodiscard]] ReplayDifference first_difference(const config::SystemConfig& cfg, const behaviours::Table& a,
                                                const behaviours::Table& b,
                                                const std::vector<CycleInput>& cycles);
[[nodiscard]] ReplayDifference first_difference(const config::SystemConfig& cfg, const behaviours::Table& a,
                                                const behaviours::Table& b, RecordingReader& reader);

}  // namespace archangel::drivers
