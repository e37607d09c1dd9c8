// libFuzzer target: the perceptual filter (drivers/perception.hpp) under any sequence of camera
// views, as the vision thread feeds it from decoded SSL-Vision packets: capture times that go
// back, stand still or leap (cameras that are not synchronised, late or out of order, a clock
// that jumps), views of one instant far apart, ids beyond the teams' capacity, several balls at
// once, any perception settings the configuration allows (the cameras aligned or not, camera
// ids beyond those whose offsets are learnt). The input is a few settings bytes, then
// 12-byte views. Must never crash, read out of bounds or do anything undefined, and every object
// of every frame it makes must be plausible (shm::plausible: finite, within 10^6), as the decoder's
// views are: a velocity or turn rate beyond that would make the controller take the robot as not
// seen. The same views must give the same frames twice (no hidden state).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include <archangel/drivers/perception.hpp>

namespace {

using archangel::drivers::PerceptualFilter;
using archangel::drivers::RawDetection;
using archangel::drivers::RawObject;
using archangel::shm::WorldFrame;

constexpr std::size_t kSettings = 6;
constexpr std::size_t kView = 12;
constexpr std::size_t kMaxViews = 400;

std::int16_t i16(const std::uint8_t* p) {
  std::int16_t v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// Runs the views; `check` on every frame. Returns a digest of the frames.
std::uint64_t run(const std::uint8_t* data, std::size_t size, bool check) {
  archangel::config::PerceptionConfig cfg;
  cfg.lost_timeout_us = 1000U * (1U + data[0] % 200U) * 10U;  // 10 ms .. 2 s, as the configuration allows
  cfg.ball_hold_us = 1000U * (data[1] % 200U) * 15U;          // 0 .. 3 s
  cfg.velocity_window = 2U + data[2] % 63U;                   // 2 .. 64
  cfg.max_ball_speed = 100.0F * static_cast<float>(1 + data[3]);
  cfg.max_robot_speed = 50.0F * static_cast<float>(1 + data[4]);
  cfg.align_cameras = (data[5] & 0x80U) == 0;
  PerceptualFilter filter(cfg);
  std::int64_t t = 1'000'000'000;
  std::uint64_t digest = 0;
  RawDetection d;
  bool pending = false;
  const auto frame = [&] {
    filter.add(d);
    const std::int64_t now = d.capture_ns + 1000LL * (data[5] % 50U) * 1000;
    const WorldFrame f = filter.frame(now);
    const auto look = [&](const archangel::shm::ObjectState& o) {
      if (o.found == 0) return;
      if (check && !archangel::shm::plausible(o)) std::abort();
      std::uint32_t bits[6];
      std::memcpy(&bits[0], &o.x, 4);
      std::memcpy(&bits[1], &o.y, 4);
      std::memcpy(&bits[2], &o.vx, 4);
      std::memcpy(&bits[3], &o.vy, 4);
      std::memcpy(&bits[4], &o.omega, 4);
      std::memcpy(&bits[5], &o.theta, 4);
      for (const std::uint32_t b : bits) digest = digest * 1099511628211ULL + b;
    };
    look(f.ball);
    for (const auto& o : f.blue) look(o);
    for (const auto& o : f.yellow) look(o);
    for (const auto& o : f.obstacles) look(o);
    d = RawDetection{};
    pending = false;
  };
  const std::size_t views = std::min((size - kSettings) / kView, kMaxViews);
  for (std::size_t k = 0; k < views; ++k) {
    const std::uint8_t* v = data + kSettings + k * kView;
    const bool append = (v[2] & 0x80U) != 0 && pending;  // another object of the same camera frame
    if (!append) {
      if (pending) frame();
      t += static_cast<std::int64_t>(i16(v)) * 100'000;  // -3.3 s .. +3.3 s, in 0.1 ms steps
      d.capture_ns = t;
      d.camera = (v[2] & 0x40U) != 0 ? 32U + (v[2] & 0x07U) : v[2] & 0x07U;  // also ids the offsets do not keep
    }
    pending = true;
    RawObject o;
    o.x = static_cast<float>(i16(v + 4));  // +-32 m: what the decoder keeps is on some field
    o.y = static_cast<float>(i16(v + 6));
    o.theta = static_cast<float>(i16(v + 8)) * 0.001F;
    o.confidence = static_cast<float>(v[10]) / 255.0F;
    o.id = v[3] % 20U;  // ids of 16 and more are not the filter's to keep
    o.has_theta = v[11] & 1U;
    switch ((v[2] >> 3) & 3U) {
      case 0:
        if (d.ball_count < d.balls.size()) d.balls[d.ball_count++] = o;
        break;
      case 1:
        if (d.blue_count < d.blue.size()) d.blue[d.blue_count++] = o;
        break;
      case 2:
        if (d.yellow_count < d.yellow.size()) d.yellow[d.yellow_count++] = o;
        break;
      default:
        if (d.obstacle_count < d.obstacles.size()) d.obstacles[d.obstacle_count++] = o;
        break;
    }
  }
  if (pending) frame();
  return digest;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < kSettings) return 0;
  if (run(data, size, true) != run(data, size, false)) std::abort();
  return 0;
}
