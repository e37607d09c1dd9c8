#pragma once
// The vision driver (DESIGN.md data flow, the non-RT side): SSL-Vision or grSim datagrams from a
// UDP socket -> decoder (frame transform, capture times) -> perceptual filter (cameras merged,
// lost objects, velocities) -> a WorldFrame after every camera packet. Garbage, truncated and
// oversized datagrams are counted and dropped; a quiet socket is not an error (frames simply stop,
// and the controller stops the robots when the newest one is too old).
//
// One vision system: two on one group and port (two fields of one lab, each with its ssl-vision)
// would mix their balls and robots in one world. Datagrams come from the configured sender only,
// or, with none configured, from the first that sends a wrapper packet (garbage does not choose
// it); the others' are dropped and counted, and the latest other sender is kept to be named. The
// choice is by address, not port: a restarted ssl-vision sends from another port.
//
// Threading: one thread (a vision process or a thread of `archangel run`), not real-time.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <archangel/config/system.hpp>
#include <archangel/drivers/perception.hpp>
#include <archangel/drivers/ssl_vision.hpp>
#include <archangel/drivers/udp.hpp>
#include <archangel/shm/messages.hpp>
#include <archangel/shm/middleware.hpp>

namespace archangel::drivers {

struct VisionReceiverConfig {
  UdpEndpoint endpoint{"224.5.23.2", 10006, "0.0.0.0"};
  VisionTransform transform;
  config::PerceptionConfig perception;
  std::size_t max_datagram = 65536;  // larger datagrams are dropped as oversized
  std::string sender;                // IPv4 of the vision system; empty: the first that sends
  std::int64_t camera_silent_ns = 1'000'000'000;  // <vision camera_silent_ms>
};

// The receiver a system configuration asks for: its <vision> endpoint and transform, <field>,
// <perception>.
[[nodiscard]] VisionReceiverConfig vision_receiver_config(const config::SystemConfig& cfg);

struct VisionStats {
  SslStats ssl;
  std::uint64_t oversized = 0;
  std::uint64_t frames = 0;           // world frames produced
  std::int64_t last_packet_ns = 0;    // CLOCK_MONOTONIC of the last datagram taken, 0: none yet
  std::uint32_t sender = 0;           // IPv4 (host order) datagrams are taken from; 0: none yet
  bool sender_configured = false;     // `sender` is the configured one (else the first heard)
  std::uint64_t foreign = 0;          // datagrams from other senders, dropped
  std::uint32_t other_sender = 0;     // the latest of those senders
  std::uint32_t cameras = 0;          // bit per camera id (< 32) that has sent a detection
  std::array<std::int64_t, 32> camera_last_ns{};  // CLOCK_MONOTONIC of each camera's latest
  // A camera that has sent detections and then none for this long is silent: it (its cable, its
  // driver) has stopped, and its part of the field is not seen. ssl-vision sends 30-75 a second.
  std::int64_t camera_silent_ns = 1'000'000'000;  // <vision camera_silent_ms>
  DoubledViews doubled;  // objects seen in two places at once
};

// The cameras of `s` silent at `now_ns` (a bit per camera id).
[[nodiscard]] std::uint32_t silent_cameras(const VisionStats& s, std::int64_t now_ns) noexcept;
// The warning for a mask of silent cameras (of those `seen`), each silent for `silent_ms`:
// "camera 2 has sent no detection for over 1 s while the others send ...", "cameras 0 1 2 3 silent
// for over 1 s: the vision system sends no detections ..." (all of `seen`), or empty.
[[nodiscard]] std::string describe_silent_cameras(std::uint32_t silent, std::uint32_t seen, std::uint32_t silent_ms);
// Of far_cameras(), of the cameras sending (`cameras`): "camera 2's calibration is 41 mm off the
// cameras' mean: calibrate it again (...)", "cameras 1 2' calibrations are up to 41 mm off ...",
// of the only two cameras "cameras 0 and 1 disagree by 82 mm where they overlap: calibrate one of
// them again (...)", or empty for no camera.
[[nodiscard]] std::string describe_far_cameras(std::uint32_t mask, float worst_mm, std::uint32_t cameras);
// A time of a configuration in milliseconds as a warning says it: "1 s", "0.5 s", "2.25 s".
[[nodiscard]] std::string seconds_text(std::uint32_t ms);
// The camera ids of a mask, "0 1 3", or "none".
[[nodiscard]] std::string camera_list(std::uint32_t mask);

// Nothing has ever come on the vision's address and port: what to check, "is grSim or ssl-vision
// sending there (...)? The firewall must let UDP PORT in" and, for a multicast group, its interface.
[[nodiscard]] std::string describe_nothing_heard(const config::VisionConfig& v);

// "10.0.0.5 (configured)", "10.0.0.5 (the first heard)", "none yet"; and, with datagrams from
// another sender, what was dropped and how to choose: for logs and `archangel status`.
[[nodiscard]] std::string describe_sender(std::uint32_t sender, bool configured);
[[nodiscard]] std::string describe_foreign(std::uint64_t foreign, std::uint32_t other_sender, std::uint32_t sender,
                                           bool configured);

// The other senders already warned about, so each is said once however their datagrams
// interleave (two other fields' visions alternate); past kKept of them no more are said.
class ForeignSenders {
 public:
  static constexpr std::size_t kKept = 16;
  // True the first time `address` is given.
  bool first_time(std::uint32_t address) noexcept {
    for (std::size_t i = 0; i < count_; ++i) {
      if (said_[i] == address) return false;
    }
    if (count_ == kKept) return false;
    said_[count_++] = address;
    return true;
  }

