#pragma once
/// A UDP socket for tests, a receiver and a peer: bound on 127.0.0.1 at a port the OS picks
/// (loopback only, as this workplace requires), with a receive timeout instead of sleeps.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <string>
#include <system_error>
#include <vector>

namespace teleop::testing {

// A UDP socket bound on 127.0.0.1 at a port the OS picks; Receive waits at most 2 s.
class Receiver {
 public:
  Receiver() {
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw std::system_error(errno, std::generic_category(), "receiver socket");
    sockaddr_in address = Loopback(0);
    socklen_t length = sizeof(address);
    timeval timeout{2, 0};
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&address), sizeof(address)) != 0 ||
        ::getsockname(fd_, reinterpret_cast<sockaddr*>(&address), &length) != 0 ||
        ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof(timeout)) != 0) {
      const int error = errno;
      ::close(fd_);
      throw std::system_error(error, std::generic_category(), "receiver bind");
    }
    port_ = ntohs(address.sin_port);
  }
  ~Receiver() { ::close(fd_); }
  Receiver(const Receiver&) = delete;
  Receiver& operator=(const Receiver&) = delete;

  std::string url() const { return "udp://127.0.0.1:" + std::to_string(port_); }

  int port() const { return port_; }

  /// The next datagram's text, or "<nothing>" after the timeout.
  std::string Receive() {
    std::vector<char> buffer(65536);
    const ssize_t n = ::recv(fd_, buffer.data(), buffer.size(), 0);
    if (n < 0) return "<nothing>";
    return std::string(buffer.data(), static_cast<std::size_t>(n));
  }

  /// The next datagram's bytes (at most `capacity`): its size, or -1 after the timeout (or at
  /// once with MSG_DONTWAIT when nothing is waiting).
  long ReceiveBytes(void* buffer, std::size_t capacity, int flags = 0) const {
    return ::recv(fd_, buffer, capacity, flags);
  }

  /// Each receive waits at most this long from now on.
  void SetReceiveTimeout(long microseconds) const {
    const timeval timeout{microseconds / 1000000, microseconds % 1000000};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof(timeout));
  }

  /// Sends one datagram to 127.0.0.1:port; true if all of it went.
  bool SendTo(int port, const void* bytes, std::size_t n) const {
    const sockaddr_in to = Loopback(port);
    return ::sendto(fd_, bytes, n, 0, reinterpret_cast<const sockaddr*>(&to), sizeof(to)) ==
           static_cast<ssize_t>(n);
  }

  static sockaddr_in Loopback(int port) {
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    address.sin_port = htons(static_cast<std::uint16_t>(port));
    return address;
  }

 private:
  int fd_{-1};
  int port_{0};
};

}  // namespace teleop::testing
