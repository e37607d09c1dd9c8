#include "archangel/drivers/recording.hpp"

#include <fcntl.h>
#include <stdio_ext.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string_view>
#include <tuple>
#include <type_traits>

#include <archangel/behaviours/dump.hpp>
#include <archangel/behaviours/table_io.hpp>
#include <archangel/rt/controller.hpp>
#include <archangel/rt/posix.hpp>

#include "assembly.hpp"
#include "text.hpp"

namespace archangel::drivers {

namespace {

constexpr std::uint32_t kByteOrderMark = 0x01020304;
constexpr std::uint64_t kMaxFileBytes = 4ULL << 30;

void put32(unsigned char* p, std::uint32_t v) noexcept { std::memcpy(p, &v, 4); }
std::uint32_t get32(const unsigned char* p) noexcept {
  std::uint32_t v = 0;
  std::memcpy(&v, p, 4);
  return v;
}

void append(std::vector<unsigned char>& out, const void* data, std::size_t n) {
  const auto* b = static_cast<const unsigned char*>(data);
  out.insert(out.end(), b, b + n);
}

static_assert(std::is_standard_layout_v<behaviours::Decision> && std::is_trivially_copyable_v<behaviours::Decision>);
constexpr std::size_t kDecisionHead = offsetof(behaviours::Decision, candidates);
constexpr std::size_t kRobotHead = sizeof(shm::Command) + 8 + kDecisionHead;
constexpr std::size_t kRobotMax = kRobotHead + sizeof(behaviours::Candidate) * capacity::kReportedCandidates +
                                  sizeof(behaviours::DrawPrimitive) * capacity::kDrawPerCycle +
                                  4 * std::tuple_size_v<decltype(behaviours::Decision::marked)> + 8;

// A robot's report as a version 2 recording holds it: what the decision does not use is left out
// (and the path and states past path_length are written as 0), so equal decisions have equal bytes.
void encode_robot(const rt::RobotReport& r, std::vector<unsigned char>& out) {
  append(out, &r.command, sizeof r.command);
  const unsigned char stopped[8] = {r.stopped, 0, 0, 0, 0, 0, 0, 0};
  append(out, stopped, sizeof stopped);
  behaviours::Decision head;
  std::memcpy(static_cast<void*>(&head), &r.decision, kDecisionHead);
  const std::size_t used = std::min<std::size_t>(head.path_length, capacity::kBehaviourDepth);
  for (std::size_t k = used; k < capacity::kBehaviourDepth; ++k) head.path[k] = head.state[k] = 0;
  append(out, &head, kDecisionHead);
  const behaviours::Decision& d = r.decision;
  append(out, d.candidates.data(), sizeof d.candidates[0] * std::min<std::size_t>(d.candidate_count, d.candidates.size()));
  append(out, d.draw.data(), sizeof d.draw[0] * std::min<std::size_t>(d.draw_count, d.draw.size()));
  append(out, d.marked.data(), sizeof d.marked[0] * std::min<std::size_t>(d.marked_count, d.marked.size()));
  append(out, &d.tests_evaluated, 4);
  append(out, &d.positions_evaluated, 4);
}

// Reads one robot at `p` (at most `end`), into `out` when not null; "" when it is whole and
// sound, else what is wrong. Advances `p` past it.
std::string decode_robot(const unsigned char*& p, const unsigned char* end, rt::RobotReport* out) {
  if (static_cast<std::size_t>(end - p) < kRobotHead) return "a robot's report is cut short";
  rt::RobotReport r;
  std::memcpy(&r.command, p, sizeof r.command);
  r.stopped = p[sizeof r.command];
  std::memcpy(static_cast<void*>(&r.decision), p + sizeof r.command + 8, kDecisionHead);
  behaviours::Decision& d = r.decision;
  if (r.stopped > 1) return "a robot's safe-stop flag is " + std::to_string(r.stopped);
  if (std::any_of(p + sizeof r.command + 1, p + sizeof r.command + 8, [](unsigned char c) { return c != 0; })) {
    return "a robot's reserved bytes are not 0";
  }
  if (d.path_length > capacity::kBehaviourDepth || d.candidate_count > d.candidates.size() ||
      d.draw_count > d.draw.size() || d.marked_count > d.marked.size()) {
    return "a robot's decision claims more than a report holds (path " + std::to_string(d.path_length) +
           ", candidates " + std::to_string(d.candidate_count) + ", drawing " + std::to_string(d.draw_count) +
           ", marks " + std::to_string(d.marked_count) + ")";
  }
  for (std::size_t k = d.path_length; k < capacity::kBehaviourDepth; ++k) {
    if (d.path[k] != 0 || d.state[k] != 0) return "a robot's path has entries past its length";
  }
  const std::size_t rest = sizeof d.candidates[0] * d.candidate_count + sizeof d.draw[0] * d.draw_count +
                           sizeof d.marked[0] * d.marked_count + 8;
  if (static_cast<std::size_t>(end - p) < kRobotHead + rest) return "a robot's report is cut short";
  const unsigned char* q = p + kRobotHead;
  std::memcpy(d.candidates.data(), q, sizeof d.candidates[0] * d.candidate_count);
  q += sizeof d.candidates[0] * d.candidate_count;
  std::memcpy(d.draw.data(), q, sizeof d.draw[0] * d.draw_count);
  q += sizeof d.draw[0] * d.draw_count;
  std::memcpy(d.marked.data(), q, sizeof d.marked[0] * d.marked_count);
  q += sizeof d.marked[0] * d.marked_count;
  std::memcpy(&d.tests_evaluated, q, 4);
  std::memcpy(&d.positions_evaluated, q + 4, 4);
  p = q + 8;
  if (out != nullptr) *out = r;
  return "";
}

}  // namespace

std::uint32_t crc32(std::span<const unsigned char> bytes) noexcept { return behaviours::crc32(bytes); }

std::string recording_path(const std::string& given, std::int64_t unix_seconds, long pid) {
  struct stat st{};
  const bool directory = (!given.empty() && given.back() == '/') ||
                         (::stat(given.c_str(), &st) == 0 && S_ISDIR(st.st_mode));
  if (!directory) return given;
  const std::time_t t = static_cast<std::time_t>(unix_seconds);
  std::tm utc{};
  ::gmtime_r(&t, &utc);
  char name[64];
  std::snprintf(name, sizeof name, "archangel-%04d%02d%02d-%02d%02d%02d-%ld.rec", utc.tm_year + 1900, utc.tm_mon + 1,
                utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec, pid);
  return given + (given.back() == '/' ? "" : "/") + name;
}

std::vector<RecordingFile> recordings_in(const std::string& directory, const std::string& except) {
  namespace fs = std::filesystem;
  std::vector<RecordingFile> out;
  std::error_code ec;
  const fs::path skip_name = fs::path(except).filename();
  for (fs::directory_iterator it(directory, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    std::error_code entry_ec;
    if (name.size() < 14 || name.rfind("archangel-", 0) != 0 || !name.ends_with(".rec") ||
        !it->is_regular_file(entry_ec)) {
      continue;
    }
    if (!except.empty() && it->path().filename() == skip_name && fs::equivalent(it->path(), except, entry_ec)) continue;
    const std::uint64_t size = it->file_size(entry_ec);
    out.push_back({it->path().string(), entry_ec ? 0 : size});
  }
  std::sort(out.begin(), out.end(), [](const RecordingFile& a, const RecordingFile& b) { return a.path < b.path; });
  return out;
}

namespace {

// The origin's text: one `key=value` line per field that is said (hashes in hex, as shown).
std::string origin_text(const RecordingOrigin& o) {
  std::string t;
  const auto line = [&](const char* key, const std::string& value) {
    if (!value.empty()) t += std::string(key) + "=" + value + "\n";
  };
  line("configuration", o.configuration);
  if (o.configuration_hash != 0) line("configuration-hash", behaviours::hex64(o.configuration_hash));
  line("recorder", o.recorder);
  line("version", o.version);
  line("started", o.started);
  line("host", o.host);
  return t;
}

// Reads the origin's text into `o` (its behaviours_hash is the header's); "" or what is wrong.
std::string parse_origin(std::string_view text, RecordingOrigin& o) {
  std::size_t line = 0;
  while (!text.empty()) {
    ++line;
    const std::size_t end = text.find('\n');
    if (end == std::string_view::npos) return "line " + std::to_string(line) + " does not end";
    const std::string_view l = text.substr(0, end);
    text.remove_prefix(end + 1);
    const std::size_t eq = l.find('=');
    const bool key_ok = eq != std::string_view::npos && eq > 0 &&
                        std::all_of(l.begin(), l.begin() + static_cast<std::ptrdiff_t>(eq),
                                    [](char c) { return (c >= 'a' && c <= 'z') || c == '-'; });
    if (!key_ok || l.find('\0') != std::string_view::npos) {
      return "line " + std::to_string(line) + " is not key=value";
    }
    const std::string_view key = l.substr(0, eq);
    const std::string value(l.substr(eq + 1));
    if (key == "configuration") {
      o.configuration = value;
    } else if (key == "configuration-hash") {
      const char* end_of = value.data() + value.size();
      const auto [stop, ec] = std::from_chars(value.data(), end_of, o.configuration_hash, 16);
      if (value.empty() || value.size() > 16 || ec != std::errc() || stop != end_of) {
        return "line " + std::to_string(line) + ": configuration-hash is not 1 to 16 hex digits";
      }
    } else if (key == "recorder") {
      o.recorder = value;
    } else if (key == "version") {
      o.version = value;
    } else if (key == "started") {
      o.started = value;
    } else if (key == "host") {
      o.host = value;
    }  // a key of a later version: skipped
  }
  return "";
}

}  // namespace

std::string origin_path(const std::string& file) {
  if (file.empty()) return file;
  std::error_code ec;
  const std::filesystem::path absolute = std::filesystem::absolute(file, ec);
  return ec ? file : absolute.lexically_normal().string();
}

RecordingOrigin RecordingOrigin::of(const config::SystemConfig& cfg, std::string recorder) {
  RecordingOrigin o;
  o.configuration = cfg.files.empty() ? std::string() : origin_path(cfg.files.front());
  o.configuration_hash = cfg.files.empty() ? 0 : cfg.source_hash;
  o.recorder = std::move(recorder);
  o.version = ARCHANGEL_VERSION;
  return o;
}

RecordingOrigin RecordingOrigin::of(const config::SystemConfig& cfg, const behaviours::Table& table,
                                    std::string recorder) {
  RecordingOrigin o = of(cfg, std::move(recorder));
  o.behaviours_hash = table.source_hash;
  return o;
}

void RecordingOrigin::stamp_wall_clock() {
  const std::time_t t = std::time(nullptr);
  std::tm utc{};
  ::gmtime_r(&t, &utc);
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &utc);
  started = when;
  char name[256] = {};
  host = ::gethostname(name, sizeof name - 1) == 0 ? name : "";
}

namespace {

void check_origin(const std::string& path, const RecordingOrigin& origin) {
  for (const std::string* v : {&origin.configuration, &origin.recorder, &origin.version, &origin.started,
                               &origin.host}) {
    if (v->find_first_of(std::string_view("\n\0", 2)) != std::string::npos) {
      throw std::invalid_argument("recording " + path + ": its origin '" + *v + "' has a line break or NUL");
    }
  }
  if (origin_text(origin).size() > kMaxOriginBytes) {
    throw std::invalid_argument("recording " + path + ": its origin is longer than " +
                                std::to_string(kMaxOriginBytes) + " bytes");
  }
}

// Versions 3 and 4: the origin's section (size, CRC-32, text).
void append_origin(const RecordingOrigin& origin, std::vector<unsigned char>& out) {
  const std::string text = origin_text(origin);
  const auto* bytes = reinterpret_cast<const unsigned char*>(text.data());
  unsigned char head[8];
  put32(head, static_cast<std::uint32_t>(text.size()));
  put32(head + 4, crc32(std::span<const unsigned char>(bytes, text.size())));
  append(out, head, sizeof head);
  append(out, bytes, text.size());
}

}  // namespace

RecordingWriter::RecordingWriter(const std::string& path) : path_(path) { open(kRecordingVersion, {}, {}); }

RecordingWriter::RecordingWriter(const std::string& path, const RecordingOrigin& origin) : path_(path) {
  check_origin(path, origin);
  open(kFrameRecordingVersion, {}, origin);
}

RecordingWriter::RecordingWriter(const std::string& path, const std::vector<std::string>& robots,
                                 const RecordingOrigin& origin)
    : path_(path) {
  if (robots.size() > capacity::kRobotClients) {
    throw std::invalid_argument("recording " + path + ": " + std::to_string(robots.size()) + " robots: at most " +
                                std::to_string(capacity::kRobotClients));
  }
  for (const auto& name : robots) {
    if (name.empty() || name.size() >= kRobotNameBytes || name.find('\0') != std::string::npos) {
      throw std::invalid_argument("recording " + path + ": robot name '" + name + "': a recording takes names of 1 to " +
                                  std::to_string(kRobotNameBytes - 1) + " bytes, without NUL");
    }
  }
  check_origin(path, origin);
  open(kCycleRecordingVersion, robots, origin);
}

void RecordingWriter::open(std::uint32_t version, const std::vector<std::string>& robots,
                           const RecordingOrigin& origin) {
  version_ = version;
  robots_ = robots.size();
  f_ = std::fopen(path_.c_str(), "wb");
  if (f_ == nullptr) throw RecordingError(rt::errno_message("cannot write recording " + path_, errno));
  std::vector<unsigned char> h(kRecordingHeaderBytes);
  std::memcpy(h.data(), kRecordingMagic, 8);
  put32(h.data() + 8, version);
  put32(h.data() + 12, kByteOrderMark);
  put32(h.data() + 16, static_cast<std::uint32_t>(sizeof(shm::WorldFrame)));
  if (version == kCycleRecordingVersion) {
    put32(h.data() + 20, static_cast<std::uint32_t>(robots.size()));
    std::memcpy(h.data() + 24, &origin.behaviours_hash, 8);
    const std::size_t names = h.size();
    h.resize(names + robots.size() * kRobotNameBytes + 4);
    for (std::size_t i = 0; i < robots.size(); ++i) {
      std::memcpy(h.data() + names + i * kRobotNameBytes, robots[i].data(), robots[i].size());
    }
    const std::size_t end = h.size() - 4;
    put32(h.data() + end, crc32(std::span<const unsigned char>(h.data() + names, end - names)));
  }
  if (version == kCycleRecordingVersion || version == kFrameRecordingVersion) append_origin(origin, h);
  if (std::fwrite(h.data(), 1, h.size(), f_) != h.size()) {
    // A header longer than stdio's buffer (a long origin) that the disk did not take: what of it
    // went is no recording, and the file this made goes with it.
    const int err = errno;
    __fpurge(f_);
    const bool removed = remove_written(::fileno(f_));
    std::fclose(f_);
    f_ = nullptr;
    throw RecordingError(rt::errno_message("cannot write recording " + path_, err) +
                         (removed ? ": not even its header reached the file, which is removed" : ""));
  }
  bytes_ = h.size();
  mark();
}

void RecordingWriter::limit_space(std::uint64_t max_bytes, std::vector<RecordingFile> older, std::string option) {
  max_bytes_ = max_bytes;
  limit_option_ = std::move(option);
  older_ = std::move(older);
  next_older_ = 0;
  older_bytes_ = 0;
  kept_bytes_ = 0;
  for (const auto& o : older_) older_bytes_ += o.bytes;
  if (max_bytes_ != 0 && error_.empty()) (void)make_room(0);
}

using detail::count;

std::string RecordingWriter::ends() const {
  if (version_ != kCycleRecordingVersion) return "after " + count(frames_, "frame", "frames");
  return cycles_ == 0 ? std::string("before its first cycle") : "with cycle " + std::to_string(last_cycle_);
}

std::string RecordingWriter::holds() const {
  if (version_ != kCycleRecordingVersion) return count(frames_, "frame", "frames");
  return count(cycles_, "cycle", "cycles") + " and " + count(frames_, "frame", "frames");
}

std::string RecordingWriter::kept() const { return removed_ ? "nothing kept" : holds() + " into " + path_; }

bool RecordingWriter::make_room(std::uint64_t n) {
  if (bytes_ + n > kMaxFileBytes) {
    // What read_recording takes: a longer file would be a recording no replay reads.
    error_ = "recording " + path_ + ": it reached the 4 GiB a recording may have (what replay reads): it ends " + ends();
    return false;
  }
  if (max_bytes_ == 0) return true;
  namespace fs = std::filesystem;
  const auto mb = [](std::uint64_t b) {  // 30 kB, 2.5 MB, 300 MB
    char text[32];
    if (b < 1'000'000) {
      std::snprintf(text, sizeof text, "%llu kB", static_cast<unsigned long long>((b + 500) / 1000));
    } else {
      std::snprintf(text, sizeof text, b < 10'000'000 ? "%.1f MB" : "%.0f MB", static_cast<double>(b) / 1e6);
    }
    return std::string(text);
  };
  while (kept_bytes_ + older_bytes_ + bytes_ + n > max_bytes_ && next_older_ < older_.size()) {
    const RecordingFile& o = older_[next_older_++];
    older_bytes_ -= o.bytes;
    std::error_code ec;
    if (fs::remove(o.path, ec) || !ec) {
      deletions_.push_back("deleted the oldest recording " + o.path + " (" + mb(o.bytes) + ") to keep the recordings within " +
                           mb(max_bytes_));
    } else {
      // It stays, and still takes its space.
      kept_bytes_ += o.bytes;
      deletions_.push_back("cannot delete the old recording " + o.path + ": " + ec.message());
    }
  }
  if (kept_bytes_ + older_bytes_ + bytes_ + n <= max_bytes_) return true;
  error_ = "recording " + path_ + ": the recordings reached their limit of " + mb(max_bytes_) + " (" + limit_option_ +
           "): this one ends " + ends();
  full_ = true;
  return false;
}

void append_cycle_record(const rt::CycleReport& report, const shm::WorldFrame* frame, std::vector<unsigned char>& out) {
  const std::size_t start = out.size();
  out.resize(start + 8);
  append(out, &report.header, sizeof report.header);
  if (frame != nullptr) append(out, frame, sizeof *frame);
  for (std::size_t k = 0; k < report.header.robot_count && k < report.robots.size(); ++k) {
    encode_robot(report.robots[k], out);
  }
  const std::span<const unsigned char> body(out.data() + start + 8, out.size() - start - 8);
  put32(out.data() + start, static_cast<std::uint32_t>(body.size()));
  put32(out.data() + start + 4, crc32(body));
}

RecordingWriter::~RecordingWriter() { (void)close(); }

bool RecordingWriter::put(const void* data, std::size_t n) {
  if (std::fwrite(data, 1, n, f_) == n) {
    bytes_ += n;
    return true;
  }
  cut_to_whole(errno, true);
  return false;
}

void RecordingWriter::mark() noexcept {
  marks_[marks_made_++ % marks_.size()] = {bytes_, frames_, cycles_, last_cycle_, missing_};
}

bool RecordingWriter::remove_written(int fd) const noexcept {
  // Only a regular file, and only while the path still names the one open here: never a device
  // (--record /dev/full), nor a file made at the path since.
  struct stat open_file {};
  struct stat named {};
  return ::fstat(fd, &open_file) == 0 && S_ISREG(open_file.st_mode) && ::stat(path_.c_str(), &named) == 0 &&
         named.st_dev == open_file.st_dev && named.st_ino == open_file.st_ino && ::unlink(path_.c_str()) == 0;
}

void RecordingWriter::cut_to_whole(int err, bool replace_error) {
  const int fd = ::fileno(f_);
  __fpurge(f_);  // what the file system did not take: written by fclose, it would land past the cut
  std::string where = ": the file is not a whole recording";
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    where.clear();  // a device or FIFO: what reached it is not ours to cut
  } else {
    const auto on_disk = static_cast<std::uint64_t>(st.st_size);
    bool cut = false;
    for (std::size_t k = 0; k < std::min(marks_made_, marks_.size()); ++k) {
      const Mark& m = marks_[(marks_made_ - 1 - k) % marks_.size()];  // the newest first
      if (m.bytes > on_disk) continue;
      cut = true;
      if (::ftruncate(fd, static_cast<off_t>(m.bytes)) == 0) {
        bytes_ = m.bytes;
        frames_ = m.frames;
        cycles_ = m.cycles;
        last_cycle_ = m.last_cycle;
        missing_ = m.missing;
        where = ": the recording ends, whole, " + ends();
      }
      break;
    }
    // Not even the header reached the file (the first flush failed): it holds nothing to replay, so
    // it goes, unless the path names another file by now.
    if (!cut && marks_made_ <= marks_.size() && remove_written(fd)) {
      bytes_ = frames_ = cycles_ = last_cycle_ = missing_ = 0;
      removed_ = true;
      where = ": not even its header reached the file, which is removed";
    }
  }
  std::fclose(f_);
  f_ = nullptr;
  if (replace_error || error_.empty()) {
    error_ = rt::errno_message("cannot write recording " + path_, err) + where;
  } else {
    error_ += where.empty() ? "" : " (and a write failed" + where + ")";
  }
}

