// The vision side, per camera datagram: what the vision thread (a vision process, or `archangel
// run`'s own) does between the socket and the publish. Four overlapping cameras at 60 Hz see a
// 9 x 6 m field with the ball and 8 robots a team circling (each camera its quarter and 500 mm
// beyond, so every object near the middle lines is seen by two or four cameras and merged), with
// a few mm and a degree of noise:
//   BM_SslDecode      - the datagram (an SSL_WrapperPacket) -> a camera's RawDetection: protobuf
//                       parsing and the transform into the behaviour frame;
//   BM_Perception     - RawDetection -> the perceptual filter (merge, velocity and turn-rate fits)
//                       -> the WorldFrame that would be published;
//   BM_VisionDatagram - both, as the thread runs them.
// The UDP receive and the iceoryx publish are left out (bench_frame_to_command measures the
// publish). Allocations per datagram are counted (the thread is not real-time: protobuf may
// allocate; once its reused message has grown, it need not). No claim: the figures and the ratio
// to the decode, measured in this run.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include <archangel/drivers/perception.hpp>
#include <archangel/drivers/ssl_vision.hpp>

#include "alloc_counter.hpp"
#include "support/compare.hpp"

namespace {

using namespace archangel;

constexpr int kCameras = 4;
constexpr int kFrames = 240;  // 4 s at 60 Hz: every object goes once round its circle, so the loop joins
constexpr std::int64_t kPeriodNs = 16'666'667;
constexpr float kLength = 9000;
constexpr float kWidth = 6000;

struct Datagrams {
  std::vector<std::string> packets;     // frame-major, camera-minor
  std::vector<std::int64_t> offset_ns;  // arrival within the loop
};

drivers::VisionTransform transform() {
  drivers::VisionTransform t;
  t.length = kLength;
  t.width = kWidth;
  t.scale = 1;
  return t;
}

// A small deterministic noise source (the benchmark's datagrams are the same every run).
float noise(std::uint32_t& s, float amplitude) {
  s = s * 1664525U + 1013904223U;
  return amplitude * (static_cast<float>(s >> 8) / static_cast<float>(1U << 24) * 2.0F - 1.0F);
}

const Datagrams& datagrams() {
  static const Datagrams d = [] {
    Datagrams out;
    std::uint32_t seed = 12345;
    for (int f = 0; f < kFrames; ++f) {
      const double phase = 2.0 * std::numbers::pi * f / kFrames;
      // Where everything is, in the vision frame (origin at the centre).
      std::vector<drivers::SslObject> blue, yellow;
      for (std::uint32_t id = 0; id < 8; ++id) {
        const double a = phase + id * std::numbers::pi / 4;
        const float r = 600.0F + 350.0F * static_cast<float>(id % 4);
        const auto at = [&](double ang, float sign) {
          return drivers::SslObject{id, sign * r * static_cast<float>(std::cos(ang)), r * static_cast<float>(std::sin(ang)),
                                    static_cast<float>(std::remainder(ang + std::numbers::pi / 2, 2 * std::numbers::pi)),
                                    0.9F};
        };
        blue.push_back(at(a, 1));
        yellow.push_back(at(-a, -1));
      }
      const drivers::SslObject ball{0, 1500.0F * static_cast<float>(std::cos(2 * phase)), 900.0F * static_cast<float>(std::sin(phase)), 0, 0.95F};
      for (int c = 0; c < kCameras; ++c) {
        // Camera c sees its quarter (x sign, y sign) and 500 mm beyond.
        const float sx = (c & 1) != 0 ? 1.0F : -1.0F;
        const float sy = (c & 2) != 0 ? 1.0F : -1.0F;
        const auto sees = [&](const drivers::SslObject& o) { return o.x * sx > -500 && o.y * sy > -500; };
        const auto view = [&](drivers::SslObject o) {
          o.x += noise(seed, 3);
          o.y += noise(seed, 3);
          o.orientation += noise(seed, 0.017F);
          return o;
        };
        drivers::SslScene s;
        s.camera_id = static_cast<std::uint32_t>(c);
        s.frame_number = static_cast<std::uint32_t>(f);
        s.t_capture = f / 60.0 + c * 0.0002;  // cameras not synchronised: 0.2 ms apart
        s.t_sent = s.t_capture + 0.004;
        if (sees(ball)) s.balls.push_back(view(ball));
        for (const auto& o : blue) {
          if (sees(o)) s.blue.push_back(view(o));
        }
        for (const auto& o : yellow) {
          if (sees(o)) s.yellow.push_back(view(o));
        }
        out.packets.push_back(drivers::encode_ssl(s));
        out.offset_ns.push_back(f * kPeriodNs + c * 200'000 + 4'000'000 + 300'000);
      }
    }
    return out;
  }();
  return d;
}

// The arrival time of datagram i of the loop's `lap`th time round.
std::int64_t arrival(std::size_t i, std::int64_t lap) { return lap * kFrames * kPeriodNs + datagrams().offset_ns[i]; }

const std::vector<drivers::RawDetection>& decoded() {
  static const std::vector<drivers::RawDetection> out = [] {
    std::vector<drivers::RawDetection> v;
    drivers::SslDecoder dec(transform());
    for (std::size_t i = 0; i < datagrams().packets.size(); ++i) {
      drivers::RawDetection det;
      const auto& p = datagrams().packets[i];
      if (dec.decode(p.data(), p.size(), arrival(i, 0), det) == drivers::SslDecoder::Result::detection) v.push_back(det);
    }
    return v;
  }();
  return out;
}

// Runs `body(i, lap)` for datagram i of the loop's lap-th time round, once an iteration; it returns
// the objects it took. Allocations are counted over the whole run.
template <class Body>
void per_datagram(benchmark::State& state, std::size_t n, Body&& body) {
  std::size_t i = 0;
  std::int64_t lap = 0;
  std::uint64_t objects = 0;
  test::AllocationCounter::reset();
  test::AllocationCounter::arm();
  for (auto _ : state) {
    objects += body(i, lap);
    if (++i == n) {
      i = 0;
      ++lap;
    }
  }
  test::AllocationCounter::disarm();
  state.counters["allocs/datagram"] =
      benchmark::Counter(static_cast<double>(test::AllocationCounter::count()), benchmark::Counter::kAvgIterations);
  state.counters["objects/datagram"] = benchmark::Counter(static_cast<double>(objects), benchmark::Counter::kAvgIterations);
}

std::uint64_t objects(const drivers::RawDetection& d) {
  return std::uint64_t{d.ball_count} + d.blue_count + d.yellow_count;
}

void BM_SslDecode(benchmark::State& state) {
  const auto& d = datagrams();
  drivers::SslDecoder dec(transform());
  drivers::RawDetection det;
  per_datagram(state, d.packets.size(), [&](std::size_t i, std::int64_t lap) {
    const auto& p = d.packets[i];
    benchmark::DoNotOptimize(dec.decode(p.data(), p.size(), arrival(i, lap), det));
    return objects(det);
  });
}
BENCHMARK(BM_SslDecode);

void BM_Perception(benchmark::State& state) {
  const auto& dets = decoded();
  drivers::PerceptualFilter filter{config::PerceptionConfig{}};
  per_datagram(state, dets.size(), [&](std::size_t i, std::int64_t lap) {
    drivers::RawDetection det = dets[i];
    det.capture_ns += lap * kFrames * kPeriodNs;
    filter.add(det);
    const shm::WorldFrame f = filter.frame(det.capture_ns);
    benchmark::DoNotOptimize(f);
    return objects(det);
  });
}
BENCHMARK(BM_Perception);

void BM_VisionDatagram(benchmark::State& state) {
  const auto& d = datagrams();
  drivers::SslDecoder dec(transform());
  drivers::PerceptualFilter filter{config::PerceptionConfig{}};
  drivers::RawDetection det;
  per_datagram(state, d.packets.size(), [&](std::size_t i, std::int64_t lap) -> std::uint64_t {
    const auto& p = d.packets[i];
    const std::int64_t now = arrival(i, lap);
    if (dec.decode(p.data(), p.size(), now, det) != drivers::SslDecoder::Result::detection) return 0;
    filter.add(det);
    const shm::WorldFrame f = filter.frame(now);
    benchmark::DoNotOptimize(f);
    return objects(det);
  });
}
BENCHMARK(BM_VisionDatagram);

}  // namespace

int main(int argc, char** argv) {
  return archangel::bench::run_and_compare(argc, argv,
                                           {{"BM_VisionDatagram", "BM_SslDecode", 0},
                                            {"BM_Perception", "BM_SslDecode", 0}},
                                           {});
}
