// libFuzzer target: one datagram into the SSL-Vision decoder, as the vision driver receives it
// from the network. Must never crash, hang or grow without bound; whatever it accepts is within
// the detection's capacities and finite; what a geometry means is said in a line.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include <archangel/drivers/ssl_vision.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace archangel::drivers;
  static SslDecoder decoder({2740, 1520, 0, false});  // scale fitted from whatever geometry comes
  RawDetection d;
  if (decoder.decode(data, size, 1'000'000'000, d) == SslDecoder::Result::detection) {
    if (d.ball_count > d.balls.size() || d.blue_count > d.blue.size() || d.yellow_count > d.yellow.size()) std::abort();
    // Every object it keeps is somewhere on a field: finite, plausible numbers (shm::plausible).
    const auto ok = [](const RawObject& o) {
      using archangel::shm::plausible;
      return plausible(o.x) && plausible(o.y) && plausible(o.theta);
    };
    for (std::uint8_t i = 0; i < d.ball_count; ++i) {
      if (!ok(d.balls[i])) std::abort();
    }
    for (std::uint8_t i = 0; i < d.blue_count; ++i) {
      if (d.blue[i].id >= d.blue.size() || !ok(d.blue[i])) std::abort();
    }
    for (std::uint8_t i = 0; i < d.yellow_count; ++i) {
      if (d.yellow[i].id >= d.yellow.size() || !ok(d.yellow[i])) std::abort();
    }
    if (d.capture_ns > 1'000'000'000 || d.capture_ns < 0) std::abort();  // at most 1 s before arrival
  }
  // What the geometry it took means, fitted and at a configured scale: a line, never a crash.
  static std::uint32_t said_fitted = 0;
  static std::uint32_t said_configured = 0;
  if (const auto n = geometry_news(decoder.geometry(), {2740, 1520, 0, false}, said_fitted); n && n->line.empty()) {
    std::abort();
  }
  if (const auto n = geometry_news(decoder.geometry(), {2740, 1520, 1000, false}, said_configured); n && n->line.empty()) {
    std::abort();
  }
  return 0;
}
