#include "archangel/drivers/vision_receiver.hpp"

#include <archangel/rt/clock.hpp>

namespace archangel::drivers {

VisionReceiverConfig vision_receiver_config(const config::SystemConfig& cfg) {
  VisionReceiverConfig vc;
  vc.endpoint = {cfg.vision.address, cfg.vision.port, cfg.vision.interface};
  vc.transform = {cfg.field.length, cfg.field.width, cfg.vision.scale, cfg.vision.flip};
  vc.perception = cfg.perception;
  vc.max_datagram = cfg.vision.max_datagram;
  return vc;
}

VisionReceiver::VisionReceiver(const VisionReceiverConfig& cfg)
    : socket_(cfg.endpoint), decoder_(cfg.transform), filter_(cfg.perception), buffer_(cfg.max_datagram) {}

bool VisionReceiver::poll(int timeout_ms) {
  bool news = false;
  int wait = timeout_ms;
  while (true) {
    const auto d = socket_.receive(buffer_.data(), buffer_.size(), wait);
    if (!d.ready) break;
    wait = 0;  // after the first, only what is already waiting
    const std::int64_t now = rt::monotonic_ns();
    stats_.last_packet_ns = now;
    if (d.truncated) {
      ++stats_.oversized;
      continue;
    }
    RawDetection det;
    if (decoder_.decode(buffer_.data(), d.size, now, det) == SslDecoder::Result::detection) {
      filter_.add(det);
      ++stats_.frames;
      news = true;
    }
  }
  stats_.ssl = decoder_.stats();
  stats_.ssl.oversized = stats_.oversized;
  return news;
}

}  // namespace archangel::drivers