bool RecordingWriter::write(const shm::WorldFrame& frame) {
  if (f_ == nullptr || !error_.empty()) return false;
  if (version_ != kRecordingVersion && version_ != kFrameRecordingVersion) {
    error_ = "recording " + path_ + ": a recording of control cycles takes cycles, not frames";
    return false;
  }
  unsigned char crc[4];
  put32(crc, crc32(std::span<const unsigned char>(reinterpret_cast<const unsigned char*>(&frame), sizeof frame)));
  if (!make_room(4 + sizeof frame) || !put(crc, 4) || !put(&frame, sizeof frame)) return false;
  ++frames_;
  mark();
  return true;
}

bool RecordingWriter::write(const rt::CycleReport& report, const shm::WorldFrame* frame) {
  if (f_ == nullptr || !error_.empty()) return false;
  const rt::CycleHeader& h = report.header;
  if (version_ != kCycleRecordingVersion || h.robot_count != robots_) {
    error_ = "recording " + path_ + ": a cycle of " + std::to_string(h.robot_count) + " robots for a recording of " +
             (version_ == kCycleRecordingVersion ? std::to_string(robots_) + " robots" : std::string("frames"));
    return false;
  }
  if ((h.frame_attached != 0) != (frame != nullptr)) {
    error_ = "recording " + path_ + ": cycle " + std::to_string(h.cycle) +
             (frame != nullptr ? ": a frame for a cycle that carries none" : ": it carries a frame, none was given");
    return false;
  }
  if (generation_ < 0) generation_ = h.behaviours_generation;
  if (h.behaviours_generation != generation_) {
    error_ = "recording " + path_ + ": behaviours reloaded at cycle " + std::to_string(h.cycle) +
             ": the recording ends with cycle " + std::to_string(last_cycle_) + " (a replay runs one behaviour set)";
    return false;
  }
  payload_.clear();
  append_cycle_record(report, frame, payload_);
  if (!make_room(payload_.size())) return false;
  const std::uint64_t expected = last_cycle_ + 1;
  if (h.cycle > expected) missing_ += h.cycle - expected;
  last_cycle_ = h.cycle;
  if (!put(payload_.data(), payload_.size())) return false;
  ++cycles_;
  if (frame != nullptr) ++frames_;
  mark();
  return true;
}

