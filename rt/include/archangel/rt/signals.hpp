#pragma once
// Shutdown on SIGINT/SIGTERM (and SIGHUP, which the daemon takes as "reload the behaviours" and
// the other commands, like the default action, as a stop) without signal handlers: the signals are
// blocked in every thread (block() must run before any thread is created, so all of them inherit
// the mask) and one thread waits for them synchronously (sigtimedwait(2)), so the code that
// answers runs in a normal thread and may do anything.
#include <cstdint>

namespace archangel::rt {

class ShutdownSignals {
 public:
  // Main thread, before any other thread exists. Blocks SIGINT, SIGTERM and SIGHUP.
  static void block() noexcept;
  // The waiting thread: the signal number received within `timeout_ns`, or 0.
  [[nodiscard]] static int wait(std::int64_t timeout_ns) noexcept;
  // "SIGINT", "SIGTERM", "SIGHUP".
  [[nodiscard]] static const char* name(int signal) noexcept;
};

}  // namespace archangel::rt
