#pragma once
// UDP sockets for the vision receiver (unicast or multicast) and for senders (grSim commands,
// scripted scenes in tests). Start-up errors throw std::runtime_error naming the address and the
// system's reason; receiving and sending return a status and never throw.
#include <cstddef>
#include <cstdint>
#include <string>

namespace archangel::drivers {

struct UdpEndpoint {
  std::string address = "127.0.0.1";  // IPv4; a multicast group (224.0.0.0/4) for receivers
  std::uint16_t port = 0;
  // Receivers of a multicast group: the interface to join on (its IPv4 address). Senders: the
  // local address to send from (0.0.0.0: the one the route gives).
  std::string interface = "0.0.0.0";
};

[[nodiscard]] bool is_multicast(const std::string& ipv4);
// An IPv4 address (host byte order) as a.b.c.d.
[[nodiscard]] std::string ipv4_text(std::uint32_t address);
// a.b.c.d in host byte order; false when `text` is not one.
[[nodiscard]] bool parse_ipv4(const std::string& text, std::uint32_t& address);

class UdpReceiver {
 public:
  // Binds to the endpoint's port (joining its multicast group when it is one). Throws.
  explicit UdpReceiver(const UdpEndpoint& at);
  UdpReceiver(const UdpReceiver&) = delete;
  UdpReceiver& operator=(const UdpReceiver&) = delete;
  ~UdpReceiver();

  struct Datagram {
    std::size_t size = 0;    // bytes stored in the buffer
    bool truncated = false;  // the datagram was larger than the buffer (the rest is lost)
    bool ready = false;      // false: timeout (or interrupted) with nothing received
    std::uint32_t from = 0;  // the sender's IPv4 address, host byte order
    std::uint16_t from_port = 0;
  };
  // Waits up to `timeout_ms` for one datagram.
  [[nodiscard]] Datagram receive(void* buffer, std::size_t capacity, int timeout_ms) noexcept;
  // Sends a datagram back to where `to` came from, from this socket's port (as a simulator answers:
  // the asker takes answers only from the address and port it sends to). False when refused.
  [[nodiscard]] bool reply(const Datagram& to, const void* data, std::size_t size) noexcept;
  [[nodiscard]] std::uint16_t port() const noexcept { return port_; }  // the bound port (useful with port 0)
  [[nodiscard]] std::string describe() const;

 private:
  int fd_ = -1;
  std::uint16_t port_ = 0;
  UdpEndpoint at_;
};

class UdpSender {
 public:
  // A socket that sends to `to` (from `to.interface` when that is not 0.0.0.0). Throws when an
  // address is not an IPv4 address or the local one cannot be bound.
  explicit UdpSender(const UdpEndpoint& to);
  UdpSender(const UdpSender&) = delete;
  UdpSender& operator=(const UdpSender&) = delete;
  ~UdpSender();
  // One datagram; false when the system refused it (errno kept for the caller's counters).
  [[nodiscard]] bool send(const void* data, std::size_t size) noexcept;
  // A datagram sent back to this socket (to the address and port it sends from), if one is there
  // now: never waits. Anyone may send one: `from` and `from_port` say who did.
  [[nodiscard]] UdpReceiver::Datagram receive_now(void* buffer, std::size_t capacity) noexcept;
  // The address and port it sends to (host byte order).
  [[nodiscard]] std::uint32_t to_address() const noexcept;
  [[nodiscard]] std::uint16_t to_port() const noexcept { return to_.port; }
  [[nodiscard]] std::string describe() const;

 private:
  int fd_ = -1;
  UdpEndpoint to_;
  unsigned char addr_[16] = {};  // sockaddr_in
};

}  // namespace archangel::drivers