bool RecordingWriter::close() {
  if (f_ == nullptr) return error_.empty();
  if (std::fflush(f_) != 0 || std::ferror(f_) != 0) {
    // A recording ended at its limit is whole only if all of it was written: said as the write's.
    cut_to_whole(errno, error_.empty() || full_);
    full_ = false;
    return false;
  }
  // All was flushed; a file system may still say at the close that it could not keep it (NFS, a
  // quota): then its end is not known to be whole.
  const bool closed = std::fclose(f_) == 0;
  const int err = errno;
  f_ = nullptr;
  if (!closed && error_.empty()) {
    error_ = rt::errno_message("cannot write recording " + path_, err) + ": its end may not be on the disk";
  }
  return closed && error_.empty();
}

void RecordingWriter::discard_if_empty() {
  if (f_ == nullptr || frames_ != 0 || cycles_ != 0) return;
  // Only the file this made: never a device (`run --record /dev/null` whose RouDi is not there
  // would, as root, remove /dev/null), nor a file made at the path since.
  (void)remove_written(::fileno(f_));
  std::fclose(f_);
  f_ = nullptr;
}

RecordingReader::RecordingReader(std::span<const unsigned char> bytes, std::string name)
    : name_(std::move(name)), memory_(bytes), size_(bytes.size()) {
  read_head();
}

