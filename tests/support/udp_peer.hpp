#pragma once
// A UDP peer on 127.0.0.1 that answers the sender of what it receives from the port it was sent
// to, as a simulator answers commands on its robot-control port (tests only ever use 127.0.0.1).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace archangel::test {

class UdpPeer {
 public:
  // On a free port of 127.0.0.1, or on `port` (throws when it is taken).
  explicit UdpPeer(std::uint16_t port = 0) {
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw std::runtime_error("UdpPeer: no socket");
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t n = sizeof a;
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0 ||
        ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &n) != 0) {
      ::close(fd_);
      throw std::runtime_error("UdpPeer: cannot bind 127.0.0.1");
    }
    port_ = ntohs(a.sin_port);
  }
  UdpPeer(const UdpPeer&) = delete;
  UdpPeer& operator=(const UdpPeer&) = delete;
  ~UdpPeer() { ::close(fd_); }

  [[nodiscard]] std::uint16_t port() const noexcept { return port_; }
  // The next datagram within `timeout_ms`; its sender is the one answer() answers.
  std::optional<std::string> receive(int timeout_ms) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return std::nullopt;
    char buf[4096];
    socklen_t n = sizeof from_;
    const ssize_t got = ::recvfrom(fd_, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&from_), &n);
    if (got < 0) return std::nullopt;
    return std::string(buf, static_cast<std::size_t>(got));
  }
  // To the sender of the last datagram received, from this peer's port.
  void answer(const std::string& bytes) {
    (void)::sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&from_), sizeof from_);
  }
  // To 127.0.0.1:`port`, from this peer's port.
  void send_to(std::uint16_t port, std::string_view bytes) {
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(port);
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    (void)::sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  }
  // The port the last datagram came from.
  [[nodiscard]] std::uint16_t from_port() const noexcept { return ntohs(from_.sin_port); }

 private:
  int fd_ = -1;
  std::uint16_t port_ = 0;
  sockaddr_in from_{};
};

// A free port of 127.0.0.1 whose next port is free too (a served simulator takes a port per team).
inline std::uint16_t free_port_pair() {
  for (int tries = 0; tries < 100; ++tries) {
    const std::uint16_t port = UdpPeer().port();
    if (port == 65535) continue;
    try {
      const UdpPeer next(static_cast<std::uint16_t>(port + 1));
      return port;
    } catch (const std::runtime_error&) {
    }
  }
  throw std::runtime_error("free_port_pair: no two free ports side by side");
}

}  // namespace archangel::test
