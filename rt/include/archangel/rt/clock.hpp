#pragma once
// CLOCK_MONOTONIC time in nanoseconds, and sleeping to an absolute deadline on it (the only sleep
// the control and sender threads make). Absolute deadlines do not drift: a late wake-up does not
// push the next one back (clock_nanosleep(2), TIMER_ABSTIME).
#include <time.h>

#include <cerrno>
#include <cstdint>

namespace archangel::rt {

inline constexpr std::int64_t kNsPerSecond = 1'000'000'000;

[[nodiscard]] inline std::int64_t monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec;
}

[[nodiscard]] constexpr timespec to_timespec(std::int64_t ns) noexcept {
  return timespec{static_cast<time_t>(ns / kNsPerSecond), static_cast<long>(ns % kNsPerSecond)};
}

// Any thread. Sleeps until CLOCK_MONOTONIC reaches `deadline_ns`; a signal does not cut it short
// (clock_nanosleep returns the error itself, not through errno, and is restarted on EINTR).
inline void sleep_until(std::int64_t deadline_ns) noexcept {
  const timespec ts = to_timespec(deadline_ns);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace archangel::rt