RecordingReader::RecordingReader(const std::string& path, std::size_t read_ahead)
    : name_(path), read_ahead_(read_ahead) {
  done_ = true;  // until the head is read
  struct stat st{};
  if (::stat(path.c_str(), &st) != 0) {
    error_ = rt::errno_message("cannot read recording " + path, errno);
    return;
  }
  if (!S_ISREG(st.st_mode)) {
    error_ = path + ": not a regular file";
    return;
  }
  // O_NONBLOCK: should the path have become a FIFO since, opening it does not wait for a writer.
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd_ < 0 || ::fstat(fd_, &st) != 0) {
    error_ = rt::errno_message("cannot read recording " + path, errno);
    return;
  }
  if (!S_ISREG(st.st_mode)) {
    error_ = path + ": not a regular file";
    return;
  }
  if (static_cast<std::uint64_t>(st.st_size) > kMaxFileBytes) {
    error_ = path + ": " + std::to_string(st.st_size) + " bytes: larger than the 4 GiB a recording may have";
    return;
  }
  size_ = static_cast<std::uint64_t>(st.st_size);
  read_head();
}

RecordingReader::~RecordingReader() {
  if (fd_ >= 0) ::close(fd_);
}

std::string RecordingReader::at(std::uint64_t offset) const {
  return name_ + ": byte " + std::to_string(offset) + ": ";
}

// `n` bytes at `offset` (within size_, which the callers check) into `out`: the memory itself, or
// a file's bytes in buffer_, read ahead a window at a time (valid until the next fetch).
bool RecordingReader::fetch(std::uint64_t offset, std::size_t n, std::span<const unsigned char>& out) {
  if (fd_ < 0) {
    out = memory_.subspan(static_cast<std::size_t>(offset), n);
    return true;
  }
  if (offset < window_at_ || offset + n > window_at_ + buffer_.size()) {
    const std::size_t want = static_cast<std::size_t>(std::min<std::uint64_t>(std::max(n, read_ahead_), size_ - offset));
    buffer_.resize(want);
    window_at_ = offset;
    std::size_t got = 0;
    while (got < want) {
      const ssize_t k = ::pread(fd_, buffer_.data() + got, want - got, static_cast<off_t>(offset + got));
      if (k < 0 && errno == EINTR) continue;
      if (k < 0) {
        error_ = rt::errno_message("cannot read recording " + name_ + " at byte " + std::to_string(offset + got), errno);
        buffer_.clear();
        return false;
      }
      if (k == 0) {
        error_ = at(offset + got) + "the file ends here, not at byte " + std::to_string(size_) +
                 " as when it was opened: it was cut while being read";
        buffer_.clear();
        return false;
      }
      got += static_cast<std::size_t>(k);
    }
  }
  out = std::span<const unsigned char>(buffer_.data() + (offset - window_at_), n);
  return true;
}

