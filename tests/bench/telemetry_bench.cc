// One UdpTelemetry::Send of the full log.csv row (TickLog's columns on the shipped URDF): JSON
// formatting plus one non-blocking send on loopback. Three destinations: a bound socket that never
// reads (the kernel queues, then discards, as with a slow plotter), a closed port (nobody
// listening: ICMP refusals, counted as drops), and a listener with every_n = 10 (the cost per
// call when decimating 1 kHz to 100 Hz).
#include <arpa/inet.h>
#include <benchmark/benchmark.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/model/source_tree.h"
#include "app/model/urdf_chain_loader.h"
#include "app/report/udp_telemetry.h"
#include "app/run/tick_log.h"
#include "app/run/tick_sinks.h"

namespace teleop {
namespace {

// a UDP socket bound on 127.0.0.1 at a port the OS picks, never read
class Sink {
 public:
  Sink() {
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t length = sizeof(address);
    if (fd_ < 0 || ::bind(fd_, reinterpret_cast<sockaddr*>(&address), sizeof(address)) != 0 ||
        ::getsockname(fd_, reinterpret_cast<sockaddr*>(&address), &length) != 0) {
      throw std::runtime_error("sink socket");
    }
    url_ = "udp://127.0.0.1:" + std::to_string(ntohs(address.sin_port));
  }
  ~Sink() { ::close(fd_); }
  void Close() {
    ::close(fd_);
    fd_ = -1;
  }
  const std::string& url() const { return url_; }

 private:
  int fd_{-1};
  std::string url_;
};

std::vector<std::string> LogColumns() {
  return app::TelemetrySink::Columns(
      app::TickLog(app::LoadUrdfChain(app::DefaultUrdfPath())).columns());
}

// 64 rows of typical magnitudes, made before timing: full-precision positions, angles and forces
// in every column (the log's flags and statuses would print shorter)
std::vector<std::vector<double>> TypicalRows(std::size_t num_columns) {
  std::vector<std::vector<double>> rows(64, std::vector<double>(num_columns));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    rows[r][0] = 1e-3 * static_cast<double>(r);
    for (std::size_t i = 1; i < num_columns; ++i) {
      rows[r][i] = 0.1 * std::sin(0.01 * static_cast<double>(r) + 0.37 * static_cast<double>(i));
    }
  }
  return rows;
}

void RunSend(benchmark::State& state, bool refused, int every_n) {
  const std::vector<std::string> columns = LogColumns();
  Sink sink;
  if (refused) sink.Close();
  app::UdpTelemetry telemetry(sink.url(), columns, every_n);
  const std::vector<std::vector<double>> rows = TypicalRows(columns.size());
  std::size_t k = 0;
  for (auto _ : state) {
    telemetry.Send(rows[k++ % rows.size()].data());
    benchmark::ClobberMemory();
  }
  state.counters["columns"] = static_cast<double>(columns.size());
  state.counters["max_bytes"] = static_cast<double>(telemetry.max_datagram_bytes());
  state.counters["sent"] = static_cast<double>(telemetry.sent());
  state.counters["dropped"] = static_cast<double>(telemetry.dropped());
}

void BM_TelemetrySendToSink(benchmark::State& state) { RunSend(state, false, 1); }
BENCHMARK(BM_TelemetrySendToSink);

void BM_TelemetrySendRefused(benchmark::State& state) { RunSend(state, true, 1); }
BENCHMARK(BM_TelemetrySendRefused);

void BM_TelemetrySendEvery10(benchmark::State& state) { RunSend(state, false, 10); }
BENCHMARK(BM_TelemetrySendEvery10);

// for comparison: only the shortest round-trip printing of one row's numbers (std::to_chars)
void BM_PrintRowNumbers(benchmark::State& state) {
  const std::vector<std::vector<double>> rows = TypicalRows(LogColumns().size());
  char text[32];
  std::size_t k = 0;
  for (auto _ : state) {
    for (double value : rows[k++ % rows.size()]) {
      benchmark::DoNotOptimize(std::to_chars(text, text + sizeof(text), value).ptr);
    }
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_PrintRowNumbers);

}  // namespace
}  // namespace teleop

BENCHMARK_MAIN();
