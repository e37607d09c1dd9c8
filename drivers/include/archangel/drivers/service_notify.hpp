#pragma once
// systemd's service notification protocol (sd_notify(3), without libsystemd): a service of
// Type=notify says READY=1 once it runs (so `systemctl start` returns when the robots are driven,
// and a start-up that fails is a failed start), RELOADING=1 / READY=1 around a reload, STOPPING=1,
// a one-line STATUS= for `systemctl status`, and, with WatchdogSec=, WATCHDOG=1 at least every half
// of that interval. The daemon's main thread does all of it; nothing here runs on an RT thread.
//
// The protocol: one datagram per message ("KEY=VALUE" lines) to the AF_UNIX socket named by
// $NOTIFY_SOCKET (a path, or "@name" for the abstract namespace). $WATCHDOG_USEC is the watchdog's
// interval, meant for this process only when $WATCHDOG_PID is absent or is its pid.
#include <cstdint>
#include <string>
#include <string_view>

namespace archangel::drivers {

class ServiceNotifier {
 public:
  // Not under systemd (no $NOTIFY_SOCKET): every send does nothing and succeeds.
  ServiceNotifier() = default;
  // To `socket` ("" : none), with a watchdog of `watchdog_ns` (0: none).
  ServiceNotifier(std::string socket, std::int64_t watchdog_ns);
  ServiceNotifier(const ServiceNotifier&) = delete;
  ServiceNotifier& operator=(const ServiceNotifier&) = delete;
  ServiceNotifier(ServiceNotifier&& other) noexcept;
  ServiceNotifier& operator=(ServiceNotifier&&) = delete;
  ~ServiceNotifier();

  // From the environment, as systemd sets it for the service's main process. A $WATCHDOG_USEC that
  // is not a positive number, or a $WATCHDOG_PID of another process, is no watchdog.
  [[nodiscard]] static ServiceNotifier from_environment();

  [[nodiscard]] bool active() const noexcept { return !socket_.empty(); }
  [[nodiscard]] const std::string& socket() const noexcept { return socket_; }
  [[nodiscard]] std::int64_t watchdog_ns() const noexcept { return watchdog_ns_; }

  // Sends one message; false when it could not be sent, with why in error() ("cannot notify
  // systemd at PATH: ..."). A failure loses nothing but the message: the service runs on.
  bool send(std::string_view message);
  [[nodiscard]] const std::string& error() const noexcept { return error_; }

 private:
  std::string socket_;
  std::int64_t watchdog_ns_ = 0;
  int fd_ = -1;
  std::string error_;
};

// When the main thread pets the watchdog: every half interval, and only while the control thread
// still cycles (its count went up since the last pet). A control thread that hangs, or a process
// that gets no CPU, then misses the watchdog and systemd restarts the service (WatchdogSec=, with
// Restart=on-failure); a main thread that hangs misses it too.
class WatchdogPacer {
 public:
  explicit WatchdogPacer(std::int64_t watchdog_ns) noexcept : every_ns_(watchdog_ns / 2) {}
  // Whether to send WATCHDOG=1 now, given the control thread's cycles so far.
  [[nodiscard]] bool due(std::int64_t now_ns, std::uint64_t cycles) noexcept;
  // The last look found no progress for half an interval: no WATCHDOG=1 was sent.
  [[nodiscard]] bool stalled() const noexcept { return stalled_; }

 private:
  std::int64_t every_ns_;
  std::int64_t next_ns_ = 0;
  std::uint64_t cycles_ = 0;
  bool started_ = false;
  bool stalled_ = false;
};

}  // namespace archangel::drivers