void RecordingReader::read_head() {
  done_ = true;  // until the head is good
  if (size_ < kRecordingHeaderBytes) {
    error_ = name_ + ": " + std::to_string(size_) + " bytes: too short for a recording header (" +
             std::to_string(kRecordingHeaderBytes) + " bytes)";
    return;
  }
  std::span<const unsigned char> head;
  if (!fetch(0, kRecordingHeaderBytes, head)) return;
  if (std::memcmp(head.data(), kRecordingMagic, 8) != 0) {
    error_ = name_ + ": not a recording (expected the magic \"ARCHREC\" at byte 0)";
    return;
  }
  const std::uint32_t version = get32(head.data() + 8);
  const std::uint32_t mark = get32(head.data() + 12);
  const std::uint32_t frame_bytes = get32(head.data() + 16);
  const std::uint32_t robots = get32(head.data() + 20);
  if (mark != kByteOrderMark) {
    error_ = name_ + ": byte 12: recorded on a machine of the other byte order (or corrupt): expected 0x01020304";
    return;
  }
  if (version != kRecordingVersion && version != kFrameRecordingVersion && version != kCycleRecordingVersion2 &&
      version != kCycleRecordingVersion) {
    error_ = name_ + ": byte 8: recording version " + std::to_string(version) + ": expected " +
             std::to_string(kRecordingVersion) + " or " + std::to_string(kFrameRecordingVersion) +
             " (world frames), " + std::to_string(kCycleRecordingVersion2) + " or " +
             std::to_string(kCycleRecordingVersion) + " (control cycles)";
    return;
  }
  if (frame_bytes != sizeof(shm::WorldFrame)) {
    error_ = name_ + ": byte 16: frames of " + std::to_string(frame_bytes) + " bytes: this build's WorldFrame has " +
             std::to_string(sizeof(shm::WorldFrame));
    return;
  }
  version_ = version;
  std::uint64_t offset = kRecordingHeaderBytes;
  if (of_cycles()) {
    std::memcpy(&origin_.behaviours_hash, head.data() + 24, 8);
    if (robots > capacity::kRobotClients) {
      error_ = at(20) + std::to_string(robots) + " robots: a control cycle has at most " +
               std::to_string(capacity::kRobotClients);
      return;
    }
    const std::size_t names_end = kRecordingHeaderBytes + robots * kRobotNameBytes;
    if (size_ < names_end + 4) {
      error_ = at(kRecordingHeaderBytes) + "truncated: the names of the " + std::to_string(robots) +
               " robots end at byte " + std::to_string(names_end + 4) + ", the file at " + std::to_string(size_);
      return;
    }
    std::span<const unsigned char> names;
    if (!fetch(kRecordingHeaderBytes, names_end + 4 - kRecordingHeaderBytes, names)) return;
    if (crc32(names.first(names.size() - 4)) != get32(names.data() + names.size() - 4)) {
      error_ = at(kRecordingHeaderBytes) + "the robots' names are corrupt (CRC mismatch)";
      return;
    }
    for (std::uint32_t i = 0; i < robots; ++i) {
      const auto* p = reinterpret_cast<const char*>(names.data() + i * kRobotNameBytes);
      std::string robot(p, strnlen(p, kRobotNameBytes));
      if (robot.size() == kRobotNameBytes || robot.empty()) {
        error_ = at(kRecordingHeaderBytes + i * kRobotNameBytes) + "robot " + std::to_string(i) + "'s name is " +
                 (robot.empty() ? "empty" : "not terminated");
        robots_.clear();
        return;
      }
      robots_.push_back(std::move(robot));
    }
    offset = names_end + 4;
    if (version_ >= kCycleRecordingVersion && !read_origin(offset)) {
      robots_.clear();
      return;
    }
  } else if (version_ == kFrameRecordingVersion && !read_origin(offset)) {
    return;
  }
  records_at_ = static_cast<std::size_t>(offset);
  offset_ = offset;
  done_ = false;
  head_ok_ = true;
}

void RecordingReader::rewind() {
  if (!head_ok_) return;  // the head is wrong: error() says so, and there is nothing to read
  offset_ = records_at_;
  records_ = 0;
  frames_ = 0;
  done_ = false;
  error_.clear();
  have_frame_ = false;
  header_ = rt::CycleHeader{};
  attached_ = false;
  robot_bytes_ = {};
}

// Versions 3 and 4: the origin at `offset`, which it moves past it; false (error_ set) when it is
// cut or wrong.
bool RecordingReader::read_origin(std::uint64_t& offset) {
  if (size_ - offset < 8) {
    error_ = at(offset) + "truncated: the recording's origin has " + std::to_string(size_ - offset) +
             " of its 8 header bytes";
    return false;
  }
  std::span<const unsigned char> head;
  if (!fetch(offset, 8, head)) return false;
  const std::uint32_t size = get32(head.data());
  const std::uint32_t crc = get32(head.data() + 4);
  if (size > kMaxOriginBytes) {
    error_ = at(offset) + "the recording's origin says it has " + std::to_string(size) + " bytes: at most " +
             std::to_string(kMaxOriginBytes);
    return false;
  }
  if (size_ - offset - 8 < size) {
    error_ = at(offset) + "truncated: the recording's origin of " + std::to_string(size) + " bytes ends at byte " +
             std::to_string(offset + 8 + size) + ", the file at " + std::to_string(size_);
    return false;
  }
  std::span<const unsigned char> text;
  if (!fetch(offset + 8, size, text)) return false;
  if (crc32(text) != crc) {
    error_ = at(offset) + "the recording's origin is corrupt (CRC mismatch)";
    return false;
  }
  const std::string why =
      parse_origin(std::string_view(reinterpret_cast<const char*>(text.data()), text.size()), origin_);
  if (!why.empty()) {
    error_ = at(offset + 8) + "the recording's origin: " + why;
    return false;
  }
  offset += 8 + size;
  return true;
}

bool RecordingReader::next() {
  if (done_) return false;
  if (!(of_cycles() ? next_cycle() : next_frame())) {
    done_ = true;
    return false;
  }
  ++records_;
  return true;
}