 private:
  std::array<std::uint32_t, kKept> said_{};
  std::size_t count_ = 0;
};

inline constexpr shm::Topic kVisionStatusTopic{"archangel", "vision", "status"};

// What `archangel vision` hears, published every kPeriodNs (and at stop, with running 0) on
// kVisionStatusTopic: a daemon on its frames (<vision source="shm">) shows it in its own status and
// says from it why no frame comes (from what came since the last fresh frame: the daemon takes the
// counts while its frames are fresh, which they stay for the vision timeout after the last one, so
// the period is below any usual timeout). Fixed size, no pointers; another process reads it, checked
// first (drivers/status.hpp: check_vision_status). A change of its layout raises kVersion.
struct VisionProcessStatus {
  static constexpr std::uint32_t kMagic = 0x56414141;  // "AAAV" in memory
  static constexpr std::uint32_t kVersion = 4;  // 3: cameras_far, camera_far_mm; 4: unfitted
  // A status older than this is of a vision process that is gone (killed: it said no last one).
  static constexpr std::int64_t kLiveNs = 1'000'000'000;
  static constexpr std::int64_t kPeriodNs = 100'000'000;
  std::uint32_t magic = kMagic;
  std::uint32_t version = kVersion;
  std::int32_t pid = 0;
  std::uint8_t running = 1;            // 0: the last one, the process is stopping
  std::uint8_t sender_configured = 0;  // `sender` is its <vision sender=> (else the first heard)
  std::uint16_t camera_silent_ms = 1000;  // its <vision camera_silent_ms>: what `cameras_silent` means
  std::int64_t time_ns = 0;            // CLOCK_MONOTONIC when made
  std::uint64_t packets = 0, malformed = 0, oversized = 0;  // datagrams taken; of them dropped
  std::uint64_t frames = 0, unpublished = 0;  // world frames published; not (no shared-memory chunk)
  std::uint64_t foreign = 0;           // datagrams of another sender, dropped
  std::uint64_t unfitted = 0;          // detections dropped awaiting a geometry to fit (SslStats)
  std::uint32_t sender = 0, other_sender = 0;  // IPv4 (host order); 0: none yet
  std::uint32_t cameras = 0, cameras_silent = 0;  // a bit per camera id: sent detections; of them silent
  std::uint32_t cameras_far = 0;  // of them, those whose calibration is far off the others' (far_cameras())
  float camera_far_mm = 0;        // the largest of their offsets from the cameras' mean
  std::array<char, 96> endpoint{};        // where it listens, VisionReceiver::describe() (cut to fit)
  std::array<char, 312> nothing_heard{};  // describe_nothing_heard() of its <vision> (cut to fit)
};
static_assert(sizeof(VisionProcessStatus) == 512, "the vision status's layout changed: raise its kVersion and this size");

// What a receiver (a daemon's vision thread, or a vision process, `pid`) has counted so far.
struct VisionCounts {
  std::int32_t pid = 0;
  std::uint64_t packets = 0, bad = 0, foreign = 0, unpublished = 0;  // bad: malformed or oversized
  std::uint64_t unfitted = 0;  // detections dropped awaiting a geometry (<vision scale="0">)
};
// What a receiver has heard, for the why of a standstill (every robot stopped for want of frames).
struct VisionHeard {
  std::string at;          // where it listens
  VisionCounts now, then;  // its counts now, and at the last fresh frame
  std::uint32_t cameras = 0, cameras_silent = 0;
  std::uint32_t camera_silent_ms = 1000;  // what makes a camera silent
  std::string foreign;        // describe_foreign() of its other senders
  std::string nothing_heard;  // describe_nothing_heard() of its <vision>
};
// The why from what came since `then` (the last fresh frame when `ever_fresh`, else the start):
// nothing, only another sender's datagrams, no SSL-Vision packet, frames that found no
// shared-memory chunk, detections but no geometry to fit them, no detection, every camera silent;
// empty when none of that explains it.
[[nodiscard]] std::string why_from_heard(const VisionHeard& h, bool ever_fresh);
// What a vision process's status says it heard, since `then` (of the same process: else since its start).
[[nodiscard]] VisionHeard heard_from(const VisionProcessStatus& v, const VisionCounts& then);
[[nodiscard]] VisionCounts counts_of(const VisionProcessStatus& v) noexcept;

// "the vision process (pid N) on UDP ...: F frames from P packets, M malformed, O oversized, U not
// published; sender ...; cameras ...", with ", stopped" after the pid when it said it was stopping.
[[nodiscard]] std::string describe_vision_process(const VisionProcessStatus& v);

class VisionReceiver;
// `out` as a vision process receiving with `r` (on its configuration's `v`) says it at `now_ns`,
// its world frames published and not: the process's pid, the counters, the cameras silent now; the
// texts (where it listens, what to check when nothing comes) the first time.
void fill_vision_status(VisionProcessStatus& out, const VisionReceiver& r, const config::VisionConfig& v,
                        std::int64_t now_ns, std::uint64_t published, std::uint64_t unpublished);

class VisionReceiver {
 public:
  explicit VisionReceiver(const VisionReceiverConfig& cfg);  // binds; throws when it cannot

