#pragma once
// The vision driver (DESIGN.md data flow, the non-RT side): SSL-Vision or grSim datagrams from a
// UDP socket -> decoder (frame transform, capture times) -> perceptual filter (cameras merged,
// lost objects, velocities) -> a WorldFrame after every camera packet. Garbage, truncated and
// oversized datagrams are counted and dropped; a quiet socket is not an error (frames simply stop,
// and the controller stops the robots when the newest one is too old).
//
// Threading: one thread (a vision process or a thread of `archangel run`), not real-time.
#include <cstdint>
#include <vector>

#include <archangel/config/system.hpp>
#include <archangel/drivers/perception.hpp>
#include <archangel/drivers/ssl_vision.hpp>
#include <archangel/drivers/udp.hpp>
#include <archangel/shm/messages.hpp>

namespace archangel::drivers {

struct VisionReceiverConfig {
  UdpEndpoint endpoint{"224.5.23.2", 10006, "0.0.0.0"};
  VisionTransform transform;
  config::PerceptionConfig perception;
  std::size_t max_datagram = 65536;  // larger datagrams are dropped as oversized
};

// The receiver a system configuration asks for: its <vision> endpoint and transform, <field>,
// <perception>.
[[nodiscard]] VisionReceiverConfig vision_receiver_config(const config::SystemConfig& cfg);

struct VisionStats {
  SslStats ssl;
  std::uint64_t oversized = 0;
  std::uint64_t frames = 0;           // world frames produced
  std::int64_t last_packet_ns = 0;    // CLOCK_MONOTONIC of the last datagram, 0: none yet
};

class VisionReceiver {
 public:
  explicit VisionReceiver(const VisionReceiverConfig& cfg);  // binds; throws when it cannot

  // Handles what arrives within `timeout_ms` (everything already waiting, then returns). True when
  // at least one detection came: frame() has news.
  bool poll(int timeout_ms);
  // The world model now (CLOCK_MONOTONIC `now_ns`).
  [[nodiscard]] shm::WorldFrame frame(std::int64_t now_ns) const noexcept { return filter_.frame(now_ns); }
  [[nodiscard]] const VisionStats& stats() const noexcept { return stats_; }
  [[nodiscard]] const SslGeometry& geometry() const noexcept { return decoder_.geometry(); }
  [[nodiscard]] std::uint16_t port() const noexcept { return socket_.port(); }
  [[nodiscard]] std::string describe() const { return socket_.describe(); }

 private:
  UdpReceiver socket_;
  SslDecoder decoder_;
  PerceptualFilter filter_;
  std::vector<unsigned char> buffer_;
  VisionStats stats_;
};

}  // namespace archangel::drivers
