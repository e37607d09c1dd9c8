#pragma once
// Small 2D helpers for the hot path: plain floats, no allocation, deterministic (no -ffast-math
// assumptions; the polynomial atan2 gives the same bits on every run of the same binary).
#include <cmath>
#include <numbers>

namespace archangel::behaviours {

struct Vec {
  float x = 0;
  float y = 0;
  constexpr Vec operator+(Vec o) const noexcept { return {x + o.x, y + o.y}; }
  constexpr Vec operator-(Vec o) const noexcept { return {x - o.x, y - o.y}; }
  constexpr Vec operator*(float k) const noexcept { return {x * k, y * k}; }
  constexpr Vec& operator+=(Vec o) noexcept {
    x += o.x;
    y += o.y;
    return *this;
  }
};

[[nodiscard]] constexpr float dot(Vec a, Vec b) noexcept { return a.x * b.x + a.y * b.y; }
[[nodiscard]] constexpr float cross(Vec a, Vec b) noexcept { return a.x * b.y - a.y * b.x; }
[[nodiscard]] constexpr float norm2(Vec a) noexcept { return dot(a, a); }
[[nodiscard]] inline float norm(Vec a) noexcept { return std::sqrt(norm2(a)); }
[[nodiscard]] constexpr Vec perp(Vec a) noexcept { return {-a.y, a.x}; }  // +90 degrees

inline constexpr float kPi = std::numbers::pi_v<float>;

// atan2 with a maximum error of about 1e-5 rad (Abramowitz & Stegun 4.4.49 on [0, 1]).
[[nodiscard]] inline float fast_atan2(float y, float x) noexcept {
  const float ax = std::fabs(x);
  const float ay = std::fabs(y);
  const float mx = ax > ay ? ax : ay;
  if (mx == 0.0F) return 0.0F;
  const float a = (ax < ay ? ax : ay) / mx;
  const float s = a * a;
  float r = a * (0.99986601F + s * (-0.33029950F + s * (0.18014100F + s * (-0.08513300F + s * 0.02083510F))));
  if (ay > ax) r = 1.57079637F - r;
  if (x < 0) r = kPi - r;
  if (y < 0) r = -r;
  return r;
}

// Angle wrapped into (-pi, pi].
[[nodiscard]] inline float wrap_angle(float a) noexcept {
  if (a > kPi || a <= -kPi) a = std::remainder(a, 2.0F * kPi);
  if (a <= -kPi) a += 2.0F * kPi;
  return a;
}

// Unsigned angle between two non-zero vectors, in [0, pi].
[[nodiscard]] inline float angle_between(Vec a, Vec b) noexcept {
  return std::fabs(fast_atan2(cross(a, b), dot(a, b)));
}

[[nodiscard]] constexpr Vec rotate(Vec v, float c, float s) noexcept { return {c * v.x - s * v.y, s * v.x + c * v.y}; }

}  // namespace archangel::behaviours
