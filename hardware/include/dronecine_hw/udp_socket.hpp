#pragma once
// A non-blocking IPv4 UDP socket that closes itself. Errors are std::runtime_error naming
// the address and errno text; a receive with nothing waiting is not an error.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace dronecine::hw {

struct Endpoint {
  std::string host = "127.0.0.1";  // dotted IPv4
  uint16_t port = 0;
  std::string str() const { return host + ":" + std::to_string(port); }
  bool operator==(const Endpoint&) const = default;
};

struct Datagram {
  std::vector<uint8_t> bytes;
  Endpoint from;
};

class UdpSocket {
 public:
  // Binds to host:port; port 0 picks a free one (see local_port()).
  explicit UdpSocket(const Endpoint& bind_to);
  ~UdpSocket();
  UdpSocket(UdpSocket&& other) noexcept;
  UdpSocket& operator=(UdpSocket&& other) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  uint16_t local_port() const { return local_port_; }
  // Returns false if the kernel refused (buffer full, unreachable); throws on a bad address.
  bool send_to(const Endpoint& to, const void* data, std::size_t size);
  bool send_to(const Endpoint& to, const std::string& text) { return send_to(to, text.data(), text.size()); }
  bool send_to(const Endpoint& to, const std::vector<uint8_t>& b) { return send_to(to, b.data(), b.size()); }
  // One waiting datagram, or nullopt if none (never blocks).
  std::optional<Datagram> receive();

 private:
  int fd_ = -1;
  uint16_t local_port_ = 0;
};

// Parses "a.b.c.d" (throws std::invalid_argument naming the text otherwise).
uint32_t parse_ipv4(const std::string& host);

}  // namespace dronecine::hw
