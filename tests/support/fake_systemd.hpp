#pragma once
// A bound AF_UNIX datagram socket standing in for systemd's notification socket ($NOTIFY_SOCKET):
// `name` a path (removed again at the end) or "@name" in the abstract namespace.
#include <sys/socket.h>
#include <sys/time.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstddef>
#include <cstring>
#include <string>

namespace archangel::test {

class FakeSystemd {
 public:
  // `wait_ms`: how long next() waits for a datagram.
  explicit FakeSystemd(std::string name, int wait_ms = 1000) : name_(std::move(name)) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    if (name_.empty() || name_.size() >= sizeof addr.sun_path) return;
    std::memcpy(addr.sun_path, name_.data(), name_.size());
    if (name_[0] == '@') addr.sun_path[0] = '\0';
    const auto len =
        static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + name_.size() + (name_[0] == '/' ? 1 : 0));
    bound_ = ::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), len) == 0;
    timeval tv{wait_ms / 1000, (wait_ms % 1000) * 1000};
    (void)::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  }
  FakeSystemd(const FakeSystemd&) = delete;
  FakeSystemd& operator=(const FakeSystemd&) = delete;
  ~FakeSystemd() {
    ::close(fd_);
    if (bound_ && name_[0] == '/') ::unlink(name_.c_str());
  }
  [[nodiscard]] bool bound() const { return bound_; }
  // The next datagram, "" when none came within its wait.
  std::string next() {
    char buf[4096];
    const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
  }

 private:
  std::string name_;
  int fd_ = -1;
  bool bound_ = false;
};

}  // namespace archangel::test