  // Handles what arrives within `timeout_ms`: what is waiting then, at most kPerPoll datagrams (a
  // flood cannot hold the caller: the rest wait for the next poll). True when at least one
  // detection came: frame() has news.
  static constexpr int kPerPoll = 64;
  bool poll(int timeout_ms);
  // The world model now (CLOCK_MONOTONIC `now_ns`), with the scale its coordinates were made with.
  [[nodiscard]] shm::WorldFrame frame(std::int64_t now_ns) const noexcept {
    shm::WorldFrame f = filter_.frame(now_ns);
    f.scale = decoder_.scale();
    return f;
  }
  [[nodiscard]] const VisionStats& stats() const noexcept { return stats_; }
  // Each camera's offset from the others, as the perceptual filter has learnt it (<perception align_cameras>).
  [[nodiscard]] const CameraOffsets& camera_offsets() const noexcept { return filter_.camera_offsets(); }
  [[nodiscard]] const SslGeometry& geometry() const noexcept { return decoder_.geometry(); }
  [[nodiscard]] std::uint16_t port() const noexcept { return socket_.port(); }
  [[nodiscard]] std::string describe() const { return socket_.describe(); }

 private:
  UdpReceiver socket_;
  SslDecoder decoder_;
  PerceptualFilter filter_;
  std::vector<unsigned char> buffer_;
  VisionStats stats_;
  std::uint32_t configured_ = 0;
};

}  // namespace archangel::drivers
