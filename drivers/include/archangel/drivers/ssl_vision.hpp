#pragma once
// SSL-Vision (and grSim) vision packets: decoding a datagram (one SSL_WrapperPacket, protobuf) into
// a camera's raw detection in the behaviour frame, the field geometry, and the counters of what
// was dropped; and the encoder that builds such datagrams (test senders, scripted scenes).
//
// Frames: the vision frame has its origin at the field centre, x towards the right goal, mm; the
// behaviour frame (the thesis files) has its origin at a corner. The transform:
//   behaviour = mirror(vision) * scale + (length / 2, width / 2),   theta_b = theta_v (+ pi if mirrored)
// where `mirror` turns the field half round when we play towards -x (`flip`), and `scale` is given
// or fitted from the geometry packets (behaviour length / vision field_length).
//
// Times: ssl-vision stamps Unix time, grSim its own simulated time, so neither is used as a clock:
// a detection's capture time on CLOCK_MONOTONIC is its arrival time minus the sender's own
// capture-to-send delay (t_sent - t_capture).
//
// Threading: one decoder per receiving thread (not RT: protobuf parsing may allocate).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <archangel/drivers/perception.hpp>

namespace archangel::drivers {

struct VisionTransform {
  float length = 2740;  // the behaviour frame's field (config <field>)
  float width = 1520;
  float scale = 1;      // behaviour mm per vision mm; 0: fit from the geometry packets
  bool flip = false;    // we attack towards the vision frame's -x
};

struct SslGeometry {
  bool valid = false;
  std::int32_t field_length = 0;  // mm, vision frame
  std::int32_t field_width = 0;
  std::int32_t goal_width = 0;
  std::int32_t goal_depth = 0;
  std::int32_t boundary_width = 0;
  float ball_radius = 0;  // 0: not sent
  std::uint32_t updates = 0;  // geometry packets that changed it
};

struct SslStats {
  std::uint64_t packets = 0;
  std::uint64_t detections = 0;
  std::uint64_t geometry = 0;
  std::uint64_t malformed = 0;       // not a wrapper packet: dropped
  std::uint64_t oversized = 0;       // larger than a datagram we accept: dropped (counted by the receiver)
  std::uint64_t dropped_objects = 0; // robots with ids beyond the team capacity, balls beyond 8, objects
                                     // whose coordinates or orientation are not finite or absurd
                                     // (beyond shm::kMaxMagnitude in the behaviour frame)
  std::uint32_t cameras = 0;         // bit per camera id seen (ids < 32)
  std::uint64_t unfitted = 0;        // detections dropped while <vision scale="0"> had no geometry to fit them
};

class SslDecoder {
 public:
  explicit SslDecoder(const VisionTransform& t);
  ~SslDecoder();
  SslDecoder(const SslDecoder&) = delete;
  SslDecoder& operator=(const SslDecoder&) = delete;

  enum class Result : std::uint8_t { nothing, detection, malformed };
  // One datagram received at `arrival_ns`. `detection` when `out` holds a camera's detection
  // (geometry in the same packet is applied too); `nothing` for a geometry-only packet, and for a
  // detection while the scale is to be fitted and no geometry has come (counted as `unfitted`: its
  // coordinates would be taken at scale 1, wrong by the fit; grSim sends geometry every 120 frames).
  Result decode(const void* data, std::size_t size, std::int64_t arrival_ns, RawDetection& out);

  [[nodiscard]] const SslGeometry& geometry() const noexcept { return geometry_; }
  [[nodiscard]] const SslStats& stats() const noexcept { return stats_; }
  SslStats& stats() noexcept { return stats_; }
  // The scale in use (the configured one, or the fitted one once geometry has come).
  [[nodiscard]] float scale() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  VisionTransform t_;
  SslGeometry geometry_;
  SslStats stats_;
};

// What a vision field's geometry means for the behaviour frame, once when it first comes and again
// when it changes (`said`: the geometry's `updates` last said; nothing while it is not valid).
// Fitted (<vision scale="0">): the scale, and the width the fit gives when it is not the behaviour
// field's (the two fields are not the same shape). Configured: a warning when the vision field at
// that scale is more than 10 % off the behaviour field in length or width, with the scale that
// fits it; otherwise that it fits.
struct GeometryNews {
  std::string line;
  bool warning = false;
};
[[nodiscard]] std::optional<GeometryNews> geometry_news(const SslGeometry& g, const VisionTransform& t,
                                                        std::uint32_t& said);

// What an SSL sender sees, in the vision frame (for the encoder).
struct SslObject {
  std::uint32_t id = 0;
  float x = 0;  // mm, vision frame
  float y = 0;
  float orientation = 0;  // rad
  float confidence = 1;
};

struct SslScene {
  std::uint32_t camera_id = 0;
  std::uint32_t frame_number = 0;
  double t_capture = 0;  // s, the sender's clock
  double t_sent = 0;
  std::vector<SslObject> balls;
  std::vector<SslObject> blue;
  std::vector<SslObject> yellow;
  bool with_geometry = false;
  SslGeometry geometry;  // sent when with_geometry
};

// The datagram ssl-vision would send for `scene`.
[[nodiscard]] std::string encode_ssl(const SslScene& scene);

}  // namespace archangel::drivers
