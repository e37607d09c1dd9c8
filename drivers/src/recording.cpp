#include "archangel/drivers/recording.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include <archangel/rt/controller.hpp>
#include <archangel/rt/posix.hpp>

#include "assembly.hpp"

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

}  // namespace

std::uint32_t crc32(std::span<const unsigned char> bytes) noexcept {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (unsigned char b : bytes) {
    crc ^= b;
    for (int i = 0; i < 8; ++i) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

RecordingWriter::RecordingWriter(const std::string& path) : path_(path) {
  f_ = std::fopen(path.c_str(), "wb");
  if (f_ == nullptr) throw std::runtime_error(rt::errno_message("cannot write recording " + path, errno));
  unsigned char h[kRecordingHeaderBytes] = {};
  std::memcpy(h, kRecordingMagic, 8);
  put32(h + 8, kRecordingVersion);
  put32(h + 12, kByteOrderMark);
  put32(h + 16, static_cast<std::uint32_t>(sizeof(shm::WorldFrame)));
  if (std::fwrite(h, 1, sizeof h, f_) != sizeof h) {
    const int err = errno;
    std::fclose(f_);
    f_ = nullptr;
    throw std::runtime_error(rt::errno_message("cannot write recording " + path, err));
  }
}

RecordingWriter::~RecordingWriter() { (void)close(); }

bool RecordingWriter::write(const shm::WorldFrame& frame) {
  if (f_ == nullptr) return false;
  unsigned char crc[4];
  put32(crc, crc32(std::span<const unsigned char>(reinterpret_cast<const unsigned char*>(&frame), sizeof frame)));
  if (std::fwrite(crc, 1, 4, f_) != 4 || std::fwrite(&frame, 1, sizeof frame, f_) != sizeof frame) {
    error_ = rt::errno_message("cannot write recording " + path_, errno);
    return false;
  }
  ++frames_;
  return true;
}

bool RecordingWriter::close() {
  if (f_ == nullptr) return error_.empty();
  const bool ok = std::fflush(f_) == 0 && std::ferror(f_) == 0;
  if (!ok && error_.empty()) error_ = rt::errno_message("cannot write recording " + path_, errno);
  std::fclose(f_);
  f_ = nullptr;
  return ok && error_.empty();
}

Recording parse_recording(std::span<const unsigned char> bytes, const std::string& name) {
  Recording r;
  if (bytes.size() < kRecordingHeaderBytes) {
    r.error = name + ": " + std::to_string(bytes.size()) + " bytes: too short for a recording header (" +
              std::to_string(kRecordingHeaderBytes) + " bytes)";
    return r;
  }
  if (std::memcmp(bytes.data(), kRecordingMagic, 8) != 0) {
    r.error = name + ": not a recording (expected the magic \"ARCHREC\" at byte 0)";
    return r;
  }
  const std::uint32_t version = get32(bytes.data() + 8);
  const std::uint32_t mark = get32(bytes.data() + 12);
  const std::uint32_t frame_bytes = get32(bytes.data() + 16);
  if (mark != kByteOrderMark) {
    r.error = name + ": byte 12: recorded on a machine of the other byte order (or corrupt): expected 0x01020304";
    return r;
  }
  if (version != kRecordingVersion) {
    r.error = name + ": byte 8: recording version " + std::to_string(version) + ": expected " +
              std::to_string(kRecordingVersion);
    return r;
  }
  if (frame_bytes != sizeof(shm::WorldFrame)) {
    r.error = name + ": byte 16: frames of " + std::to_string(frame_bytes) + " bytes: this build's WorldFrame has " +
              std::to_string(sizeof(shm::WorldFrame));
    return r;
  }
  const std::size_t body = bytes.size() - kRecordingHeaderBytes;
  const std::size_t complete = body / kRecordBytes;
  r.frames.reserve(complete);
  for (std::size_t k = 0; k < complete; ++k) {
    const std::size_t at = kRecordingHeaderBytes + k * kRecordBytes;
    const unsigned char* p = bytes.data() + at;
    const std::span<const unsigned char> payload(p + 4, sizeof(shm::WorldFrame));
    if (crc32(payload) != get32(p)) {
      r.error = name + ": byte " + std::to_string(at) + ": frame " + std::to_string(k) +
                " is corrupt (CRC mismatch); the " + std::to_string(k) + " frames before it are kept";
      return r;
    }
    shm::WorldFrame f;
    std::memcpy(&f, payload.data(), sizeof f);
    r.frames.push_back(f);
  }
  if (const std::size_t rest = body % kRecordBytes; rest != 0) {
    r.error = name + ": byte " + std::to_string(kRecordingHeaderBytes + complete * kRecordBytes) +
              ": truncated: the last frame has " + std::to_string(rest) + " of its " + std::to_string(kRecordBytes) +
              " bytes; the " + std::to_string(complete) + " complete frames before it are kept";
  }
  return r;
}

Recording read_recording(const std::string& path) {
  Recording r;
  struct stat st{};
  if (::stat(path.c_str(), &st) != 0) {
    r.error = rt::errno_message("cannot read recording " + path, errno);
    return r;
  }
  if (!S_ISREG(st.st_mode)) {
    r.error = path + ": not a regular file";
    return r;
  }
  if (static_cast<std::uint64_t>(st.st_size) > kMaxFileBytes) {
    r.error = path + ": " + std::to_string(st.st_size) + " bytes: larger than the 4 GiB a recording may have";
    return r;
  }
  std::ifstream in(path, std::ios::binary);
  std::vector<unsigned char> bytes(static_cast<std::size_t>(st.st_size));
  if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()))) {
    r.error = "cannot read recording " + path;
    return r;
  }
  return parse_recording(bytes, path);
}

