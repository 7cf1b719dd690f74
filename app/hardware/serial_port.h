#pragma once
/// SerialPort: a POSIX serial device (a USB adapter such as the U2D2, or a pseudo-terminal) in
/// raw mode, 8 data bits, no parity, one stop bit, no flow control, at a standard baud rate
/// (1 Mbps by default, the ViperX bus speed: Baud Rate 3 in Interbotix vx300s.yaml).
///
/// Opening throws DeviceError naming the path. WriteAll, Read and FlushInput are noexcept, do not
/// allocate, and wait at most the time they are given (poll), so a transaction on the real-time
/// path is bounded. On a USB serial adapter the driver's low-latency flag is requested (the FTDI
/// latency timer otherwise holds replies for up to 16 ms); a device that does not support it, such
/// as a pseudo-terminal, is used as it is.

#include <cstddef>
#include <cstdint>
#include <string>

namespace teleop::app {

class SerialPort {
 public:
  /// Opens `path` read-write, raw 8N1 at `baud` [bit/s]. Throws DeviceError naming the path when
  /// it is missing, is not a terminal or refuses the settings, and std::invalid_argument for a
  /// baud rate that IsSupportedBaud rejects.
  explicit SerialPort(const std::string& path, int baud = 1000000);
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  /// Writes all n bytes, waiting at most timeout_s [s] for room. False on an error or timeout;
  /// errno_value() then says why (ETIMEDOUT for the timeout).
  bool WriteAll(const std::uint8_t* bytes, std::size_t n, double timeout_s) noexcept;

  /// Waits at most timeout_s [s] for input, then reads what is there, up to `capacity` bytes.
  /// Returns the number read: 0 on timeout, −1 on an error (see errno_value()).
  long Read(std::uint8_t* out, std::size_t capacity, double timeout_s) noexcept;

  /// Discards input received but not yet read.
  void FlushInput() noexcept;

  const std::string& path() const { return path_; }
  int baud() const { return baud_; }
  /// errno of the last failed call (0 if none failed).
  int errno_value() const { return errno_; }

  /// True for the rates the port can be set to: 9600, 19200, 38400, 57600, 115200, 230400,
  /// 460800, 500000, 576000, 921600, 1000000, 2000000, 3000000, 4000000.
  static bool IsSupportedBaud(int baud);
  /// The list above, for messages.
  static const char* SupportedBauds();

 private:
  std::string path_;
  int baud_;
  int fd_{-1};
  int errno_{0};
};

}  // namespace teleop::app
