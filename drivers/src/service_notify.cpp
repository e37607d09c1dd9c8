#include "archangel/drivers/service_notify.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <utility>

namespace archangel::drivers {

namespace {

// A positive decimal number, all of `text`; 0 otherwise.
std::int64_t positive(const char* text) {
  if (text == nullptr) return 0;
  const std::string_view s(text);
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc{} && end == s.data() + s.size() && v > 0 ? v : 0;
}

}  // namespace

ServiceNotifier::ServiceNotifier(std::string socket, std::int64_t watchdog_ns)
    : socket_(std::move(socket)), watchdog_ns_(watchdog_ns > 0 ? watchdog_ns : 0) {}

ServiceNotifier::ServiceNotifier(ServiceNotifier&& other) noexcept
    : socket_(std::move(other.socket_)),
      watchdog_ns_(other.watchdog_ns_),
      fd_(std::exchange(other.fd_, -1)),
      error_(std::move(other.error_)) {
  other.socket_.clear();
}

ServiceNotifier::~ServiceNotifier() {
  if (fd_ >= 0) ::close(fd_);
}

ServiceNotifier ServiceNotifier::from_environment() {
  const char* socket = std::getenv("NOTIFY_SOCKET");
  std::int64_t watchdog_us = positive(std::getenv("WATCHDOG_USEC"));
  if (const char* pid = std::getenv("WATCHDOG_PID"); pid != nullptr && positive(pid) != ::getpid()) watchdog_us = 0;
  // No overflow: systemd's largest interval is far below 2^63 ns.
  return {socket != nullptr ? std::string(socket) : std::string(),
          watchdog_us < INT64_MAX / 1000 ? watchdog_us * 1000 : 0};
}

bool ServiceNotifier::send(std::string_view message) {
  if (socket_.empty()) return true;
  const auto fail = [&](const std::string& what) {
    error_ = "cannot notify systemd at " + socket_ + ": " + what;
    return false;
  };
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (socket_.size() >= sizeof addr.sun_path || (socket_[0] != '/' && socket_[0] != '@')) {
    return fail("not a socket path (an absolute path or @name of at most " + std::to_string(sizeof addr.sun_path - 1) +
                " bytes)");
  }
  std::memcpy(addr.sun_path, socket_.data(), socket_.size());
  if (socket_[0] == '@') addr.sun_path[0] = '\0';  // the abstract namespace: no trailing NUL counts
  const auto len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + socket_.size() + (socket_[0] == '/' ? 1 : 0));
  if (fd_ < 0) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    if (fd_ < 0) return fail(std::strerror(errno));
  }
  // Non-blocking: a systemd that does not read (it always does) costs a lost message, never a stall.
  const ssize_t n = ::sendto(fd_, message.data(), message.size(), MSG_NOSIGNAL,
                             reinterpret_cast<const sockaddr*>(&addr), len);
  if (n < 0) return fail(std::strerror(errno));
  if (static_cast<std::size_t>(n) != message.size()) return fail("the message was cut");
  error_.clear();
  return true;
}

bool WatchdogPacer::due(std::int64_t now_ns, std::uint64_t cycles) noexcept {
  if (every_ns_ <= 0) return false;
  if (!started_) {
    started_ = true;
    cycles_ = cycles;
    next_ns_ = now_ns + every_ns_;
    return false;
  }
  if (now_ns < next_ns_) return false;
  next_ns_ = now_ns + every_ns_;
  const bool cycled = cycles != cycles_;
  cycles_ = cycles;
  stalled_ = !cycled;
  return cycled;
}

}  // namespace archangel::drivers
