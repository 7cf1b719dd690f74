#include "app/hardware/udp_stylus.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "app/hardware/device_error.h"
#include "core/haptics/saturate_norm.h"

namespace teleop::app {
namespace {

// room for the longest valid datagram and more, so that an oversized one is seen as such
constexpr std::size_t kReceiveBufferBytes = 256;

// serial-number order (RFC 1982): a is after b when it is less than 2^31 steps ahead
bool SequenceAfter(std::uint32_t a, std::uint32_t b) {
  const std::uint32_t ahead = a - b;
  return ahead != 0 && ahead < (1u << 31);
}

std::string Endpoint(const UdpStylusConfig& config) {
  return config.address + ":" + std::to_string(config.port);
}

StylusSample ToSample(const StylusDatagram& d, double t_s) {
  StylusSample s;
  s.t_s = t_s;
  s.p_DS = Eigen::Vector3d(d.p_DS_m[0], d.p_DS_m[1], d.p_DS_m[2]);
  if (d.has_orientation) {
    const auto& q = d.q_DS_wxyz;
    s.R_DS = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  }
  s.has_joint_angles = d.has_joint_angles;
  if (d.has_joint_angles)
    s.theta_rad = Eigen::Vector3d(d.theta_rad[0], d.theta_rad[1], d.theta_rad[2]);
  s.clutch = d.clutch;
  s.button2 = d.button2;
  s.valid = true;
  return s;
}

}  // namespace

std::string UdpStylusConfig::Validate() const {
  in_addr parsed{};
  if (inet_pton(AF_INET, address.c_str(), &parsed) != 1) {
    return "address: expected an IPv4 address literal such as 127.0.0.1, got '" + address + "'";
  }
  if (port < 0 || port > 65535) {
    return "port: expected an integer in [0, 65535] (0: the OS picks), got " + std::to_string(port);
  }
  if (!(stale_after_s > 0.0 && stale_after_s <= 10.0)) {
    return "stale_after_s: expected a number in (0, 10] s";
  }
  const std::string spec_error = spec.Validate();
  if (!spec_error.empty()) return "spec: " + spec_error;
  return "";
}

UdpStylus::UdpStylus(const UdpStylusConfig& config)
    : config_(config), stale_after_s_(config.stale_after_s) {
  const std::string error = config.Validate();
  if (!error.empty()) throw std::invalid_argument("UdpStylusConfig: " + error);

  const std::string where = "UDP stylus " + Endpoint(config) + ": ";
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw DeviceError(where + "cannot create a socket: " + std::strerror(errno));
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(config.port));
  inet_pton(AF_INET, config.address.c_str(), &address.sin_addr);
  socklen_t length = sizeof(address);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0 ||
      ::getsockname(fd_, reinterpret_cast<sockaddr*>(&address), &length) != 0) {
    const int bind_error = errno;
    ::close(fd_);
    throw DeviceError(where + "cannot bind: " + std::strerror(bind_error) +
                      " (is another program on that port, or is the address not this host's?)");
  }
  port_ = ntohs(address.sin_port);
}

UdpStylus::~UdpStylus() { ::close(fd_); }

void UdpStylus::Drain(double t_s) noexcept {
  std::uint8_t buffer[kReceiveBufferBytes];
  for (int i = 0; i < kMaxDatagramsPerRead; ++i) {
    sockaddr_in from{};
    socklen_t from_length = sizeof(from);
    // MSG_TRUNC: the datagram's real length, even when it is longer than the buffer
    const ssize_t n = ::recvfrom(fd_, buffer, sizeof(buffer), MSG_DONTWAIT | MSG_TRUNC,
                                 reinterpret_cast<sockaddr*>(&from), &from_length);
    if (n < 0) {
      if (errno != EAGAIN && errno != EWOULDBLOCK) ++counters_.receive_errors;
      return;
    }
    ++counters_.received;
    StylusDatagram d;
    const DatagramError error = static_cast<std::size_t>(n) > sizeof(buffer)
                                    ? DatagramError::kWrongSize
                                    : DecodeStylusDatagram(buffer, static_cast<std::size_t>(n), &d);
    if (error != DatagramError::kOk) {
      ++counters_.malformed;
      last_malformed_ = error;
      continue;
    }
    // in order, or the first after a silence (a restarted sender counts from anywhere)
    if (Fresh(t_s) && !SequenceAfter(d.sequence, last_datagram_.sequence)) {
      ++counters_.out_of_order;
      continue;
    }
    ++counters_.accepted;
    last_datagram_ = d;
    sample_ = ToSample(d, t_s);
    has_sample_ = true;
    t_received_s_ = t_s;
    sender_address_ = from.sin_addr.s_addr;
    sender_port_ = from.sin_port;
  }
}

bool UdpStylus::Read(double t_s, StylusSample* out) noexcept {
  *out = StylusSample{};
  if (!std::isfinite(t_s)) return false;
  Drain(t_s);
  if (!has_sample_) {
    ++counters_.empty;
    return false;
  }
  if (!Fresh(t_s)) {
    ++counters_.stale;
    return false;
  }
  *out = sample_;
  return true;
}

void UdpStylus::WriteForce(double t_s, const Eigen::Vector3d& f_D) noexcept {
  f_D_ = f_D.allFinite() ? f_D : Eigen::Vector3d::Zero();
  SaturateNorm(config_.spec.max_force_n, &f_D_);
  if (!has_sample_) return;  // nobody to answer yet
  if (!std::isfinite(t_s)) {
    ++counters_.send_errors;  // the peer would reject the datagram
    return;
  }

  ForceDatagram d;
  d.sequence = force_sequence_;
  d.answers = last_datagram_.sequence;
  d.t_s = t_s;
  d.f_D_n = {f_D_.x(), f_D_.y(), f_D_.z()};
  std::uint8_t buffer[kForceDatagramBytes];
  const std::size_t bytes = EncodeForceDatagram(d, buffer, sizeof(buffer));
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_addr.s_addr = sender_address_;
  to.sin_port = sender_port_;
  const ssize_t sent = ::sendto(fd_, buffer, bytes, MSG_DONTWAIT | MSG_NOSIGNAL,
                                reinterpret_cast<const sockaddr*>(&to), sizeof(to));
  ++force_sequence_;
  if (sent == static_cast<ssize_t>(bytes)) {
    ++counters_.forces_sent;
  } else {
    ++counters_.send_errors;
  }
}

}  // namespace teleop::app
