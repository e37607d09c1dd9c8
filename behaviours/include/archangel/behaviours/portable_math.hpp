#pragma once
// Sine, cosine, logarithm and hypotenuse that give the same bits on every IEEE-754 machine.
//
// The commands of a run are a pure function of its inputs, and a recording made on the control PC
// must replay bit for bit in CI. glibc's libm does not promise that: it picks its sin, cos, sinf,
// cosf and log at run time by the CPU (FMA, FMA4, AVX2 variants on x86-64) and is built with fused
// multiply-add on arm64, and its results are within an ulp, not correctly rounded, so two machines
// may differ in the last bit. Everything here is made of IEEE-754 basic operations (+ - * / and
// sqrt, which are correctly rounded) and exact ones (frexp, remainder), and the project
// compiles with -ffp-contract=off, so nothing is fused either.
//
// The polynomials are the minimax ones of fdlibm (Sun Microsystems, 1993): sine and cosine on
// [-pi/4, pi/4] with an error below 2^-58, the logarithm's on [sqrt(2)/2 - 1, sqrt(2) - 1] below
// 2^-58.45. Both are within 1 ulp of the true value in double (tests/behaviours/portable_math_test).
// The float overloads compute in double and round once.
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace archangel::behaviours::portable {

namespace detail {

// sin(r + tail) for |r| <= pi/4, where tail is below half an ulp of r (what the reduction lost).
[[nodiscard]] inline double kernel_sin(double r, double tail) noexcept {
  constexpr double kS1 = -1.66666666666666324348e-01;
  constexpr double kS2 = 8.33333333332248946124e-03;
  constexpr double kS3 = -1.98412698298579493134e-04;
  constexpr double kS4 = 2.75573137070700676789e-06;
  constexpr double kS5 = -2.50507602534068634195e-08;
  constexpr double kS6 = 1.58969099521155010221e-10;
  const double z = r * r;
  const double r3 = z * r;
  const double p = kS2 + z * (kS3 + z * (kS4 + z * (kS5 + z * kS6)));
  // r + r^3 (S1 + z p) + tail (1 - r^2 / 2), the small terms summed first.
  return r - ((z * (0.5 * tail - r3 * p) - tail) - r3 * kS1);
}

// cos(r + tail) for |r| <= pi/4. 1 - r^2/2 is formed so that its rounding error is added back.
[[nodiscard]] inline double kernel_cos(double r, double tail) noexcept {
  constexpr double kC1 = 4.16666666666666019037e-02;
  constexpr double kC2 = -1.38888888888741095749e-03;
  constexpr double kC3 = 2.48015872894767294178e-05;
  constexpr double kC4 = -2.75573143513906633035e-07;
  constexpr double kC5 = 2.08757232129817482790e-09;
  constexpr double kC6 = -1.13596475577881948265e-11;
  const double z = r * r;
  const double z2 = z * z;
  const double p = z * (kC1 + z * (kC2 + z * kC3)) + (z2 * z2) * (kC4 + z * (kC5 + z * kC6));
  const double half_z = 0.5 * z;
  const double head = 1.0 - half_z;
  return head + (((1.0 - head) - half_z) + (z * p - r * tail));
}

// x = quadrant * pi/2 + r + tail, with |r| <= pi/4 (a little more at the rounding edge).
struct Reduced {
  double r;
  double tail;
  unsigned quadrant;  // 0..3
};

[[nodiscard]] inline Reduced reduce(double x) noexcept {
  // pi/2 in two parts: the first has 33 significant bits, so quadrant * kPio2Hi is exact for any
  // quadrant below 2^20 and x - quadrant * kPio2Hi loses nothing.
  constexpr double kPio2Hi = 1.57079632673412561417e+00;
  constexpr double kPio2Lo = 6.07710050650619224932e-11;
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  // Beyond this, fold into one turn first: remainder is exact, so the bits stay the same on every
  // machine; only the accuracy drops (by the error of 2 pi in double times the number of turns).
  constexpr double kFoldBeyond = 5.0e5;
  constexpr double kTwoPi = 6.28318530717958647692e+00;
  if (std::fabs(x) > kFoldBeyond) [[unlikely]] x = std::remainder(x, kTwoPi);
  // The nearest whole number of quarter turns: adding 1.5 * 2^52 leaves no bit below the unit, so
  // the sum is rounded to it (to even at a tie), and its lowest bits are the quadrant. No libm
  // call (std::round is one on x86-64 before SSE4.1); a zero stays signed (-0 - +0 is -0).
  constexpr double kShifter = 0x1.8p52;
  const double shifted = x * kTwoOverPi + kShifter;
  const double n = shifted - kShifter;
  const double head = x - n * kPio2Hi;
  const double low = n * kPio2Lo;
  const double r = head - low;
  return {r, (head - r) - low, static_cast<unsigned>(std::bit_cast<std::uint64_t>(shifted) & 3U)};
}

// +1 or -1 by a bit, to apply a quadrant's sign without a branch (multiplying by it is exact).
[[nodiscard]] inline double sign_if(unsigned bit) noexcept { return bit != 0 ? -1.0 : 1.0; }

}  // namespace detail

struct SinCos {
  double sin;
  double cos;
};

// Both at once, for one reduction. NaN for an infinite or NaN angle.
[[nodiscard]] inline SinCos sincos(double x) noexcept {
  if (!std::isfinite(x)) [[unlikely]] {
    return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  }
  const auto [r, t, q] = detail::reduce(x);
  const double s = detail::kernel_sin(r, t);
  const double c = detail::kernel_cos(r, t);
  // Quadrant 0: (s, c); 1: (c, -s); 2: (-s, -c); 3: (-c, s).
  const bool odd = (q & 1U) != 0;
  return {(odd ? c : s) * detail::sign_if(q & 2U), (odd ? s : c) * detail::sign_if((q + 1U) & 2U)};
}

[[nodiscard]] inline double sin(double x) noexcept {
  if (!std::isfinite(x)) [[unlikely]] return std::numeric_limits<double>::quiet_NaN();
  const auto [r, t, q] = detail::reduce(x);
  return ((q & 1U) != 0 ? detail::kernel_cos(r, t) : detail::kernel_sin(r, t)) * detail::sign_if(q & 2U);
}

[[nodiscard]] inline double cos(double x) noexcept {
  if (!std::isfinite(x)) [[unlikely]] return std::numeric_limits<double>::quiet_NaN();
  const auto [r, t, q] = detail::reduce(x);
  return ((q & 1U) != 0 ? detail::kernel_sin(r, t) : detail::kernel_cos(r, t)) * detail::sign_if((q + 1U) & 2U);
}

[[nodiscard]] inline float sin(float x) noexcept { return static_cast<float>(sin(static_cast<double>(x))); }
[[nodiscard]] inline float cos(float x) noexcept { return static_cast<float>(cos(static_cast<double>(x))); }

struct SinCosF {
  float sin;
  float cos;
};
[[nodiscard]] inline SinCosF sincos(float x) noexcept {
  const SinCos d = sincos(static_cast<double>(x));
  return {static_cast<float>(d.sin), static_cast<float>(d.cos)};
}

// Natural logarithm: -inf at 0, NaN below 0 and for NaN, +inf at +inf.
[[nodiscard]] inline double log(double x) noexcept {
  constexpr double kLg1 = 6.666666666666735130e-01;
  constexpr double kLg2 = 3.999999999940941908e-01;
  constexpr double kLg3 = 2.857142874366239149e-01;
  constexpr double kLg4 = 2.222219843214978396e-01;
  constexpr double kLg5 = 1.818357216161805012e-01;
  constexpr double kLg6 = 1.531383769920937332e-01;
  constexpr double kLg7 = 1.479819860511658591e-01;
  // ln 2 in two parts; k * kLn2Hi is exact for every exponent k of a double.
  constexpr double kLn2Hi = 6.93147180369123816490e-01;
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  constexpr double kSqrtHalf = 0.70710678118654752440;
  if (std::isnan(x) || x < 0) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0) return -std::numeric_limits<double>::infinity();
  if (std::isinf(x)) return x;
  int exponent = 0;
  double m = std::frexp(x, &exponent);  // x = m * 2^exponent, m in [0.5, 1), exact
  if (m < kSqrtHalf) {
    m *= 2.0;
    --exponent;
  }
  // log(x) = exponent * ln 2 + log(1 + f), 1 + f in [sqrt(2)/2, sqrt(2)); f is exact (Sterbenz).
  const double f = m - 1.0;
  const double s = f / (2.0 + f);
  const double z = s * s;
  const double w = z * z;
  const double odd = w * (kLg2 + w * (kLg4 + w * kLg6));
  const double even = z * (kLg1 + w * (kLg3 + w * (kLg5 + w * kLg7)));
  const double tail = odd + even;
  const double half_f2 = 0.5 * f * f;
  const double k = exponent;
  return k * kLn2Hi - ((half_f2 - (s * (half_f2 + tail) + k * kLn2Lo)) - f);
}

// sqrt(x^2 + y^2) for floats: the squares are exact in double, the sum rounds once and sqrt is
// correctly rounded, so this is the same everywhere (and cannot overflow).
[[nodiscard]] inline float hypot(float x, float y) noexcept {
  const auto dx = static_cast<double>(x);
  const auto dy = static_cast<double>(y);
  return static_cast<float>(std::sqrt(dx * dx + dy * dy));
}

}  // namespace archangel::behaviours::portable