namespace {

struct Fnv {
  std::uint64_t h = 1469598103934665603ULL;
  template <typename T>
  void add(const T& v) noexcept {
    unsigned char b[sizeof v];
    std::memcpy(b, &v, sizeof v);
    for (unsigned char c : b) {
      h ^= c;
      h *= 1099511628211ULL;
    }
  }
};

}  // namespace

ReplayResult replay(const config::SystemConfig& cfg, const behaviours::Table& table,
                    const std::vector<shm::WorldFrame>& frames) {
  rt::Controller controller(table, static_cast<std::int64_t>(cfg.control.vision_timeout_us) * 1000,
                            detail::actuation_delay_ns(cfg));
  std::vector<std::unique_ptr<rt::CommandGenerator>> generators;
  add_robots(cfg, table, controller, generators);
  ReplayResult r;
  r.moving.assign(controller.robot_count(), 0);
  r.kicks.assign(controller.robot_count(), 0);
  Fnv fnv;
  for (const auto& f : frames) {
    const auto outcome = controller.cycle(&f, f.capture_time_ns);
    if (outcome.stale) ++r.stale_cycles;
    for (std::size_t i = 0; i < controller.robot_count(); ++i) {
      // Field by field: the struct's padding is not part of the command.
      const shm::Command& c = controller.robot(i).command;
      fnv.add(c.sequence);
      fnv.add(c.created_ns);
      fnv.add(c.robot);
      fnv.add(c.kind);
      fnv.add(c.kick);
      fnv.add(c.dribble);
      fnv.add(c.vx);
      fnv.add(c.vy);
      fnv.add(c.omega);
      fnv.add(c.kick_speed);
      fnv.add(c.duration_us);
      fnv.add(c.motor);
      if (c.kind == shm::CommandKind::velocity && (c.vx != 0 || c.vy != 0 || c.omega != 0)) ++r.moving[i];
      if (c.kick != shm::KickCommand::none || c.duration_us > 0) ++r.kicks[i];
    }
    ++r.frames;
  }
  r.hash = fnv.h;
  r.future_frames = controller.future_frames();
  r.implausible_objects = controller.implausible_objects();
  return r;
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

DecisionView view(const behaviours::Table& table, const rt::RobotClient& r) {
  DecisionView v;
  const behaviours::Decision& d = r.decision;
  if (r.stopped == 0) {
    for (std::size_t k = 0; k < d.path_length; ++k) {
      std::string step(table.behaviour_name(d.path[k]));
      if (d.state[k] != behaviours::kNoIndex) step += "/" + std::string(table.state_name(d.state[k]));
      v.path.push_back(std::move(step));
    }
    v.intent = intent_text(d.intent);
    for (std::size_t k = 0; k < d.candidate_count; ++k) {
      const behaviours::Candidate& c = d.candidates[k];
      v.candidates.push_back(
          {std::string(table.behaviour_name(c.behaviour)), c.depth, c.applicability, c.activation});
    }
  } else {
    v.intent = "safe stop (no current frame: the engine did not run)";
  }
  v.command = r.command;
  return v;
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

}  // namespace

ReplayDifference first_difference(const config::SystemConfig& cfg, const behaviours::Table& a,
                                  const behaviours::Table& b, const std::vector<shm::WorldFrame>& frames) {
  const std::int64_t timeout = static_cast<std::int64_t>(cfg.control.vision_timeout_us) * 1000;
  rt::Controller ca(a, timeout, detail::actuation_delay_ns(cfg));
  rt::Controller cb(b, timeout, detail::actuation_delay_ns(cfg));
  std::vector<std::unique_ptr<rt::CommandGenerator>> ga;
  std::vector<std::unique_ptr<rt::CommandGenerator>> gb;
  add_robots(cfg, a, ca, ga);
  add_robots(cfg, b, cb, gb);
  ReplayDifference r;
  for (const auto& f : frames) {
    (void)ca.cycle(&f, f.capture_time_ns);
    (void)cb.cycle(&f, f.capture_time_ns);
    for (std::size_t i = 0; i < ca.robot_count(); ++i) {
      DecisionView va = view(a, ca.robot(i));
      DecisionView vb = view(b, cb.robot(i));
      if (va.path == vb.path && same_command(va.command, vb.command)) continue;
      r.differs = true;
      r.cycle = r.frames;
      r.capture_time_ns = f.capture_time_ns;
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

}  // namespace archangel::drivers
