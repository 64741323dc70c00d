#include "dronecine_hw/udp_socket.hpp"

#include <arpa/inet.h>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <netinet/in.h>
#include <stdexcept>
#include <sys/socket.h>
#include <unistd.h>

namespace dronecine::hw {

namespace {

// Navdata is at most 4 KiB and AT datagrams 1 KiB; anything longer is truncated and rejected.
constexpr std::size_t kReceiveBuffer = 8192;

sockaddr_in to_sockaddr(const Endpoint& e) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(e.port);
  a.sin_addr.s_addr = parse_ipv4(e.host);
  return a;
}

std::runtime_error sys_error(const std::string& what) { return std::runtime_error(what + ": " + std::strerror(errno)); }

}  // namespace

uint32_t parse_ipv4(const std::string& host) {
  in_addr a{};
  if (inet_pton(AF_INET, host.c_str(), &a) != 1)
    throw std::invalid_argument("'" + host + "' is not a dotted IPv4 address");
  return a.s_addr;
}

UdpSocket::UdpSocket(const Endpoint& bind_to) {
  const sockaddr_in addr = to_sockaddr(bind_to);
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw sys_error("socket() for " + bind_to.str());
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    auto err = sys_error("cannot bind UDP " + bind_to.str());
    ::close(fd_);
    fd_ = -1;
    throw err;
  }
  sockaddr_in bound{};
  socklen_t len = sizeof bound;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&bound), &len);
  local_port_ = ntohs(bound.sin_port);
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

UdpSocket::UdpSocket(UdpSocket&& other) noexcept : fd_(other.fd_), local_port_(other.local_port_) { other.fd_ = -1; }

UdpSocket& UdpSocket::operator=(UdpSocket&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    local_port_ = other.local_port_;
    other.fd_ = -1;
  }
  return *this;
}

bool UdpSocket::send_to(const Endpoint& to, const void* data, std::size_t size) {
  const sockaddr_in addr = to_sockaddr(to);
  const ssize_t n = ::sendto(fd_, data, size, MSG_NOSIGNAL, reinterpret_cast<const sockaddr*>(&addr), sizeof addr);
  return n == static_cast<ssize_t>(size);
}

std::optional<Datagram> UdpSocket::receive() {
  uint8_t buf[kReceiveBuffer];
  sockaddr_in from{};
  socklen_t len = sizeof from;
  // A pending ICMP error (peer not listening yet) shows up as ECONNREFUSED once; retry a
  // bounded number of times so it does not mask a datagram that is waiting behind it.
  for (int attempt = 0; attempt < 4; ++attempt) {
    const ssize_t n = ::recvfrom(fd_, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&from), &len);
    if (n >= 0) {
      Datagram d;
      d.bytes.assign(buf, buf + n);
      char text[INET_ADDRSTRLEN] = {};
      ::inet_ntop(AF_INET, &from.sin_addr, text, sizeof text);
      d.from = Endpoint{text, ntohs(from.sin_port)};
      return d;
    }
    if (errno == EAGAIN || errno == EWOULDBLOCK) return std::nullopt;
    if (errno != ECONNREFUSED && errno != EINTR) throw sys_error("recvfrom on UDP port " + std::to_string(local_port_));
  }
  return std::nullopt;
}

}  // namespace dronecine::hw