// Versions 1 and 4.
bool RecordingReader::next_frame() {
  const std::uint64_t rest = size_ - offset_;
  if (rest == 0) return false;
  if (rest < kRecordBytes) {
    error_ = at(offset_) + "truncated: the last frame has " + std::to_string(rest) + " of its " +
             std::to_string(kRecordBytes) + " bytes; the " + std::to_string(records_) +
             " complete frames before it are kept";
    return false;
  }
  std::span<const unsigned char> record;
  if (!fetch(offset_, kRecordBytes, record)) return false;
  if (crc32(record.subspan(4)) != get32(record.data())) {
    error_ = at(offset_) + "frame " + std::to_string(records_) + " is corrupt (CRC mismatch); the " +
             std::to_string(records_) + " frames before it are kept";
    return false;
  }
  std::memcpy(&frame_, record.data() + 4, sizeof frame_);
  have_frame_ = true;
  ++frames_;
  offset_ += kRecordBytes;
  return true;
}

// Versions 2 and 3.
bool RecordingReader::next_cycle() {
  if (offset_ >= size_) return false;
  const std::size_t robots = robots_.size();
  const std::size_t most = sizeof(rt::CycleHeader) + sizeof(shm::WorldFrame) + robots * kRobotMax;
  const auto kept = [&] { return "; the " + std::to_string(records_) + " cycles before it are kept"; };
  const std::string which = "cycle record " + std::to_string(records_);
  if (size_ - offset_ < 8) {
    error_ = at(offset_) + "truncated: " + which + " has " + std::to_string(size_ - offset_) +
             " of its 8 header bytes" + kept();
    return false;
  }
  std::span<const unsigned char> head;
  if (!fetch(offset_, 8, head)) return false;
  const std::uint32_t size = get32(head.data());
  const std::uint32_t crc = get32(head.data() + 4);
  if (size < sizeof(rt::CycleHeader) || size > most) {
    error_ = at(offset_) + which + " says it has " + std::to_string(size) + " bytes: a cycle of " +
             std::to_string(robots) + " robots has " + std::to_string(sizeof(rt::CycleHeader)) + " to " +
             std::to_string(most) + kept();
    return false;
  }
  if (size_ - offset_ - 8 < size) {
    error_ = at(offset_) + "truncated: " + which + " has " + std::to_string(size_ - offset_ - 8) + " of its " +
             std::to_string(size) + " bytes" + kept();
    return false;
  }
  std::span<const unsigned char> payload;
  if (!fetch(offset_ + 8, size, payload)) return false;
  if (crc32(payload) != crc) {
    error_ = at(offset_) + which + " is corrupt (CRC mismatch)" + kept();
    return false;
  }
  rt::CycleHeader h;
  std::memcpy(&h, payload.data(), sizeof h);
  std::string wrong;
  if (h.robot_count != robots) {
    wrong = "has " + std::to_string(h.robot_count) + " robots, the recording " + std::to_string(robots);
  } else if (h.have_frame > 1 || h.frame_attached > 1 || h.stale > 1 || (h.frame_attached != 0 && h.have_frame == 0)) {
    wrong = "has impossible flags (frame " + std::to_string(h.have_frame) + ", attached " +
            std::to_string(h.frame_attached) + ", stale " + std::to_string(h.stale) + ")";
  } else if (h.have_frame != 0 && h.frame_attached == 0 && !have_frame_) {
    wrong = "used a frame the recording does not hold (no earlier cycle carried one)";
  }
  const unsigned char* p = payload.data() + sizeof h;
  const unsigned char* const end = payload.data() + payload.size();
  const unsigned char* frame = nullptr;
  if (wrong.empty() && h.frame_attached != 0) {
    if (static_cast<std::size_t>(end - p) < sizeof(shm::WorldFrame)) {
      wrong = "is cut short in its frame";
    } else {
      frame = p;
      p += sizeof(shm::WorldFrame);
    }
  }
  const unsigned char* const robots_start = p;
  for (std::size_t i = 0; wrong.empty() && i < robots; ++i) {
    if (const std::string e = decode_robot(p, end, nullptr); !e.empty()) wrong = "robot '" + robots_[i] + "': " + e;
  }
  if (wrong.empty() && p != end) wrong = "has " + std::to_string(end - p) + " bytes after its last robot";
  if (!wrong.empty()) {
    error_ = at(offset_ + 8) + which + " (control cycle " + std::to_string(h.cycle) + ") " + wrong + kept();
    return false;
  }
  header_ = h;
  attached_ = frame != nullptr;
  if (attached_) {
    std::memcpy(&frame_, frame, sizeof frame_);
    have_frame_ = true;
    ++frames_;
  }
  robot_bytes_ = std::span<const unsigned char>(robots_start, end);
  offset_ += 8 + size;
  return true;
}

const shm::WorldFrame* RecordingReader::frame() const noexcept {
  if (of_cycles()) return header_.have_frame != 0 ? &frame_ : nullptr;
  return have_frame_ ? &frame_ : nullptr;
}

CycleInput RecordingReader::input() const noexcept {
  return {frame(), of_cycles() ? header_.wake_ns : frame_.capture_time_ns};
}

void RecordingReader::robots(std::vector<rt::RobotReport>& out) const {
  out.resize(robots_.size());
  const unsigned char* p = robot_bytes_.data();
  const unsigned char* const end = p + robot_bytes_.size();
  for (auto& robot : out) {
    robot = rt::RobotReport{};
    (void)decode_robot(p, end, &robot);  // checked when read
  }
}

namespace {

// Every intact record a reader reads, held in memory.
Recording collect(RecordingReader& reader) {
  Recording r;
  r.version = reader.version();
  // Copied into the empty vector: a copy assignment here made GCC 12 for arm64 see a null string in
  // the elements it would destroy first (-Wnull-dereference, a false positive at -O3).
  r.robots.assign(reader.robots().begin(), reader.robots().end());
  r.origin = reader.origin();
  r.records_at = reader.records_at();
  while (reader.next()) {
    if (!r.of_cycles()) {
      r.frames.push_back(*reader.frame());
      continue;
    }
    Recording::Cycle c;
    c.header = reader.header();
    if (reader.frame_attached()) r.frames.push_back(*reader.frame());
    if (c.header.have_frame != 0) c.frame = static_cast<std::int64_t>(r.frames.size()) - 1;
    c.robots_at = r.robot_bytes.size();
    const auto robots = reader.robot_bytes();
    r.robot_bytes.insert(r.robot_bytes.end(), robots.begin(), robots.end());
    r.cycles.push_back(c);
  }
  r.error = reader.error();
  return r;
}

}  // namespace

void Recording::robots_of(const Cycle& c, std::vector<rt::RobotReport>& out) const {
  out.resize(robots.size());
  const unsigned char* p = robot_bytes.data() + c.robots_at;
  const unsigned char* const end = robot_bytes.data() + robot_bytes.size();
  for (auto& robot : out) {
    robot = rt::RobotReport{};
    (void)decode_robot(p, end, &robot);  // checked when parsed
  }
}

Recording parse_recording(std::span<const unsigned char> bytes, const std::string& name) {
  RecordingReader reader(bytes, name);
  return collect(reader);
}

Recording read_recording(const std::string& path) {
  RecordingReader reader(path);
  return collect(reader);
}

