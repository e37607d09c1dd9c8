#pragma once
// Shutdown on SIGINT/SIGTERM (and SIGHUP, which the daemon takes as "reload the behaviours" and
// the other commands, like the default action, as a stop) without signal handlers: the signals are
// blocked in every thread (block() must run before any thread is created, so all of them inherit
// the mask) and one thread waits for them synchronously (sigtimedwait(2)), so the code that
// answers runs in a normal thread and may do anything.
#include <cstdint>
#include <string>

namespace archangel::rt {

// A signal taken, and who sent it.
struct ReceivedSignal {
  int number = 0;  // 0: none came
  int pid = 0;     // the sending process (kill(2), sigqueue(3)); 0: the kernel (a terminal's Ctrl-C)
  explicit operator bool() const noexcept { return number != 0; }
};

class ShutdownSignals {
 public:
  // Main thread, before any other thread exists. Blocks SIGINT, SIGTERM and SIGHUP.
  static void block() noexcept;
  // The waiting thread: the signal number received within `timeout_ns`, or 0.
  [[nodiscard]] static int wait(std::int64_t timeout_ns) noexcept;
  // The same, with the sender.
  [[nodiscard]] static ReceivedSignal receive(std::int64_t timeout_ns) noexcept;
  // "SIGINT", "SIGTERM", "SIGHUP".
  [[nodiscard]] static const char* name(int signal) noexcept;
  // "SIGTERM from pid 1 (systemd)", "SIGINT" (from the kernel: a terminal), "SIGTERM from this
  // process"; the sender's name as /proc says it while it still runs.
  [[nodiscard]] static std::string describe(const ReceivedSignal& s);
  // Whether the sender is an iceoryx RouDi (a process whose name has "roudi" in it, as iox-roudi):
  // RouDi sends SIGTERM to every process connected to it when it shuts down.
  [[nodiscard]] static bool from_roudi(const ReceivedSignal& s);
};

}  // namespace archangel::rt
