#pragma once
// A seeded generator whose sequence is fixed by this file alone (xoshiro256** seeded through
// splitmix64; uniform and normal draws written here, since std:: distributions may differ between
// standard libraries, and their logarithm, sine and cosine the portable ones, since libm's may
// differ between CPUs). Same seed, same simulation, on every machine.
#include <cmath>
#include <cstdint>

#include <archangel/behaviours/portable_math.hpp>

namespace archangel::drivers::sim {

class Random {
 public:
  explicit Random(std::uint64_t seed) noexcept {
    for (auto& s : s_) {
      seed += 0x9E3779B97F4A7C15ull;
      std::uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      s = z ^ (z >> 31);
    }
  }
  std::uint64_t next() noexcept {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  // Uniform in [0, 1).
  double uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }
  // Standard normal (Box-Muller).
  double normal() noexcept {
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    double u = 0;
    do {
      u = uniform();
    } while (u <= 1e-300);
    const double v = uniform();
    const double r = std::sqrt(-2.0 * behaviours::portable::log(u));
    spare_ = r * behaviours::portable::sin(6.283185307179586 * v);
    have_spare_ = true;
    return r * behaviours::portable::cos(6.283185307179586 * v);
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) noexcept { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4]{};
  double spare_ = 0;
  bool have_spare_ = false;
};

}  // namespace archangel::drivers::sim