RecordingSummary summarize_recording(const std::string& path) {
  RecordingReader reader(path);
  return summarize_recording(reader);
}

RecordingSummary summarize_recording(RecordingReader& reader) {
  RecordingSummary s;
  s.version = reader.version();
  s.origin = reader.origin();
  while (reader.next()) {
    const CycleInput in = reader.input();
    const std::int64_t t = in.now_ns;
    std::uint64_t number = reader.header().cycle;
    if (!reader.of_cycles() && in.frame != nullptr) number = in.frame->frame_number;
    if (reader.records() == 1) {
      s.first_ns = t;
      s.first_number = number;
    }
    s.last_ns = t;
    s.last_number = number;
  }
  s.robots = reader.robots();
  s.cycles = reader.of_cycles() ? reader.records() : 0;
  s.frames = reader.frames();
  s.bytes = reader.size();
  s.error = reader.error();
  return s;
}

template <typename T>
void CommandHash::bytes(const T& v) noexcept {
  char b[sizeof v];
  std::memcpy(b, &v, sizeof v);
  h_ = config::fnv1a64(std::string_view(b, sizeof b), h_);
}

// Field by field: the struct's padding is not part of the command.
void CommandHash::add(const shm::Command& c) noexcept {
  bytes(c.sequence);
  bytes(c.created_ns);
  bytes(c.robot);
  bytes(c.kind);
  bytes(c.kick);
  bytes(c.dribble);
  bytes(c.vx);
  bytes(c.vy);
  bytes(c.omega);
  bytes(c.kick_speed);
  bytes(c.duration_us);
  bytes(c.motor);
}

namespace {

std::string intent_text(const behaviours::Intent& in) {
  char buf[160];
  std::string t;
  if (in.motion == behaviours::Intent::Motion::go_to) {
    std::snprintf(buf, sizeof buf, "goto (%.0f, %.0f) within %.0f mm", static_cast<double>(in.x),
                  static_cast<double>(in.y), static_cast<double>(in.tolerance));
    t = buf;
  } else {
    t = "hold";
  }
  if (in.has_face != 0) {
    const std::string direction(behaviours::to_string(in.face_direction));
    std::snprintf(buf, sizeof buf, ", turn %s (%.0f, %.0f)", direction.c_str(), static_cast<double>(in.face_x),
                  static_cast<double>(in.face_y));
    t += buf;
  }
  if (in.kick != behaviours::KickType::none) t += ", kick " + std::string(behaviours::to_string(in.kick));
  if (in.unresolved != 0) t += " (a position could not be resolved)";
  return t;
}

DecisionView view(const behaviours::Table& table, const behaviours::Decision& d, std::uint8_t stopped,
                  const shm::Command& command) {
  DecisionView v;
  if (stopped == 0) {
    for (std::size_t k = 0; k < d.path_length && k < d.path.size(); ++k) {
      std::string step(table.behaviour_name(d.path[k]));
      if (d.state[k] != behaviours::kNoIndex) step += "/" + std::string(table.state_name(d.state[k]));
      v.path.push_back(std::move(step));
    }
    v.intent = intent_text(d.intent);
    for (std::size_t k = 0; k < d.candidate_count && k < d.candidates.size(); ++k) {
      const behaviours::Candidate& c = d.candidates[k];
      v.candidates.push_back(
          {std::string(table.behaviour_name(c.behaviour)), c.depth, c.applicability, c.activation});
    }
  } else {
    v.intent = "safe stop (no current frame: the engine did not run)";
  }
  v.command = command;
  return v;
}

DecisionView view(const behaviours::Table& table, const rt::RobotClient& r) {
  return view(table, r.decision, r.stopped, r.command);
}

// The same command, field by field (not the sequence number or the cycle time: both sides share them).
bool same_command(const shm::Command& x, const shm::Command& y) {
  const auto bits = [](float f) {
    std::uint32_t u = 0;
    std::memcpy(&u, &f, sizeof u);
    return u;
  };
  return x.kind == y.kind && x.kick == y.kick && x.dribble == y.dribble && bits(x.vx) == bits(y.vx) &&
         bits(x.vy) == bits(y.vy) && bits(x.omega) == bits(y.omega) && bits(x.kick_speed) == bits(y.kick_speed) &&
         x.duration_us == y.duration_us && x.motor == y.motor;
}

// Where a replayed robot differs from the recorded one; "" when it does not.
std::string mismatch(const rt::RobotReport& recorded, const rt::RobotReport& replayed) {
  if (recorded.stopped != replayed.stopped) return "safe stop";
  const bool command = std::memcmp(&recorded.command, &replayed.command, sizeof recorded.command) != 0;
  std::vector<unsigned char> a;
  std::vector<unsigned char> b;
  encode_robot(recorded, a);
  encode_robot(replayed, b);
  // (the command is in both encodings: compare what follows it)
  const bool decision = !std::equal(a.begin() + sizeof(shm::Command), a.end(), b.begin() + sizeof(shm::Command), b.end());
  return decision && command ? "decision and command" : decision ? "decision" : command ? "command" : "";
}

// What a replay steps through: each cycle's input and, for recorded control cycles, what the
// daemon recorded of it. Held in memory (a Recording, or frames), or read as it goes.
class MemoryCycles {
 public:
  MemoryCycles(std::vector<CycleInput> inputs, const Recording* recorded)
      : inputs_(std::move(inputs)), recorded_(recorded) {}
  bool next() noexcept { return ++n_ <= inputs_.size(); }
  [[nodiscard]] CycleInput input() const noexcept { return inputs_[n_ - 1]; }
  // Null unless the recording is of control cycles.
  [[nodiscard]] const std::vector<std::string>* recorded_robots() const noexcept {
    return recorded_ != nullptr ? &recorded_->robots : nullptr;
  }
  [[nodiscard]] const rt::CycleHeader* header() const noexcept {
    return recorded_ != nullptr ? &recorded_->cycles[n_ - 1].header : nullptr;
  }
  void robots(std::vector<rt::RobotReport>& out) const { recorded_->robots_of(recorded_->cycles[n_ - 1], out); }

 private:
  std::vector<CycleInput> inputs_;
  const Recording* recorded_;
  std::size_t n_ = 0;
};

class StreamedCycles {
 public:
  explicit StreamedCycles(RecordingReader& reader) : reader_(reader) {}
  bool next() { return reader_.next(); }
  [[nodiscard]] CycleInput input() const noexcept { return reader_.input(); }
  [[nodiscard]] const std::vector<std::string>* recorded_robots() const noexcept {
    return reader_.of_cycles() ? &reader_.robots() : nullptr;
  }
  [[nodiscard]] const rt::CycleHeader* header() const noexcept {
    return reader_.of_cycles() ? &reader_.header() : nullptr;
  }
  void robots(std::vector<rt::RobotReport>& out) const { reader_.robots(out); }

