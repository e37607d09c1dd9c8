// A preload that makes libm's transcendental functions one ulp off (each result moved one step
// towards +10): run under it, a program that decides with libm's sin, cos, log, ... decides
// otherwise, and one that decides only with the project's portable functions
// (behaviours/portable_math.hpp) and IEEE-754 basic operations decides exactly as before. The
// golden command streams are checked under it (tests/CMakeLists.txt), so a new use of libm's
// functions on the path from the seed to the commands, whose results a CPU or a libm build may
// change, fails there. Not for sanitised builds (their runtime must be loaded first).
#include <dlfcn.h>

#include <cmath>

namespace {

template <typename F>
F real(const char* name) {
  return reinterpret_cast<F>(dlsym(RTLD_NEXT, name));
}

template <typename T>
T off(T x) {
  return std::nextafter(x, static_cast<T>(10));
}

}  // namespace

extern "C" {

#define ARCHANGEL_PERTURB_1(name, T)                      \
  T name(T x) {                                           \
    static const auto f = real<T (*)(T)>(#name);          \
    return off(f(x));                                     \
  }
#define ARCHANGEL_PERTURB_2(name, T)                      \
  T name(T x, T y) {                                      \
    static const auto f = real<T (*)(T, T)>(#name);       \
    return off(f(x, y));                                  \
  }

ARCHANGEL_PERTURB_1(sin, double)
ARCHANGEL_PERTURB_1(cos, double)
ARCHANGEL_PERTURB_1(tan, double)
ARCHANGEL_PERTURB_1(asin, double)
ARCHANGEL_PERTURB_1(acos, double)
ARCHANGEL_PERTURB_1(atan, double)
ARCHANGEL_PERTURB_1(exp, double)
ARCHANGEL_PERTURB_1(exp2, double)
ARCHANGEL_PERTURB_1(log, double)
ARCHANGEL_PERTURB_1(log2, double)
ARCHANGEL_PERTURB_1(log10, double)
ARCHANGEL_PERTURB_1(cbrt, double)
ARCHANGEL_PERTURB_1(sinf, float)
ARCHANGEL_PERTURB_1(cosf, float)
ARCHANGEL_PERTURB_1(tanf, float)
ARCHANGEL_PERTURB_1(asinf, float)
ARCHANGEL_PERTURB_1(acosf, float)
ARCHANGEL_PERTURB_1(atanf, float)
ARCHANGEL_PERTURB_1(expf, float)
ARCHANGEL_PERTURB_1(exp2f, float)
ARCHANGEL_PERTURB_1(logf, float)
ARCHANGEL_PERTURB_1(log2f, float)
ARCHANGEL_PERTURB_1(log10f, float)
ARCHANGEL_PERTURB_1(cbrtf, float)
ARCHANGEL_PERTURB_2(atan2, double)
ARCHANGEL_PERTURB_2(atan2f, float)
ARCHANGEL_PERTURB_2(hypot, double)
ARCHANGEL_PERTURB_2(hypotf, float)
ARCHANGEL_PERTURB_2(pow, double)
ARCHANGEL_PERTURB_2(powf, float)

void sincos(double x, double* s, double* c) {
  *s = sin(x);
  *c = cos(x);
}
void sincosf(float x, float* s, float* c) {
  *s = sinf(x);
  *c = cosf(x);
}

}  // extern "C"
