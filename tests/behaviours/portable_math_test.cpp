// The portable sine, cosine, logarithm and hypotenuse: within 1 ulp of the true value, and the
// same bits on every machine (a digest of their results over fixed inputs is pinned here, so a
// build on another CPU, compiler or flag set that decides otherwise fails this test).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>

#include <archangel/behaviours/portable_math.hpp>

namespace archangel::behaviours {
namespace {

namespace pm = portable;

// The error of `got` against the long-double reference, in ulps of the double nearest to it.
double ulps(double got, long double reference) {
  const auto nearest = static_cast<double>(reference);
  const double ulp = std::nextafter(std::fabs(nearest), std::numeric_limits<double>::infinity()) - std::fabs(nearest);
  return static_cast<double>(std::fabs(static_cast<long double>(got) - reference) / static_cast<long double>(ulp));
}

// A fixed, spread set of arguments: a fine grid over a few turns, and a coarse one far out.
template <typename F>
void for_each_angle(F&& f) {
  for (int i = -200000; i <= 200000; ++i) f(static_cast<double>(i) * 1.2345e-4);  // about +-24.7 rad
  for (int i = -20000; i <= 20000; ++i) f(static_cast<double>(i) * 24.6813579);    // about +-4.9e5 rad
}

TEST(PortableMath, SineAndCosineAreWithinOneUlp) {
  double worst_sin = 0;
  double worst_cos = 0;
  for_each_angle([&](double x) {
    const long double lx = x;
    worst_sin = std::max(worst_sin, ulps(pm::sin(x), sinl(lx)));
    worst_cos = std::max(worst_cos, ulps(pm::cos(x), cosl(lx)));
    const pm::SinCos both = pm::sincos(x);
    ASSERT_EQ(std::bit_cast<std::uint64_t>(both.sin), std::bit_cast<std::uint64_t>(pm::sin(x))) << x;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(both.cos), std::bit_cast<std::uint64_t>(pm::cos(x))) << x;
  });
  EXPECT_LE(worst_sin, 1.0);
  EXPECT_LE(worst_cos, 1.0);
  std::printf("worst error: sin %.3f ulp, cos %.3f ulp\n", worst_sin, worst_cos);
}

TEST(PortableMath, FloatSineAndCosineAreTheDoublesRoundedOnce) {
  // Every float angle the control system meets lies in a few turns; this walks 4M of them.
  int differ_from_libm = 0;
  int libm_not_nearest = 0;
  int not_nearest = 0;
  for (float x = -20.0F; x < 20.0F; x = std::nextafter(x, 100.0F) + 9e-6F) {
    const float s = pm::sin(x);
    const float c = pm::cos(x);
    ASSERT_EQ(s, static_cast<float>(pm::sin(static_cast<double>(x))));
    ASSERT_EQ(c, static_cast<float>(pm::cos(static_cast<double>(x))));
    // Within one float ulp of the true value (libm's long double as the reference).
    const auto ts = static_cast<float>(sinl(x));
    const auto tc = static_cast<float>(cosl(x));
    ASSERT_LE(std::fabs(s - ts), std::nextafter(std::fabs(ts), 2.0F) - std::fabs(ts)) << x;
    ASSERT_LE(std::fabs(c - tc), std::nextafter(std::fabs(tc), 2.0F) - std::fabs(tc)) << x;
    if (s != std::sin(x) || c != std::cos(x)) ++differ_from_libm;
    if (std::sin(x) != ts || std::cos(x) != tc) ++libm_not_nearest;
    if (s != ts || c != tc) ++not_nearest;
  }
  std::printf("angles where this libm's sinf/cosf differ: %d; not the nearest float: libm %d, portable %d\n",
              differ_from_libm, libm_not_nearest, not_nearest);
}

TEST(PortableMath, LogarithmIsWithinOneUlp) {
  double worst = 0;
  // From below the smallest normal up to near the largest double, and densely on (0, 1], which is
  // where the simulator's normal deviates take it.
  for (double x = 1e-310; x < 1e308; x *= 1.0137) worst = std::max(worst, ulps(pm::log(x), logl(x)));
  for (int i = 1; i <= 1000000; ++i) {
    const double x = static_cast<double>(i) * 1e-6;
    worst = std::max(worst, ulps(pm::log(x), logl(x)));
  }
  EXPECT_LE(worst, 1.0);
  std::printf("worst error: log %.3f ulp\n", worst);
}

// Any double at all, by its bits (every exponent, subnormals, infinities, NaNs): a sine and cosine
// bounded and on the unit circle, within 1 ulp where no fold is needed; a logarithm within 1 ulp.
TEST(PortableMath, AnyBitPatternGivesASineCosineAndLogarithmThatHold) {
  std::uint64_t state = 0x9E3779B97F4A7C15ULL;
  const auto next = [&] {  // splitmix64
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  };
  double worst = 0;
  for (int i = 0; i < 1'000'000; ++i) {
    const std::uint64_t bits = next();
    const double x = std::bit_cast<double>(bits);
    // Half of them from the range angles come in, the other half anywhere.
    const double a = (i & 1) != 0 ? x : std::ldexp(static_cast<double>(bits >> 11) * 0x1.0p-53 - 0.5, 1 + (i % 20));
    const pm::SinCos sc = pm::sincos(a);
    if (!std::isfinite(a)) {
      ASSERT_TRUE(std::isnan(sc.sin) && std::isnan(sc.cos)) << a;
    } else {
      ASSERT_LE(std::fabs(sc.sin), 1.0) << a;
      ASSERT_LE(std::fabs(sc.cos), 1.0) << a;
      ASSERT_NEAR(sc.sin * sc.sin + sc.cos * sc.cos, 1.0, 1e-15) << a;
      if (std::fabs(a) <= 5e5) {
        worst = std::max({worst, ulps(sc.sin, sinl(a)), ulps(sc.cos, cosl(a))});
      }
    }
    const double l = pm::log(std::fabs(x));
    if (std::isnan(x)) {
      ASSERT_TRUE(std::isnan(l));
    } else if (std::fabs(x) > 0 && std::isfinite(x)) {
      worst = std::max(worst, ulps(l, logl(std::fabs(x))));
    }
  }
  EXPECT_LE(worst, 1.0);
}

TEST(PortableMath, SpecialValues) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(std::bit_cast<std::uint64_t>(pm::sin(0.0)), 0U);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(pm::sin(-0.0)), std::bit_cast<std::uint64_t>(-0.0));
  EXPECT_EQ(pm::cos(0.0), 1.0);
  EXPECT_EQ(pm::sin(1e-300), 1e-300);
  EXPECT_TRUE(std::isnan(pm::sin(kInf)));
  EXPECT_TRUE(std::isnan(pm::cos(-kInf)));
  EXPECT_TRUE(std::isnan(pm::sin(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_TRUE(std::isnan(pm::sincos(kInf).cos));
  // Beyond the fold the result is still a sine: bounded, and the same each time.
  EXPECT_LE(std::fabs(pm::sin(1e300)), 1.0);
  EXPECT_EQ(pm::sin(1e300), pm::sin(1e300));
  EXPECT_EQ(pm::log(1.0), 0.0);
  EXPECT_EQ(pm::log(0.0), -kInf);
  EXPECT_EQ(pm::log(kInf), kInf);
  EXPECT_TRUE(std::isnan(pm::log(-1.0)));
  EXPECT_TRUE(std::isnan(pm::log(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_NEAR(pm::log(std::numeric_limits<double>::denorm_min()), -744.44007192138126, 1e-12);
  EXPECT_EQ(pm::hypot(3.0F, 4.0F), 5.0F);
  EXPECT_EQ(pm::hypot(-3e38F, 3e38F), static_cast<float>(3e38 * std::numbers::sqrt2));
  EXPECT_EQ(pm::hypot(std::numeric_limits<float>::infinity(), 1.0F), std::numeric_limits<float>::infinity());
}

// FNV-1a over the bits of every result.
struct Digest {
  std::uint64_t h = 14695981039346656037ULL;
  void add(std::uint64_t bits) {
    for (int i = 0; i < 8; ++i) {
      h ^= (bits >> (8 * i)) & 0xFFU;
      h *= 1099511628211ULL;
    }
  }
};

TEST(PortableMath, GiveTheSameBitsOnEveryMachine) {
  // Pinned on x86-64 (GCC and clang, -O0 to -O3, with and without -march=native). Another
  // machine that computes one bit otherwise would replay a recording differently: that is a bug
  // in the build (a fused multiply-add, excess precision, -ffast-math), not a figure to update.
  Digest d;
  for_each_angle([&](double x) {
    d.add(std::bit_cast<std::uint64_t>(pm::sin(x)));
    d.add(std::bit_cast<std::uint64_t>(pm::cos(x)));
    const pm::SinCosF f = pm::sincos(static_cast<float>(x));
    d.add(std::bit_cast<std::uint32_t>(f.sin));
    d.add(std::bit_cast<std::uint32_t>(f.cos));
  });
  for (int i = 1; i <= 100000; ++i) d.add(std::bit_cast<std::uint64_t>(pm::log(static_cast<double>(i) * 1.37e-5)));
  for (int i = 0; i < 100000; ++i) {
    const auto x = static_cast<float>(i) * 0.731F - 3000.0F;
    d.add(std::bit_cast<std::uint32_t>(pm::hypot(x, 1e4F - 0.37F * x)));
  }
  EXPECT_EQ(d.h, 0x17426d6ecaf70504ULL) << std::hex << d.h;
}

}  // namespace
}  // namespace archangel::behaviours
