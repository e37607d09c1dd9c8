#include "archangel/drivers/udp.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <archangel/rt/posix.hpp>

namespace archangel::drivers {

namespace {

in_addr ipv4_or_throw(const std::string& s, const char* what) {
  in_addr a{};
  if (inet_pton(AF_INET, s.c_str(), &a) != 1) {
    throw std::runtime_error(std::string(what) + " '" + s + "' is not an IPv4 address (expected a.b.c.d)");
  }
  return a;
}

// A datagram waiting on `fd`, if there is one (never waits). MSG_TRUNC: the return value is the
// datagram's real length, so an oversized one is recognised.
UdpReceiver::Datagram datagram_now(int fd, void* buffer, std::size_t capacity) noexcept {
  UdpReceiver::Datagram d;
  sockaddr_in from{};
  socklen_t from_size = sizeof from;
  const ssize_t n = rt::retry_eintr([&] {
    from_size = sizeof from;
    return ::recvfrom(fd, buffer, capacity, MSG_TRUNC | MSG_DONTWAIT, reinterpret_cast<sockaddr*>(&from), &from_size);
  });
  if (n < 0) return d;
  d.ready = true;
  if (from_size >= sizeof from && from.sin_family == AF_INET) {
    d.from = ntohl(from.sin_addr.s_addr);
    d.from_port = ntohs(from.sin_port);
  }
  d.truncated = static_cast<std::size_t>(n) > capacity;
  d.size = d.truncated ? capacity : static_cast<std::size_t>(n);
  return d;
}

}  // namespace

std::string ipv4_text(std::uint32_t address) {
  return std::to_string(address >> 24) + "." + std::to_string((address >> 16) & 0xff) + "." +
         std::to_string((address >> 8) & 0xff) + "." + std::to_string(address & 0xff);
}

bool parse_ipv4(const std::string& text, std::uint32_t& address) {
  in_addr a{};
  if (inet_pton(AF_INET, text.c_str(), &a) != 1) return false;
  address = ntohl(a.s_addr);
  return true;
}

bool is_multicast(const std::string& ipv4) {
  in_addr a{};
  if (inet_pton(AF_INET, ipv4.c_str(), &a) != 1) return false;
  return IN_MULTICAST(ntohl(a.s_addr));
}

UdpReceiver::UdpReceiver(const UdpEndpoint& at) : at_(at) {
  const in_addr group = ipv4_or_throw(at.address, "UDP address");
  const bool multicast = IN_MULTICAST(ntohl(group.s_addr));
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(rt::errno_message("cannot open a UDP socket", errno));
  const int one = 1;
  ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);  // several listeners on a multicast port
  const int rcvbuf = 1 << 20;  // a burst of 4 cameras x a few frames must not overflow it
  ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  sockaddr_in bind_to{};
  bind_to.sin_family = AF_INET;
  bind_to.sin_port = htons(at.port);
  bind_to.sin_addr = group;  // unicast: that address; a group binds to itself, so only its traffic arrives
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&bind_to), sizeof bind_to) != 0) {
    const int err = errno;
    ::close(fd_);
    std::string why = rt::errno_message("cannot listen on UDP " + at.address + ":" + std::to_string(at.port), err);
    if (err == EADDRINUSE) {
      why += " (another process has the port without sharing it: `ss -ulpn 'sport = :" + std::to_string(at.port) +
             "'` names it)";
    }
    throw std::runtime_error(why);
  }
  if (multicast) {
    ip_mreq mreq{};
    mreq.imr_multiaddr = group;
    mreq.imr_interface = ipv4_or_throw(at.interface, "multicast interface");
    if (::setsockopt(fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &mreq, sizeof mreq) != 0) {
      const int err = errno;
      ::close(fd_);
      const bool any = at.interface.empty() || at.interface == "0.0.0.0";
      throw std::runtime_error(rt::errno_message(
          "cannot join multicast group " + at.address + " on interface " + at.interface +
              (any ? std::string(" (is there a route for multicast? <vision interface=\"...\"> names the NIC by its "
                                 "address)")
                   : " (is it the address of one of this machine's network interfaces? `ip -4 addr` lists them)"),
          err));
    }
  }
  sockaddr_in bound{};
  socklen_t len = sizeof bound;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&bound), &len);
  port_ = ntohs(bound.sin_port);
}

UdpReceiver::~UdpReceiver() {
  if (fd_ >= 0) ::close(fd_);
}

UdpReceiver::Datagram UdpReceiver::receive(void* buffer, std::size_t capacity, int timeout_ms) noexcept {
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, timeout_ms) <= 0) return {};
  return datagram_now(fd_, buffer, capacity);
}

bool UdpReceiver::reply(const Datagram& to, const void* data, std::size_t size) noexcept {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(to.from_port);
  a.sin_addr.s_addr = htonl(to.from);
  return ::sendto(fd_, data, size, MSG_DONTWAIT | MSG_NOSIGNAL, reinterpret_cast<const sockaddr*>(&a), sizeof a) ==
         static_cast<ssize_t>(size);
}

std::string UdpReceiver::describe() const {
  return "UDP " + at_.address + ":" + std::to_string(port_) + (is_multicast(at_.address) ? " (multicast)" : "");
}

UdpSender::UdpSender(const UdpEndpoint& to) : to_(to) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(to.port);
  a.sin_addr = ipv4_or_throw(to.address, "UDP address");
  static_assert(sizeof a <= sizeof addr_);
  std::memcpy(addr_, &a, sizeof a);
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(rt::errno_message("cannot open a UDP socket", errno));
  if (IN_MULTICAST(ntohl(a.sin_addr.s_addr))) {
    const unsigned char ttl = 1;  // stay on the local network, as grSim does
    ::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl);
  }
  if (to.interface != "0.0.0.0" && !to.interface.empty()) {
    sockaddr_in local{};
    local.sin_family = AF_INET;
    local.sin_addr = ipv4_or_throw(to.interface, "local address");
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
      const int err = errno;
      ::close(fd_);
      throw std::runtime_error(rt::errno_message("cannot send from " + to.interface, err));
    }
  }
}

UdpSender::~UdpSender() {
  if (fd_ >= 0) ::close(fd_);
}

bool UdpSender::send(const void* data, std::size_t size) noexcept {
  const ssize_t n = rt::retry_eintr([&] {
    return ::sendto(fd_, data, size, MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(addr_), sizeof(sockaddr_in));
  });
  return n == static_cast<ssize_t>(size);
}

UdpReceiver::Datagram UdpSender::receive_now(void* buffer, std::size_t capacity) noexcept {
  return datagram_now(fd_, buffer, capacity);
}

std::uint32_t UdpSender::to_address() const noexcept {
  sockaddr_in a{};
  std::memcpy(&a, addr_, sizeof a);
  return ntohl(a.sin_addr.s_addr);
}

std::string UdpSender::describe() const { return "UDP to " + to_.address + ":" + std::to_string(to_.port); }

}  // namespace archangel::drivers
