#pragma once
/// Live telemetry, the replacement of rqt_plot: the per-tick log row sent as one JSON object per
/// UDP datagram, in the form PlotJuggler's "UDP Server" streamer with its JSON parser reads.
///
/// The '/'-separated column names become nested objects and the column `t` becomes the top-level
/// "timestamp" (seconds, for PlotJuggler's "use field as timestamp" option):
///
///   columns t, stylus/x, stylus/y, q/waist, feedback/x, feedback_raw/x, feedback/saturated
///   {"timestamp":1.25,"stylus":{"x":0.1,"y":-0.02},"q":{"waist":0.5},
///    "feedback":{"x":0.3,"saturated":0},"feedback_raw":{"x":null}}
///
/// Members of a group stay together in the order of their first column, wherever the group's
/// columns sit in the row. Numbers are printed in the shortest form that reads back to the same
/// double; non-finite numbers become null (PlotJuggler skips them: a gap in the plot).
///
/// Send never blocks and never allocates: the output buffer is sized at construction for the
/// longest possible datagram, the socket is non-blocking and connected, and every failure to send
/// (no receiver, a full socket buffer, any error) counts as a dropped datagram.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace teleop::app {

class UdpTelemetry {
 public:
  /// Largest UDP payload over IPv4 (65535 - 8 byte UDP header - 20 byte IP header).
  static constexpr std::size_t kMaxDatagramBytes = 65507;

  /// `url` is "udp://A.B.C.D:PORT" (an IPv4 literal, port 1-65535; the usual one is
  /// "udp://127.0.0.1:9870", PlotJuggler's default). `columns` are the row's names in order
  /// ('/'-separated groups, no empty parts, no name both a value and a group, `t` and
  /// "timestamp" not both). One datagram goes out every `every_n` >= 1 calls of Send, starting
  /// with the first. Throws std::invalid_argument naming the URL (or column) and what was
  /// expected, including a worst-case datagram above kMaxDatagramBytes; std::system_error if the
  /// socket cannot be created or connected.
  UdpTelemetry(const std::string& url, std::vector<std::string> columns, int every_n = 1);
  ~UdpTelemetry();

  UdpTelemetry(const UdpTelemetry&) = delete;
  UdpTelemetry& operator=(const UdpTelemetry&) = delete;

  /// `row` holds num_columns() values in column order. Formats and sends one datagram on every
  /// every_n-th call (MSG_DONTWAIT); never blocks, allocates or throws. A refused, full or
  /// failed send is counted in dropped().
  void Send(const double* row) noexcept;

  /// Datagrams handed to the kernel whole / not sent.
  std::uint64_t sent() const { return sent_; }
  std::uint64_t dropped() const { return dropped_; }
  /// errno of the most recent dropped datagram (e.g. ECONNREFUSED when nobody listens), 0 if none.
  int last_error() const { return last_error_; }

  const std::string& url() const { return url_; }
  std::size_t num_columns() const { return order_.size(); }
  int every_n() const { return every_n_; }
  /// Bytes of the longest datagram these columns can produce (every number at its longest).
  std::size_t max_datagram_bytes() const { return buffer_.size(); }

 private:
  // writes the JSON text of `row` into buffer_; returns its length
  std::size_t Format(const double* row) noexcept;

  std::string url_;
  int every_n_;
  // the JSON text without its numbers: literal_[fragment_end_[k-1], fragment_end_[k]) precedes
  // the k-th number, which is row[order_[k]]; the tail after the last number closes the objects
  std::string literal_;
  std::vector<std::size_t> fragment_end_;
  std::vector<std::size_t> order_;
  std::vector<char> buffer_;
  int fd_{-1};
  std::uint64_t calls_{0};
  std::uint64_t sent_{0};
  std::uint64_t dropped_{0};
  int last_error_{0};
};

}  // namespace teleop::app
