#pragma once
/// UdpStylus: a haptic master on the other end of a UDP socket, e.g. a Touch on another machine,
/// a script or a phone. The peer sends stylus datagrams and gets force datagrams back
/// (app/hardware/udp_stylus_datagram.h has the byte layout).
///
/// Read(t_s) drains every pending datagram and keeps the newest valid one. Nothing from the
/// network is trusted: a datagram that does not decode is counted as malformed, one whose sequence
/// is not after the last accepted one (serial-number order, so 2^32 − 1 → 0 is forward) as out of
/// order, and both are dropped. Age is judged by when a datagram was drained, in the caller's clock
/// (the t_s of that Read), never by the sender's timestamp: a sample drained more than
/// stale_after_s before t_s is stale, and Read then returns false. After a stale spell the next
/// valid datagram is accepted whatever its sequence, so a sender that restarts from 0 is heard.
///
/// WriteForce sends one force datagram (the force clamped to spec.max_force_n, non-finite input
/// as zero) to the address the last accepted datagram came from; before any, it sends nothing.
/// The socket is non-blocking: Read, WriteForce never block, allocate or throw; every failure is
/// a counter. The sample's t_s is its drain time (the caller's clock), its R_DS the normalised
/// quaternion (identity when none was sent).

#include <cstdint>
#include <string>

#include "app/hardware/udp_stylus_datagram.h"
#include "core/haptics/haptic_device.h"

namespace teleop::app {

struct UdpStylusConfig {
  std::string address{"127.0.0.1"};  ///< IPv4 literal of a local interface to bind, or 0.0.0.0
  int port{9871};                    ///< UDP port to bind, 1–65535; 0 lets the OS pick one
  double stale_after_s{0.05};        ///< a sample older than this is not used, in (0, 10] s
  HapticDeviceSpec spec;             ///< spec.max_force_n caps the force sent back

  /// Empty if valid, otherwise the field that is wrong and the expected range.
  std::string Validate() const;
};

/// What happened on the socket so far. received = accepted + malformed + out_of_order.
struct UdpStylusCounters {
  std::uint64_t received{0};        ///< datagrams read from the socket
  std::uint64_t accepted{0};        ///< decoded and in order (the newest of a drain is used)
  std::uint64_t malformed{0};       ///< did not decode (wrong size, magic, version, flags, numbers)
  std::uint64_t out_of_order{0};    ///< sequence not after the last accepted one
  std::uint64_t stale{0};           ///< Read calls whose newest sample was too old
  std::uint64_t empty{0};           ///< Read calls before any datagram was accepted
  std::uint64_t receive_errors{0};  ///< recvfrom failures other than "nothing pending"
  std::uint64_t forces_sent{0};     ///< force datagrams handed to the kernel whole
  std::uint64_t send_errors{0};     ///< force datagrams that could not be sent
};

class UdpStylus final : public HapticDevice {
 public:
  /// At most this many datagrams are drained per Read, so a flood cannot hold a tick; the rest
  /// wait for the next one.
  static constexpr int kMaxDatagramsPerRead = 4096;

  /// Binds a non-blocking UDP socket on config.address:config.port. Throws std::invalid_argument
  /// if config.Validate() fails, DeviceError naming address:port if the socket cannot be bound
  /// (port in use, an address that is not local).
  explicit UdpStylus(const UdpStylusConfig& config);
  ~UdpStylus() override;

  bool Read(double t_s, StylusSample* out) noexcept override;
  void WriteForce(double t_s, const Eigen::Vector3d& f_D) noexcept override;
  HapticDeviceSpec spec() const override { return config_.spec; }

  const UdpStylusCounters& counters() const { return counters_; }
  /// The port actually bound (the OS's choice when config.port is 0).
  int port() const { return port_; }
  /// Why the most recent malformed datagram was rejected (kOk if none was).
  DatagramError last_malformed() const { return last_malformed_; }
  /// The newest accepted stylus datagram as sent (sequence, sender's timestamp, ...).
  const StylusDatagram& last_datagram() const { return last_datagram_; }
  /// The last force written, after clamping [N].
  const Eigen::Vector3d& force_D() const { return f_D_; }

 private:
  // reads every pending datagram, accepting the in-order valid ones, at caller time t_s
  void Drain(double t_s) noexcept;
  bool Fresh(double t_s) const { return has_sample_ && t_s - t_received_s_ <= stale_after_s_; }

  UdpStylusConfig config_;
  double stale_after_s_;
  int fd_{-1};
  int port_{0};
  UdpStylusCounters counters_;
  DatagramError last_malformed_{DatagramError::kOk};
  StylusDatagram last_datagram_;
  StylusSample sample_;
  bool has_sample_{false};
  double t_received_s_{0.0};
  // where the newest accepted datagram came from, in network byte order
  std::uint32_t sender_address_{0};
  std::uint16_t sender_port_{0};
  std::uint32_t force_sequence_{0};
  Eigen::Vector3d f_D_{Eigen::Vector3d::Zero()};
};

}  // namespace teleop::app
