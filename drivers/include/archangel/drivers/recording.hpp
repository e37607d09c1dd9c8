#pragma once
// Recordings of world frames (`archangel record` writes what the vision side publishes;
// `archangel replay` runs the controller over it, deterministically, for CI and for behaviour
// authors, and with `--against` finds where another behaviour set first decides otherwise).
// The file:
//
//   header, 32 bytes: magic "ARCHREC\0", version (1), byte-order mark 0x01020304, frame size
//                     (sizeof(shm::WorldFrame)), 12 reserved bytes (0)
//   records:          CRC-32 (IEEE, of the frame's bytes), then the frame's bytes
//
// Integers are in the writing machine's byte order; the mark says which (a recording from a
// machine of the other order is refused). The reader checks everything and says where a file is
// wrong: a truncated tail keeps every complete frame before it; a bad CRC stops at that frame.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include <archangel/behaviours/table.hpp>
#include <archangel/config/system.hpp>
#include <archangel/shm/messages.hpp>

namespace archangel::drivers {

inline constexpr char kRecordingMagic[8] = {'A', 'R', 'C', 'H', 'R', 'E', 'C', '\0'};
inline constexpr std::uint32_t kRecordingVersion = 1;
inline constexpr std::size_t kRecordingHeaderBytes = 32;
inline constexpr std::size_t kRecordBytes = 4 + sizeof(shm::WorldFrame);

[[nodiscard]] std::uint32_t crc32(std::span<const unsigned char> bytes) noexcept;

class RecordingWriter {
 public:
  // Creates (truncates) `path` and writes the header. Throws std::runtime_error when it cannot.
  explicit RecordingWriter(const std::string& path);
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;
  ~RecordingWriter();
  // Appends one frame; false (and error()) when the write failed.
  bool write(const shm::WorldFrame& frame);
  // Flushes and closes; false when anything failed on the way.
  bool close();
  [[nodiscard]] std::uint64_t frames() const noexcept { return frames_; }
  [[nodiscard]] const std::string& error() const noexcept { return error_; }

 private:
  std::FILE* f_ = nullptr;
  std::string path_;
  std::uint64_t frames_ = 0;
  std::string error_;
};

struct Recording {
  std::vector<shm::WorldFrame> frames;  // every complete, intact frame, in order
  std::string error;                    // "" when the whole file is good; else where and what
};

// Parses a recording held in memory (`name` for messages). Never throws, never reads outside.
[[nodiscard]] Recording parse_recording(std::span<const unsigned char> bytes, const std::string& name);
// Reads a file (regular files only, at most 4 GiB).
[[nodiscard]] Recording read_recording(const std::string& path);

// The controller over a recording: one control cycle per frame at the frame's capture time, every
// configured robot stepped (engine, motion, command generator) as on the control PC. The same
// recording, configuration and behaviours give the same commands, bit for bit.
struct ReplayResult {
  std::uint64_t frames = 0;
  std::uint64_t stale_cycles = 0;          // frames whose robots got a safe stop
  std::uint64_t future_frames = 0;         // of those, frames dated after their cycle (rt::Controller)
  std::uint64_t implausible_objects = 0;   // found objects taken as not seen (rt::Controller)
  std::uint64_t hash = 0;                  // FNV-1a 64 over every command's fields, in order
  std::vector<std::uint64_t> moving;       // per robot: velocity commands with some motion
  std::vector<std::uint64_t> kicks;        // per robot: commands with a kick
};
// Throws std::runtime_error when the configuration does not fit the table.
[[nodiscard]] ReplayResult replay(const config::SystemConfig& cfg, const behaviours::Table& table,
                                  const std::vector<shm::WorldFrame>& frames);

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

// Replays a recording with two behaviour sets (the same configuration: robots, roots, timing) and
// finds the first cycle where a robot's decision differs: its running path (behaviours and
// states, by name) or its command. `a` and `b` then hold that cycle's decisions on both sides,
// with every candidate's applicability and activation: why they differ.
struct ReplayDifference {
  std::uint64_t frames = 0;       // cycles compared (all of them when nothing differs)
  bool differs = false;
  std::uint64_t cycle = 0;        // the first that differs, counted from 0
  std::int64_t capture_time_ns = 0;
  std::string robot;
  DecisionView a;
  DecisionView b;
};
// Throws std::runtime_error when the configuration does not fit a table (a root it lacks).
[[nodiscard]] ReplayDifference first_difference(const config::SystemConfig& cfg, const behaviours::Table& a,
                                                const behaviours::Table& b,
                                                const std::vector<shm::WorldFrame>& frames);

}  // namespace archangel::drivers
