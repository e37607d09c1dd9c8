// Fuzz target: the recording reader. Whatever it keeps must be exactly the input's intact records:
// versions 1 and 4, the frames at their places (after the origin in version 4); versions 2 and 3,
// the cycles, which written again (with the frames they carried) give back the input's bytes up to
// where the reader stopped, and the source hash of the behaviours that decided is the header's.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <sys/mman.h>
#include <unistd.h>

#include <archangel/drivers/recording.hpp>

namespace {

using namespace archangel;

void check_cycles(const std::uint8_t* data, std::size_t size, const drivers::Recording& r) {
  std::uint64_t behaviours = 0;  // a header of control cycles is whole, or the version would be unknown
  std::memcpy(&behaviours, data + 24, 8);
  if (r.origin.behaviours_hash != behaviours) std::abort();
  if (r.cycles.empty() && !r.error.empty()) {  // refused in the header, the names or the origin: nothing kept
    if (!r.frames.empty()) std::abort();
    return;
  }
  // The records start after the names (version 2) and the origin (version 3), which written again
  // give back the input's bytes.
  const std::size_t names_end = drivers::kRecordingHeaderBytes + r.robots.size() * drivers::kRobotNameBytes + 4;
  const std::size_t start = r.records_at;
  if (r.version == drivers::kCycleRecordingVersion2 ? start != names_end : start < names_end + 8) std::abort();
  if (start > size) std::abort();
  std::vector<unsigned char> again;
  std::vector<rt::RobotReport> robots;
  rt::CycleReport report;
  std::size_t frames = 0;
  for (const auto& c : r.cycles) {
    report.header = c.header;
    r.robots_of(c, robots);
    if (robots.size() != c.header.robot_count) std::abort();
    for (std::size_t k = 0; k < robots.size(); ++k) report.robots[k] = robots[k];
    const shm::WorldFrame* frame = nullptr;
    if (c.header.frame_attached != 0) {
      if (frames >= r.frames.size() || c.frame != static_cast<std::int64_t>(frames)) std::abort();
      frame = &r.frames[frames++];
    }
    drivers::append_cycle_record(report, frame, again);
  }
  if (frames != r.frames.size()) std::abort();
  if (start + again.size() > size) std::abort();
  if (!again.empty() && std::memcmp(data + start, again.data(), again.size()) != 0) std::abort();
  if (r.error.empty() && start + again.size() != size) std::abort();
}

// Streamed from a file (a memfd), a few bytes at a time, the reader reads the same records and says
// the same of the damage as when it parses the bytes in memory, and the same again rewound.
void check_streamed(const std::uint8_t* data, std::size_t size) {
  using namespace archangel::drivers;
  static const int fd = ::memfd_create("fuzz.rec", MFD_CLOEXEC);
  if (fd < 0 || ::ftruncate(fd, 0) != 0) std::abort();
  if (size != 0 && ::pwrite(fd, data, size, 0) != static_cast<ssize_t>(size)) std::abort();
  const std::string path = "/proc/self/fd/" + std::to_string(fd);
  const Recording m = parse_recording(std::span<const unsigned char>(data, size), path);
  RecordingReader reader(path, size == 0 ? 1 : 1 + data[size - 1] % 97);
  if (reader.version() != m.version || reader.robots() != m.robots || reader.records_at() != m.records_at) std::abort();
  std::size_t frames = 0;
  std::size_t cycles = 0;
  while (reader.next()) {
    if (!m.of_cycles()) {
      if (frames >= m.frames.size() || std::memcmp(reader.frame(), &m.frames[frames++], sizeof(shm::WorldFrame)) != 0) {
        std::abort();
      }
      continue;
    }
    if (cycles >= m.cycles.size()) std::abort();
    const Recording::Cycle& c = m.cycles[cycles++];
    if (std::memcmp(&reader.header(), &c.header, sizeof c.header) != 0) std::abort();
    const shm::WorldFrame* f = reader.frame();
    if ((f == nullptr) != (c.frame < 0)) std::abort();
    if (f != nullptr && std::memcmp(f, &m.frames[static_cast<std::size_t>(c.frame)], sizeof *f) != 0) std::abort();
    const std::size_t end = cycles < m.cycles.size() ? m.cycles[cycles].robots_at : m.robot_bytes.size();
    const auto robots = reader.robot_bytes();
    if (robots.size() != end - c.robots_at ||
        (!robots.empty() && std::memcmp(robots.data(), m.robot_bytes.data() + c.robots_at, robots.size()) != 0)) {
      std::abort();
    }
  }
  if (reader.error() != m.error || reader.records() != (m.of_cycles() ? m.cycles.size() : m.frames.size())) std::abort();
  if (!m.of_cycles() && frames != m.frames.size()) std::abort();
  // Rewound, it reads the same again.
  reader.rewind();
  const RecordingSummary again = summarize_recording(reader);
  if (again.error != m.error || again.frames != m.frames.size() || again.cycles != m.cycles.size()) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace archangel::drivers;
  check_streamed(data, size);
  const Recording r = parse_recording(std::span<const unsigned char>(data, size), "fuzz.rec");
  if (r.of_cycles()) {
    check_cycles(data, size, r);
    return 0;
  }
  if (!r.cycles.empty()) std::abort();
  if (r.records_at == 0) {  // refused in the header or (version 4) the origin: nothing kept
    if (r.error.empty() || !r.frames.empty()) std::abort();
    return 0;
  }
  // World frames: after the header (version 1) or after the header and the origin (version 4).
  const std::size_t start = r.records_at;
  const bool placed =
      r.version == kRecordingVersion ? start == kRecordingHeaderBytes : start >= kRecordingHeaderBytes + 8;
  if (!placed) std::abort();
  for (std::size_t k = 0; k < r.frames.size(); ++k) {
    const std::size_t at = start + k * kRecordBytes + 4;
    if (at + sizeof(r.frames[k]) > size || std::memcmp(data + at, &r.frames[k], sizeof(r.frames[k])) != 0) std::abort();
  }
  if (r.error.empty() && size != start + r.frames.size() * kRecordBytes) std::abort();
  return 0;
}