 private:
  RecordingReader& reader_;
};

template <typename Cycles>
ReplayResult run_replay(const config::SystemConfig& cfg, const behaviours::Table& table, Cycles& cycles,
                        const ReplayObserver& observe) {
  if (const std::vector<std::string>* recorded = cycles.recorded_robots(); recorded != nullptr) {
    std::vector<std::string> names;
    for (const auto& rc : cfg.robots) names.push_back(rc.name);
    if (names != *recorded) {
      const auto list = [](const std::vector<std::string>& v) {
        std::string t;
        for (const auto& n : v) t += (t.empty() ? "" : ", ") + n;
        return t.empty() ? std::string("none") : t;
      };
      throw std::runtime_error("the recording's robots (" + list(*recorded) + ") are not the configuration's (" +
                               list(names) + "): replay it with the configuration it was recorded with");
    }
  }
  std::vector<std::unique_ptr<rt::CommandGenerator>> generators;
  const auto made = make_controller(cfg, table, generators);
  rt::Controller& controller = *made;
  ReplayResult r;
  r.moving.assign(controller.robot_count(), 0);
  r.kicks.assign(controller.robot_count(), 0);
  CommandHash commands;
  std::vector<rt::RobotReport> robots;
  std::uint64_t last_cycle = 0;
  for (std::uint64_t n = 0; cycles.next(); ++n) {
    const rt::CycleHeader* rc = cycles.header();
    if (rc != nullptr && rc->cycle != last_cycle + 1) {
      r.missing_after = last_cycle;
      r.missing_cycles = rc->cycle > last_cycle ? rc->cycle - last_cycle - 1 : 0;
      if (r.missing_cycles == 0) r.missing_cycles = 1;  // a number that goes back: something is lost
      break;
    }
    if (rc != nullptr) last_cycle = rc->cycle;
    const CycleInput in = cycles.input();
    const auto outcome = controller.cycle(in.frame, in.now_ns);
    if (outcome.stale) ++r.stale_cycles;
    ++r.frames;
    for (std::size_t i = 0; i < controller.robot_count(); ++i) {
      const shm::Command& c = controller.robot(i).command;
      commands.add(c);
      if (c.kind == shm::CommandKind::velocity && (c.vx != 0 || c.vy != 0 || c.omega != 0)) ++r.moving[i];
      if (c.kick != shm::KickCommand::none || c.duration_us > 0) ++r.kicks[i];
    }
    if (observe) observe(in, controller);
    if (rc == nullptr) continue;
    cycles.robots(robots);
    for (std::size_t i = 0; i < controller.robot_count() && !r.mismatch; ++i) {
      const rt::RobotClient& client = controller.robot(i);
      rt::RobotReport replayed;
      replayed.decision = client.decision;
      replayed.command = client.command;
      replayed.stopped = client.stopped;
      const std::string what = mismatch(robots[i], replayed);
      if (what.empty()) continue;
      r.mismatch = true;
      ReplayMismatch& m = r.first_mismatch;
      m.index = n;
      m.cycle = rc->cycle;
      m.now_ns = in.now_ns;
      m.robot = cfg.robots[i].name;
      m.what = what;
      m.recorded = view(table, robots[i].decision, robots[i].stopped, robots[i].command);
      m.replayed = view(table, client);
    }
    if (r.mismatch) break;
    ++r.verified;
  }
  r.hash = commands.value();
  r.future_frames = controller.future_frames();
  r.implausible_objects = controller.implausible_objects();
  return r;
}

template <typename Cycles>
ReplayDifference run_first_difference(const config::SystemConfig& cfg, const behaviours::Table& a,
                                      const behaviours::Table& b, Cycles& cycles) {
  std::vector<std::unique_ptr<rt::CommandGenerator>> ga;
  std::vector<std::unique_ptr<rt::CommandGenerator>> gb;
  const auto made_a = make_controller(cfg, a, ga);
  const auto made_b = make_controller(cfg, b, gb);
  rt::Controller& ca = *made_a;
  rt::Controller& cb = *made_b;
  ReplayDifference r;
  while (cycles.next()) {
    const CycleInput in = cycles.input();
    (void)ca.cycle(in.frame, in.now_ns);
    (void)cb.cycle(in.frame, in.now_ns);
    for (std::size_t i = 0; i < ca.robot_count(); ++i) {
      DecisionView va = view(a, ca.robot(i));
      DecisionView vb = view(b, cb.robot(i));
      if (va.path == vb.path && same_command(va.command, vb.command)) continue;
      r.differs = true;
      r.cycle = r.frames;
      r.capture_time_ns = in.now_ns;
      if (const rt::CycleHeader* h = cycles.header(); h != nullptr) r.recorded_cycle = h->cycle;
      r.robot = cfg.robots[i].name;
      r.a = std::move(va);
      r.b = std::move(vb);
      ++r.frames;
      return r;
    }
    ++r.frames;
  }
  return r;
}

}  // namespace

std::vector<CycleInput> cycle_inputs(const std::vector<shm::WorldFrame>& frames) {
  std::vector<CycleInput> v;
  v.reserve(frames.size());
  for (const auto& f : frames) v.push_back({&f, f.capture_time_ns});
  return v;
}

std::vector<CycleInput> cycle_inputs(const Recording& r) {
  if (!r.of_cycles()) return cycle_inputs(r.frames);
  std::vector<CycleInput> v;
  v.reserve(r.cycles.size());
  for (const auto& c : r.cycles) {
    v.push_back({c.frame >= 0 ? &r.frames[static_cast<std::size_t>(c.frame)] : nullptr, c.header.wake_ns});
  }
  return v;
}

ReplayResult replay(const config::SystemConfig& cfg, const behaviours::Table& table, const Recording& recording,
                    const ReplayObserver& observe) {
  MemoryCycles cycles(cycle_inputs(recording), recording.of_cycles() ? &recording : nullptr);
  return run_replay(cfg, table, cycles, observe);
}

ReplayResult replay(const config::SystemConfig& cfg, const behaviours::Table& table,
                    const std::vector<shm::WorldFrame>& frames) {
  MemoryCycles cycles(cycle_inputs(frames), nullptr);
  return run_replay(cfg, table, cycles, {});
}

ReplayResult replay(const config::SystemConfig& cfg, const behaviours::Table& table, RecordingReader& reader,
                    const ReplayObserver& observe) {
  StreamedCycles cycles(reader);
  return run_replay(cfg, table, cycles, observe);
}

ReplayDifference first_difference(const config::SystemConfig& cfg, const behaviours::Table& a,
                                  const behaviours::Table& b, const std::vector<CycleInput>& inputs) {
  MemoryCycles cycles(inputs, nullptr);
  return run_first_difference(cfg, a, b, cycles);
}

ReplayDifference first_difference(const config::SystemConfig& cfg, const behaviours::Table& a,
                                  const behaviours::Table& b, RecordingReader& reader) {
  StreamedCycles cycles(reader);
  return run_first_difference(cfg, a, b, cycles);
}

}  // namespace archangel::drivers
