// Live telemetry over UDP: the exact JSON text PlotJuggler receives, decimation, drops when nobody
// listens, URL and column validation, and an allocation-free Send. Loopback (127.0.0.1) only.
#include "app/report/udp_telemetry.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <cfloat>
#include <limits>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "app/model/source_tree.h"
#include "app/model/urdf_chain_loader.h"
#include "app/run/tick_log.h"
#include "app/run/tick_sinks.h"
#include "tests/support/allocation_counter.h"
#include "tests/support/udp_receiver.h"

namespace teleop::app {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

using testing::Receiver;

// a port nobody listens on: bound by the OS, then released
std::string ClosedPortUrl() {
  const Receiver gone;
  return gone.url();
}

// the message of the std::invalid_argument that constructing with these arguments throws
std::string ConstructionError(const std::string& url, std::vector<std::string> columns,
                              int every_n = 1) {
  try {
    UdpTelemetry telemetry(url, std::move(columns), every_n);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no error>";
}

std::vector<std::string> FullLogColumns() {
  return TelemetrySink::Columns(TickLog(LoadUrdfChain(DefaultUrdfPath())).columns());
}

TEST(UdpTelemetryTest, SendsNestedObjectsWithTimestampAndNullForNonFinite) {
  Receiver receiver;
  // a group's members stay together even when its columns are apart (feedback, as in log.csv)
  UdpTelemetry telemetry(
      receiver.url(), {"t", "stylus/x", "stylus/y", "stylus/z", "q/waist", "q/shoulder", "clutch",
                       "feedback/x", "feedback_raw/x", "feedback/saturated"});
  EXPECT_EQ(telemetry.url(), receiver.url());
  EXPECT_EQ(telemetry.num_columns(), 10u);
  const double row[] = {1.25, 0.1, -0.02, 0.0, 0.5, -1e-05, 1.0, kInf, kNan, 0.0};
  telemetry.Send(row);
  EXPECT_EQ(receiver.Receive(),
            "{\"timestamp\":1.25,\"stylus\":{\"x\":0.1,\"y\":-0.02,\"z\":0},"
            "\"q\":{\"waist\":0.5,\"shoulder\":-1e-05},\"clutch\":1,"
            "\"feedback\":{\"x\":null,\"saturated\":0},\"feedback_raw\":{\"x\":null}}");
  EXPECT_EQ(telemetry.sent(), 1u);
  EXPECT_EQ(telemetry.dropped(), 0u);
}

TEST(UdpTelemetryTest, NumbersAreShortestRoundTripAndDeepGroupsNest) {
  Receiver receiver;
  UdpTelemetry telemetry(receiver.url(), {"a/b/c", "a/b/d", "a/e", "f", "g", "h"});
  const double row[] = {0.1 + 0.2, 1.0 / 3.0, 1e300, -kInf, -0.0, 123456789.0};
  telemetry.Send(row);
  EXPECT_EQ(receiver.Receive(),
            "{\"a\":{\"b\":{\"c\":0.30000000000000004,\"d\":0.3333333333333333},\"e\":1e+300},"
            "\"f\":null,\"g\":-0,\"h\":123456789}");
}

TEST(UdpTelemetryTest, KeysAreJsonEscaped) {
  Receiver receiver;
  UdpTelemetry telemetry(receiver.url(), {"say\"hi\\/x"});
  const double row[] = {2.0};
  telemetry.Send(row);
  EXPECT_EQ(receiver.Receive(), "{\"say\\\"hi\\\\\":{\"x\":2}}");
}

TEST(UdpTelemetryTest, EveryThirdCallSendsOneDatagram) {
  Receiver receiver;
  UdpTelemetry telemetry(receiver.url(), {"t"}, 3);
  EXPECT_EQ(telemetry.every_n(), 3);
  for (int k = 0; k < 10; ++k) {
    const double row[] = {static_cast<double>(k)};
    telemetry.Send(row);
  }
  EXPECT_EQ(telemetry.sent(), 4u);
  EXPECT_EQ(telemetry.dropped(), 0u);
  // calls 0, 3, 6, 9 in order: nothing came from the calls in between
  EXPECT_EQ(receiver.Receive(), "{\"timestamp\":0}");
  EXPECT_EQ(receiver.Receive(), "{\"timestamp\":3}");
  EXPECT_EQ(receiver.Receive(), "{\"timestamp\":6}");
  EXPECT_EQ(receiver.Receive(), "{\"timestamp\":9}");
}

TEST(UdpTelemetryTest, NobodyListeningNeverThrowsAndCountsEveryDatagram) {
  UdpTelemetry telemetry(ClosedPortUrl(), {"t", "x"});
  const double row[] = {0.5, 1.0};
  for (int k = 0; k < 20; ++k) telemetry.Send(row);
  EXPECT_EQ(telemetry.sent() + telemetry.dropped(), 20u);
  // the refusals that come back (ICMP port unreachable) surface on later sends
  if (telemetry.dropped() > 0) {
    EXPECT_EQ(telemetry.last_error(), ECONNREFUSED);
  }
}

TEST(UdpTelemetryTest, BadUrlsThrowNamingTheUrlAndWhatWasExpected) {
  struct Case {
    const char* url;
    const char* what;
  };
  const Case cases[] = {
      {"http://127.0.0.1:9870", "scheme 'http' is not udp"},
      {"127.0.0.1:9870", "no scheme"},
      {"udp://127.0.0.1", "missing :PORT"},
      {"udp://127.0.0.1:", "missing port"},
      {"udp://:9870", "missing host"},
      {"udp://127.0.0.1:0", "port 0 is outside 1-65535"},
      {"udp://127.0.0.1:70000", "port 70000 is outside 1-65535"},
      {"udp://127.0.0.1:99999999999999999999", "is outside 1-65535"},
      {"udp://127.0.0.1:98a0", "port '98a0' is not a number"},
      {"udp://127.0.0.1:-1", "port '-1' is not a number"},
      {"udp://localhost:9870", "host 'localhost' is not an IPv4 address literal"},
      {"udp://127.1:9870", "host '127.1' is not an IPv4 address literal"},
      {"udp://[::1]:9870", "is not an IPv4 address literal"},
  };
  for (const Case& c : cases) {
    const std::string message = ConstructionError(c.url, {"t"});
    EXPECT_NE(message.find(std::string("'") + c.url + "'"), std::string::npos) << message;
    EXPECT_NE(message.find(c.what), std::string::npos) << c.url << ": " << message;
    EXPECT_NE(message.find("expected udp://A.B.C.D:PORT"), std::string::npos) << message;
  }
}

TEST(UdpTelemetryTest, BadColumnsAndDecimationThrowNamingTheProblem) {
  const std::string url = "udp://127.0.0.1:9870";
  EXPECT_NE(ConstructionError(url, {"t"}, 0).find("every_n = 0 (expected >= 1)"),
            std::string::npos);
  EXPECT_NE(ConstructionError(url, {}).find("no columns"), std::string::npos);
  EXPECT_NE(ConstructionError(url, {"a//b"}).find("column 'a//b' has an empty part"),
            std::string::npos);
  EXPECT_NE(ConstructionError(url, {"/a"}).find("column '/a' has an empty part"),
            std::string::npos);
  EXPECT_NE(ConstructionError(url, {"a/"}).find("column 'a/' has an empty part"),
            std::string::npos);
  EXPECT_NE(ConstructionError(url, {"x", "x"}).find("column 'x' clashes"), std::string::npos);
  EXPECT_NE(ConstructionError(url, {"q/waist", "q"}).find("column 'q' clashes"), std::string::npos);
  EXPECT_NE(ConstructionError(url, {"q", "q/waist"}).find("column 'q/waist' puts a group"),
            std::string::npos);
  EXPECT_NE(ConstructionError(url, {"timestamp", "t"}).find("(t is sent as \"timestamp\")"),
            std::string::npos);
  // every message names the destination too
  EXPECT_NE(ConstructionError(url, {"x", "x"}).find("telemetry 'udp://127.0.0.1:9870'"),
            std::string::npos);
}

TEST(UdpTelemetryTest, RowsThatCouldExceedTheUdpLimitAreRefused) {
  // 3000 columns "c<i>": ~8 key bytes + 24 number bytes + a comma each, ~99 kB
  std::vector<std::string> columns;
  for (int i = 0; i < 3000; ++i) columns.push_back("c" + std::to_string(i));
  const std::string message = ConstructionError("udp://127.0.0.1:9870", columns);
  EXPECT_NE(message.find("3000 columns make datagrams of up to"), std::string::npos) << message;
  EXPECT_NE(message.find("(expected at most 65507, the UDP limit)"), std::string::npos);
}

TEST(UdpTelemetryTest, LongestNumbersFillTheBufferExactly) {
  Receiver receiver;
  const std::vector<std::string> columns = FullLogColumns();
  UdpTelemetry telemetry(receiver.url(), columns);
  // -DBL_MIN prints as "-2.2250738585072014e-308", the longest shortest-round-trip double
  const std::vector<double> row(columns.size(), -DBL_MIN);
  telemetry.Send(row.data());
  const std::string text = receiver.Receive();
  EXPECT_EQ(text.size(), telemetry.max_datagram_bytes());
  EXPECT_EQ(text.compare(0, 40, "{\"timestamp\":-2.2250738585072014e-308,\"s"), 0) << text;
  // PlotJuggler's UDP server reads up to 2048 bytes per datagram in some versions
  // (udp_server.cpp, recvfrom into a 2048-byte buffer): the whole log row stays below that
  EXPECT_LT(telemetry.max_datagram_bytes(), 2048u);
}

TEST(UdpTelemetryTest, SendAllocatesNothing) {
  Receiver receiver;
  const std::vector<std::string> columns = FullLogColumns();
  UdpTelemetry listened(receiver.url(), columns, 2);
  UdpTelemetry refused(ClosedPortUrl(), columns);
  std::vector<double> row(columns.size(), 0.0);
  testing::AllocationCounter counter;
  for (int k = 0; k < 100; ++k) {
    for (std::size_t i = 0; i < row.size(); ++i) {
      row[i] = k % 7 == 0 ? kNan : 1e-3 * k - 0.1 * static_cast<double>(i);
    }
    listened.Send(row.data());
    refused.Send(row.data());
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_EQ(listened.sent(), 50u);
  EXPECT_EQ(refused.sent() + refused.dropped(), 100u);
}

}  // namespace
}  // namespace teleop::app
