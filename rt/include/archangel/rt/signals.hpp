#pragma once
// Shutdown on SIGINT/SIGTERM without signal handlers: the signals are blocked in every thread
// (block() must run before any thread is created, so all of them inherit the mask) and one thread
// waits for them synchronously (sigtimedwait(2)), so shutdown code runs in a normal thread and
// may do anything.
#include <cstdint>

namespace archangel::rt {

class ShutdownSignals {
 public:
  // Main thread, before any other thread exists. Blocks SIGINT and SIGTERM.
  static void block() noexcept;
  // The waiting thread: the signal number received within `timeout_ns`, or 0.
  [[nodiscard]] static int wait(std::int64_t timeout_ns) noexcept;
};

}  // namespace archangel::rt
