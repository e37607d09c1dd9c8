#pragma once
// Scenes for running a behaviour table without a simulator: from a seed, a frame per cycle in
// which the ball and the robot (blue 0) appear, move (also off the field) and vanish, and
// obstacles and other robots (yellow 1, blue 2, yellow 3) come and go. Deterministic per seed.
#include <cstddef>
#include <cstdint>

#include <archangel/shm/messages.hpp>

namespace archangel::test {

class RandomScene {
 public:
  explicit RandomScene(std::uint64_t seed) : x_(seed | 1) {}

  std::uint32_t next() {
    x_ = x_ * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<std::uint32_t>(x_ >> 33);
  }

  // The next cycle's frame (written over `f`).
  void fill(shm::WorldFrame& f) {
    const std::uint32_t r = next();
    f.ball.found = (r & 3) != 0 ? 1 : 0;
    f.ball.x = coordinate();
    f.ball.y = coordinate();
    f.blue[0].found = (r & 12) != 0 ? 1 : 0;
    f.blue[0].x = coordinate();
    f.blue[0].y = coordinate();
    f.blue[0].theta = static_cast<float>(next() % 628) / 100.0F - 3.14F;
    std::uint32_t seen = next();
    for (auto* other : {&f.yellow[1], &f.blue[2], &f.yellow[3]}) {
      other->found = seen & 1;
      other->x = coordinate();
      other->y = coordinate();
      other->theta = static_cast<float>(next() % 628) / 100.0F - 3.14F;
      seen >>= 1;
    }
    for (std::size_t o = 0; o < 3; ++o) {
      f.obstacles[o].found = (r >> (5 + o)) & 1;
      f.obstacles[o].id = static_cast<std::uint32_t>(o);
      f.obstacles[o].x = coordinate();
      f.obstacles[o].y = coordinate();
    }
  }

 private:
  // -500 .. 3499 mm: the field (2740 x 1520) and beyond its walls on every side.
  float coordinate() { return static_cast<float>(next() % 4000) - 500.0F; }

  std::uint64_t x_;
};

}  // namespace archangel::test
