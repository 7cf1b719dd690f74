// The UDP stylus: the exact bytes of both datagrams, one rejection per decoder reason, a seeded
// round trip, and UdpStylus fed by a plain UDP socket on the loopback interface (latest wins,
// out-of-order / malformed / stale handling, the force sent back), up to a whole `teleop run`
// with master.source udp and a sender thread. Loopback (127.0.0.1) only.
#include "app/hardware/udp_stylus.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "app/cli/cli.h"
#include "app/hardware/device_error.h"
#include "app/model/source_tree.h"
#include "app/scenario/scenario_loader.h"
#include "tests/support/allocation_counter.h"
#include "tests/support/run_cli.h"
#include "tests/support/temp_file.h"
#include "tests/support/udp_receiver.h"

namespace teleop::app {
namespace {

using Bytes = std::vector<std::uint8_t>;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Bytes Encode(const StylusDatagram& d) {
  Bytes out(kStylusDatagramMaxBytes);
  out.resize(EncodeStylusDatagram(d, out.data(), out.size()));
  return out;
}

Bytes Encode(const ForceDatagram& d) {
  Bytes out(kForceDatagramBytes);
  out.resize(EncodeForceDatagram(d, out.data(), out.size()));
  return out;
}

DatagramError DecodeStylus(const Bytes& bytes, StylusDatagram* out = nullptr) {
  StylusDatagram scratch;
  return DecodeStylusDatagram(bytes.data(), bytes.size(), out ? out : &scratch);
}

DatagramError DecodeForce(const Bytes& bytes, ForceDatagram* out = nullptr) {
  ForceDatagram scratch;
  return DecodeForceDatagram(bytes.data(), bytes.size(), out ? out : &scratch);
}

// writes a little-endian double at `offset`
void PutDouble(double v, std::size_t offset, Bytes* bytes) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof(bits));
  for (int i = 0; i < 8; ++i) (*bytes)[offset + i] = static_cast<std::uint8_t>(bits >> (8 * i));
}

StylusDatagram FullDatagram() {
  StylusDatagram d;
  d.sequence = 0x01020304;
  d.t_sender_s = 1.5;
  d.p_DS_m = {0.25, -0.5, 2.0};
  d.has_orientation = true;
  d.q_DS_wxyz = {0.5, 0.5, 0.5, 0.5};
  d.has_joint_angles = true;
  d.theta_rad = {0.5, -1.0, 0.0};
  d.clutch = true;
  d.button2 = true;
  return d;
}

StylusDatagram PositionDatagram(std::uint32_t sequence, double x) {
  StylusDatagram d;
  d.sequence = sequence;
  d.t_sender_s = 0.001 * sequence;
  d.p_DS_m = {x, 0.0, 0.0};
  return d;
}

// ---- the byte layout ----

TEST(UdpStylusDatagramTest, StylusDatagramBytesAreTheDocumentedLayout) {
  // udp_stylus_datagram.h: magic "TPSD", version 1, flags, buttons, sequence, t, p, q, theta
  const Bytes expected = {
      0x54, 0x50, 0x53, 0x44,                          // magic "TPSD"
      0x01, 0x00,                                      // version 1
      0x03,                                            // flags: orientation, joint angles
      0x03,                                            // buttons: 1 (clutch), 2
      0x04, 0x03, 0x02, 0x01,                          // sequence 0x01020304
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xF8, 0x3F,  // t_sender_s 1.5
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xD0, 0x3F,  // x 0.25
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xE0, 0xBF,  // y -0.5
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x40,  // z 2
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xE0, 0x3F,  // qw 0.5
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xE0, 0x3F,  // qx 0.5
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xE0, 0x3F,  // qy 0.5
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xE0, 0x3F,  // qz 0.5
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xE0, 0x3F,  // theta 0.5
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xF0, 0xBF,  // theta -1
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // theta 0
  };
  EXPECT_EQ(Encode(FullDatagram()), expected);
  StylusDatagram d;
  ASSERT_EQ(DecodeStylus(expected, &d), DatagramError::kOk);
  EXPECT_EQ(d.sequence, 0x01020304u);
  EXPECT_EQ(d.t_sender_s, 1.5);
  EXPECT_EQ(d.p_DS_m, (std::array<double, 3>{0.25, -0.5, 2.0}));
  EXPECT_TRUE(d.has_orientation);
  EXPECT_EQ(d.q_DS_wxyz, (std::array<double, 4>{0.5, 0.5, 0.5, 0.5}));
  EXPECT_TRUE(d.has_joint_angles);
  EXPECT_EQ(d.theta_rad, (std::array<double, 3>{0.5, -1.0, 0.0}));
  EXPECT_TRUE(d.clutch);
  EXPECT_TRUE(d.button2);
}

TEST(UdpStylusDatagramTest, OptionalFieldsChangeTheSize) {
  StylusDatagram d = PositionDatagram(7, 0.125);
  d.button2 = true;
  const Bytes expected = {
      0x54, 0x50, 0x53, 0x44, 0x01, 0x00,              // magic, version 1
      0x00, 0x02,                                      // no optional fields; button 2 only
      0x07, 0x00, 0x00, 0x00,                          // sequence 7
      0x79, 0xE9, 0x26, 0x31, 0x08, 0xAC, 0x7C, 0x3F,  // t_sender_s 0.007
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xC0, 0x3F,  // x 0.125
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // y 0
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // z 0
  };
  EXPECT_EQ(Encode(d), expected);
  EXPECT_EQ(StylusDatagramBytes(d), kStylusDatagramMinBytes);
  d.has_joint_angles = true;
  EXPECT_EQ(StylusDatagramBytes(d), 68u);
  d.has_orientation = true;
  EXPECT_EQ(StylusDatagramBytes(d), kStylusDatagramMaxBytes);
  d.has_joint_angles = false;
  EXPECT_EQ(StylusDatagramBytes(d), 76u);
  // the joint angles sit right after the position when there is no orientation
  StylusDatagram joints = PositionDatagram(1, 0.0);
  joints.has_joint_angles = true;
  joints.theta_rad = {0.5, 0.0, 0.0};
  const Bytes bytes = Encode(joints);
  ASSERT_EQ(bytes.size(), 68u);
  EXPECT_EQ(bytes[6], 0x02);
  EXPECT_EQ(bytes[50], 0xE0);
  EXPECT_EQ(bytes[51], 0x3F);
  // too little room: nothing written
  std::uint8_t small[43] = {};
  EXPECT_EQ(EncodeStylusDatagram(d, small, sizeof(small)), 0u);
  EXPECT_EQ(small[0], 0);
}

TEST(UdpStylusDatagramTest, ForceDatagramBytesAreTheDocumentedLayout) {
  ForceDatagram d;
  d.sequence = 2;
  d.answers = 0x01020304;
  d.t_s = 1.5;
  d.f_D_n = {3.3, -0.5, 0.0};
  const Bytes expected = {
      0x54, 0x50, 0x46, 0x44,                          // magic "TPFD"
      0x01, 0x00,                                      // version 1
      0x00, 0x00,                                      // flags: none
      0x02, 0x00, 0x00, 0x00,                          // sequence 2
      0x04, 0x03, 0x02, 0x01,                          // answers 0x01020304
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xF8, 0x3F,  // t_s 1.5
      0x66, 0x66, 0x66, 0x66, 0x66, 0x66, 0x0A, 0x40,  // fx 3.3
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xE0, 0xBF,  // fy -0.5
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // fz 0
  };
  EXPECT_EQ(Encode(d), expected);
  ForceDatagram back;
  ASSERT_EQ(DecodeForce(expected, &back), DatagramError::kOk);
  EXPECT_EQ(back.sequence, 2u);
  EXPECT_EQ(back.answers, 0x01020304u);
  EXPECT_EQ(back.t_s, 1.5);
  EXPECT_EQ(back.f_D_n, (std::array<double, 3>{3.3, -0.5, 0.0}));
  std::uint8_t small[47];
  EXPECT_EQ(EncodeForceDatagram(d, small, sizeof(small)), 0u);
}

// ---- rejections, one per reason ----

TEST(UdpStylusDatagramTest, DecoderRejectsWrongSize) {
  const Bytes full = Encode(FullDatagram());
  EXPECT_EQ(DecodeStylus({}), DatagramError::kWrongSize);
  EXPECT_EQ(DecodeStylus(Bytes(full.begin(), full.begin() + 7)), DatagramError::kWrongSize);
  EXPECT_EQ(DecodeStylus(Bytes(full.begin(), full.end() - 1)), DatagramError::kWrongSize);
  Bytes longer = full;
  longer.push_back(0);
  EXPECT_EQ(DecodeStylus(longer), DatagramError::kWrongSize);
  // flags promise an orientation that is not there
  Bytes position = Encode(PositionDatagram(1, 0.0));
  position[6] = 0x01;
  EXPECT_EQ(DecodeStylus(position), DatagramError::kWrongSize);
  const Bytes force = Encode(ForceDatagram{});
  EXPECT_EQ(DecodeForce(Bytes(force.begin(), force.end() - 8)), DatagramError::kWrongSize);
  EXPECT_EQ(DecodeForce(Bytes(force.begin(), force.begin() + 3)), DatagramError::kWrongSize);
}

TEST(UdpStylusDatagramTest, DecoderRejectsWrongMagicAndVersion) {
  Bytes bytes = Encode(FullDatagram());
  bytes[3] = 'X';
  EXPECT_EQ(DecodeStylus(bytes), DatagramError::kWrongMagic);
  // each decoder reads only its own direction
  EXPECT_EQ(DecodeStylus(Encode(ForceDatagram{})), DatagramError::kWrongMagic);
  EXPECT_EQ(DecodeForce(Encode(FullDatagram())), DatagramError::kWrongMagic);
  bytes = Encode(FullDatagram());
  bytes[4] = 2;
  EXPECT_EQ(DecodeStylus(bytes), DatagramError::kWrongVersion);
  bytes[4] = 1;
  bytes[5] = 1;  // version 257
  EXPECT_EQ(DecodeStylus(bytes), DatagramError::kWrongVersion);
  Bytes force = Encode(ForceDatagram{});
  force[4] = 0;
  EXPECT_EQ(DecodeForce(force), DatagramError::kWrongVersion);
}

TEST(UdpStylusDatagramTest, DecoderRejectsUnknownFlagAndButtonBits) {
  for (int bit = 2; bit < 8; ++bit) {
    Bytes bytes = Encode(FullDatagram());
    bytes[6] |= static_cast<std::uint8_t>(1u << bit);
    EXPECT_EQ(DecodeStylus(bytes), DatagramError::kUnknownFlags) << "flag bit " << bit;
    bytes = Encode(FullDatagram());
    bytes[7] |= static_cast<std::uint8_t>(1u << bit);
    EXPECT_EQ(DecodeStylus(bytes), DatagramError::kUnknownFlags) << "button bit " << bit;
  }
  Bytes force = Encode(ForceDatagram{});
  force[7] = 0x80;
  EXPECT_EQ(DecodeForce(force), DatagramError::kUnknownFlags);
}

TEST(UdpStylusDatagramTest, DecoderRejectsNonFiniteNumbers) {
  // every f64 of the full stylus datagram (offsets 12, 20, ..., 92), as NaN and as ±inf
  for (std::size_t offset = 12; offset < kStylusDatagramMaxBytes; offset += 8) {
    for (const double bad : {kNan, kInf, -kInf}) {
      Bytes bytes = Encode(FullDatagram());
      PutDouble(bad, offset, &bytes);
      EXPECT_EQ(DecodeStylus(bytes), DatagramError::kNonFinite) << "offset " << offset;
    }
  }
  for (std::size_t offset = 16; offset < kForceDatagramBytes; offset += 8) {
    Bytes bytes = Encode(ForceDatagram{});
    PutDouble(kNan, offset, &bytes);
    EXPECT_EQ(DecodeForce(bytes), DatagramError::kNonFinite) << "offset " << offset;
  }
}

TEST(UdpStylusDatagramTest, DecoderRejectsAQuaternionMoreThan1e3OffUnit) {
  StylusDatagram d = FullDatagram();
  d.q_DS_wxyz = {1.0011, 0.0, 0.0, 0.0};
  EXPECT_EQ(DecodeStylus(Encode(d)), DatagramError::kNotUnitQuaternion);
  d.q_DS_wxyz = {0.9989, 0.0, 0.0, 0.0};
  EXPECT_EQ(DecodeStylus(Encode(d)), DatagramError::kNotUnitQuaternion);
  d.q_DS_wxyz = {0.0, 0.0, 0.0, 0.0};
  EXPECT_EQ(DecodeStylus(Encode(d)), DatagramError::kNotUnitQuaternion);
  d.q_DS_wxyz = {1e300, 1e300, 0.0, 0.0};  // the squared norm overflows
  EXPECT_EQ(DecodeStylus(Encode(d)), DatagramError::kNotUnitQuaternion);
  // within the tolerance it is kept as sent (normalised only where it is used)
  d.q_DS_wxyz = {0.0, 0.0, 1.0009, 0.0};
  StylusDatagram back;
  ASSERT_EQ(DecodeStylus(Encode(d), &back), DatagramError::kOk);
  EXPECT_EQ(back.q_DS_wxyz[2], 1.0009);
  // without the orientation flag the quaternion is not on the wire at all
  d.has_orientation = false;
  EXPECT_EQ(DecodeStylus(Encode(d)), DatagramError::kOk);
}

TEST(UdpStylusDatagramTest, ARejectedDatagramLeavesTheOutputAlone) {
  StylusDatagram out = FullDatagram();
  Bytes bytes = Encode(PositionDatagram(9, 0.1));
  PutDouble(kNan, 28, &bytes);
  EXPECT_EQ(DecodeStylus(bytes, &out), DatagramError::kNonFinite);
  EXPECT_EQ(out.sequence, FullDatagram().sequence);
  EXPECT_EQ(out.p_DS_m, FullDatagram().p_DS_m);
  EXPECT_STREQ(ToString(DatagramError::kNotUnitQuaternion), "not_unit_quaternion");
  EXPECT_STREQ(ToString(DatagramError::kOk), "ok");
}

TEST(UdpStylusDatagramTest, SeededRandomDatagramsRoundTripAndMutationsNeverAbort) {
  std::mt19937_64 rng(20240917);
  std::uniform_real_distribution<double> value(-10.0, 10.0);
  std::uniform_int_distribution<std::uint32_t> word;
  for (int i = 0; i < 1000; ++i) {
    StylusDatagram d;
    d.sequence = word(rng);
    d.t_sender_s = value(rng);
    for (double& p : d.p_DS_m) p = value(rng);
    d.has_orientation = word(rng) & 1;
    double norm = 0.0;
    for (double& q : d.q_DS_wxyz) {
      q = value(rng);
      norm += q * q;
    }
    for (double& q : d.q_DS_wxyz) q /= std::sqrt(norm);
    d.has_joint_angles = word(rng) & 1;
    for (double& theta : d.theta_rad) theta = value(rng);
    d.clutch = word(rng) & 1;
    d.button2 = word(rng) & 1;
    const Bytes bytes = Encode(d);
    StylusDatagram back;
    ASSERT_EQ(DecodeStylus(bytes, &back), DatagramError::kOk) << i;
    EXPECT_EQ(Encode(back), bytes) << i;
    // what the fuzz target does, on the datagram and on a copy with one byte changed
    FuzzDecodeStylusDatagram(bytes.data(), bytes.size());
    Bytes mutated = bytes;
    mutated[word(rng) % mutated.size()] ^= static_cast<std::uint8_t>(1 + word(rng) % 255);
    FuzzDecodeStylusDatagram(mutated.data(), mutated.size());
    FuzzDecodeForceDatagram(mutated.data(), mutated.size());
  }
}

TEST(UdpStylusDatagramTest, TheFuzzSeedCorpusHoldsValidDatagrams) {
  const std::string dir = SourceTreeRoot() + "/tests/fuzz/corpus/udp_stylus_datagram";
  int stylus = 0, force = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    std::ifstream in(entry.path(), std::ios::binary);
    const Bytes bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const bool is_stylus = DecodeStylus(bytes) == DatagramError::kOk;
    const bool is_force = DecodeForce(bytes) == DatagramError::kOk;
    EXPECT_TRUE(is_stylus || is_force) << entry.path();
    stylus += is_stylus;
    force += is_force;
  }
  EXPECT_EQ(stylus, 4);  // each combination of the optional fields
  EXPECT_EQ(force, 1);
}

// ---- UdpStylus on the loopback interface ----

// a plain UDP peer on 127.0.0.1 at a port the OS picks, speaking the datagram format; receives
// wait at most 2 s
class Peer {
 public:
  int port() const { return socket_.port(); }
  void SetReceiveTimeout(long microseconds) const { socket_.SetReceiveTimeout(microseconds); }

  void Send(int port, const Bytes& bytes) const {
    ASSERT_TRUE(socket_.SendTo(port, bytes.data(), bytes.size()));
  }
  void Send(int port, const StylusDatagram& d) const { Send(port, Encode(d)); }

  /// The next force datagram; false after the timeout or if it does not decode.
  bool Receive(ForceDatagram* out, int flags = 0) const {
    std::uint8_t buffer[256];
    const long n = socket_.ReceiveBytes(buffer, sizeof(buffer), flags);
    return n > 0 &&
           DecodeForceDatagram(buffer, static_cast<std::size_t>(n), out) == DatagramError::kOk;
  }
  /// True if nothing is waiting.
  bool NothingPending() const {
    std::uint8_t buffer[256];
    return socket_.ReceiveBytes(buffer, sizeof(buffer), MSG_DONTWAIT) < 0;
  }

 private:
  testing::Receiver socket_;
};

UdpStylusConfig AnyPort() {
  UdpStylusConfig config;
  config.port = 0;
  return config;
}

// Reads at t_s until the stylus has taken `received` datagrams off the socket (loopback delivery
// is quick but not synchronous with sendto); gives up after 2 s. Returns the last Read's result.
bool ReadOnceReceived(UdpStylus* stylus, double t_s, std::uint64_t received, StylusSample* out) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  bool valid = stylus->Read(t_s, out);
  while (stylus->counters().received < received && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::yield();
    valid = stylus->Read(t_s, out);
  }
  return valid;
}

TEST(UdpStylusTest, ConfigValidationNamesTheField) {
  EXPECT_EQ(UdpStylusConfig{}.Validate(), "");
  EXPECT_EQ(UdpStylusConfig{}.address, "127.0.0.1");
  EXPECT_EQ(UdpStylusConfig{}.port, 9871);
  EXPECT_EQ(UdpStylusConfig{}.stale_after_s, 0.05);
  EXPECT_EQ(UdpStylusConfig{}.spec.max_force_n, 3.3);
  UdpStylusConfig c;
  c.address = "localhost";
  EXPECT_EQ(c.Validate(),
            "address: expected an IPv4 address literal such as 127.0.0.1, got 'localhost'");
  c = UdpStylusConfig{};
  c.port = 65536;
  EXPECT_EQ(c.Validate(), "port: expected an integer in [0, 65535] (0: the OS picks), got 65536");
  c = UdpStylusConfig{};
  c.stale_after_s = 0.0;
  EXPECT_EQ(c.Validate(), "stale_after_s: expected a number in (0, 10] s");
  c.stale_after_s = kNan;
  EXPECT_EQ(c.Validate(), "stale_after_s: expected a number in (0, 10] s");
  c = UdpStylusConfig{};
  c.spec.max_force_n = -1.0;
  EXPECT_EQ(c.Validate(), "spec: max_force_n must be in (0, 100] N");
  EXPECT_THROW(UdpStylus{c}, std::invalid_argument);
}

TEST(UdpStylusTest, BindFailureIsADeviceErrorNamingAddressAndPort) {
  UdpStylus first(AnyPort());
  UdpStylusConfig taken;
  taken.port = first.port();
  try {
    UdpStylus second(taken);
    ADD_FAILURE() << "bound a port in use";
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(first.port())),
              std::string::npos)
        << e.what();
  }
  // TEST-NET-1 (RFC 5737) is never an address of this host
  UdpStylusConfig foreign = AnyPort();
  foreign.address = "192.0.2.1";
  try {
    UdpStylus stylus(foreign);
    ADD_FAILURE() << "bound a foreign address";
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("192.0.2.1:0"), std::string::npos) << e.what();
  }
}

TEST(UdpStylusTest, NothingReceivedIsInvalid) {
  UdpStylus stylus(AnyPort());
  EXPECT_GT(stylus.port(), 0);
  StylusSample sample;
  sample.valid = true;
  EXPECT_FALSE(stylus.Read(0.0, &sample));
  EXPECT_FALSE(sample.valid);
  EXPECT_EQ(stylus.counters().empty, 1u);
  EXPECT_EQ(stylus.counters().received, 0u);
  // no sender yet: the force goes nowhere
  stylus.WriteForce(0.0, Eigen::Vector3d(1.0, 0.0, 0.0));
  EXPECT_EQ(stylus.counters().forces_sent, 0u);
  EXPECT_EQ(stylus.counters().send_errors, 0u);
  EXPECT_EQ(stylus.force_D(), Eigen::Vector3d(1.0, 0.0, 0.0));
}

TEST(UdpStylusTest, TheNewestDatagramWinsAndCarriesEveryField) {
  UdpStylus stylus(AnyPort());
  Peer peer;
  peer.Send(stylus.port(), PositionDatagram(1, 0.01));
  peer.Send(stylus.port(), PositionDatagram(2, 0.02));
  StylusDatagram full = FullDatagram();
  full.sequence = 3;
  full.q_DS_wxyz = {0.0, 0.0, 0.0, 1.0};  // 180° about z
  peer.Send(stylus.port(), full);
  StylusSample s;
  ASSERT_TRUE(ReadOnceReceived(&stylus, 0.5, 3, &s));
  EXPECT_TRUE(s.valid);
  EXPECT_EQ(s.t_s, 0.5);  // drained at the caller's 0.5 s, whatever the sender's clock says
  EXPECT_EQ(s.p_DS, Eigen::Vector3d(0.25, -0.5, 2.0));
  EXPECT_EQ(s.R_DS, Eigen::Vector3d(-1.0, -1.0, 1.0).asDiagonal().toDenseMatrix());
  EXPECT_TRUE(s.has_joint_angles);
  EXPECT_EQ(s.theta_rad, Eigen::Vector3d(0.5, -1.0, 0.0));
  EXPECT_TRUE(s.clutch);
  EXPECT_TRUE(s.button2);
  EXPECT_FALSE(s.has_velocity);
  EXPECT_EQ(stylus.last_datagram().sequence, 3u);
  EXPECT_EQ(stylus.last_datagram().t_sender_s, 1.5);
  EXPECT_EQ(stylus.counters().received, 3u);
  EXPECT_EQ(stylus.counters().accepted, 3u);
  // the next Read with nothing new repeats the sample, with its drain time
  ASSERT_TRUE(stylus.Read(0.51, &s));
  EXPECT_EQ(s.t_s, 0.5);
  // without an orientation the rotation is the identity
  peer.Send(stylus.port(), PositionDatagram(4, 0.04));
  ASSERT_TRUE(ReadOnceReceived(&stylus, 0.52, 4, &s));
  EXPECT_EQ(s.p_DS, Eigen::Vector3d(0.04, 0.0, 0.0));
  EXPECT_EQ(s.R_DS, Eigen::Matrix3d::Identity());
  EXPECT_FALSE(s.has_joint_angles);
  EXPECT_FALSE(s.clutch);
}

TEST(UdpStylusTest, OutOfOrderDatagramsAreDroppedAndCountedAcrossTheWrap) {
  UdpStylus stylus(AnyPort());
  Peer peer;
  StylusSample s;
  peer.Send(stylus.port(), PositionDatagram(5, 0.05));
  ASSERT_TRUE(ReadOnceReceived(&stylus, 0.0, 1, &s));
  peer.Send(stylus.port(), PositionDatagram(3, 0.03));  // older
  peer.Send(stylus.port(), PositionDatagram(5, 0.06));  // a duplicate
  ASSERT_TRUE(ReadOnceReceived(&stylus, 0.001, 3, &s));
  EXPECT_EQ(s.p_DS.x(), 0.05);
  EXPECT_EQ(stylus.counters().out_of_order, 2u);
  EXPECT_EQ(stylus.counters().accepted, 1u);
  // 2^32 − 1 is 6 steps behind 5 ... and then 0 is one step ahead of 2^32 − 1
  peer.Send(stylus.port(), PositionDatagram(0xFFFFFFFFu, 0.07));
  ASSERT_TRUE(ReadOnceReceived(&stylus, 0.002, 4, &s));
  EXPECT_EQ(s.p_DS.x(), 0.05);
  EXPECT_EQ(stylus.counters().out_of_order, 3u);
  UdpStylus wrapping(AnyPort());
  peer.Send(wrapping.port(), PositionDatagram(0xFFFFFFFEu, 0.1));
  peer.Send(wrapping.port(), PositionDatagram(0xFFFFFFFFu, 0.2));
  peer.Send(wrapping.port(), PositionDatagram(0u, 0.3));
  peer.Send(wrapping.port(), PositionDatagram(0xFFFFFFFFu, 0.4));  // behind 0
  ASSERT_TRUE(ReadOnceReceived(&wrapping, 0.0, 4, &s));
  EXPECT_EQ(s.p_DS.x(), 0.3);
  EXPECT_EQ(wrapping.counters().accepted, 3u);
  EXPECT_EQ(wrapping.counters().out_of_order, 1u);
}

TEST(UdpStylusTest, MalformedDatagramsAreCountedAndDropped) {
  UdpStylus stylus(AnyPort());
  Peer peer;
  peer.Send(stylus.port(), PositionDatagram(1, 0.01));
  Bytes bad = Encode(PositionDatagram(2, 0.02));
  PutDouble(kNan, 20, &bad);
  peer.Send(stylus.port(), bad);                             // non-finite
  peer.Send(stylus.port(), Bytes{'h', 'e', 'l', 'l', 'o'});  // too short
  peer.Send(stylus.port(), Bytes(300, 0x54));                // larger than any datagram
  Bytes flags = Encode(PositionDatagram(3, 0.03));
  flags[7] = 0x04;
  peer.Send(stylus.port(), flags);  // a third button
  StylusSample s;
  ASSERT_TRUE(ReadOnceReceived(&stylus, 0.0, 5, &s));
  EXPECT_EQ(s.p_DS.x(), 0.01);
  const UdpStylusCounters& c = stylus.counters();
  EXPECT_EQ(c.received, 5u);
  EXPECT_EQ(c.malformed, 4u);
  EXPECT_EQ(c.accepted, 1u);
  EXPECT_EQ(c.received, c.accepted + c.malformed + c.out_of_order);
  EXPECT_EQ(stylus.last_malformed(), DatagramError::kUnknownFlags);
  // nothing malformed answers: the force goes to the sender of datagram 1
  stylus.WriteForce(0.0, Eigen::Vector3d::Zero());
  ForceDatagram f;
  ASSERT_TRUE(peer.Receive(&f));
  EXPECT_EQ(f.answers, 1u);
}

TEST(UdpStylusTest, AStaleSampleIsInvalidAndARestartedSenderIsHeardAfterwards) {
  UdpStylus stylus(AnyPort());  // stale_after_s 0.05
  Peer peer;
  StylusSample s;
  peer.Send(stylus.port(), PositionDatagram(100, 0.1));
  ASSERT_TRUE(ReadOnceReceived(&stylus, 0.5, 1, &s));
  ASSERT_TRUE(stylus.Read(0.54, &s));  // 40 ms old
  EXPECT_EQ(s.p_DS.x(), 0.1);
  s.valid = true;
  EXPECT_FALSE(stylus.Read(0.56, &s));  // 60 ms old
  EXPECT_FALSE(s.valid);
  EXPECT_EQ(stylus.counters().stale, 1u);
  // the sender restarts from sequence 0: accepted, since nothing recent is newer
  peer.Send(stylus.port(), PositionDatagram(0, 0.2));
  ASSERT_TRUE(ReadOnceReceived(&stylus, 0.6, 2, &s));
  EXPECT_EQ(s.p_DS.x(), 0.2);
  EXPECT_EQ(stylus.counters().out_of_order, 0u);
  // while fresh, order holds again: a repeat of 0 is dropped
  peer.Send(stylus.port(), PositionDatagram(0, 0.3));
  ASSERT_TRUE(ReadOnceReceived(&stylus, 0.61, 3, &s));
  EXPECT_EQ(s.p_DS.x(), 0.2);
  EXPECT_EQ(stylus.counters().out_of_order, 1u);
  // the sender's timestamp plays no part: a far-future one is still just a sample
  StylusDatagram future = PositionDatagram(1, 0.4);
  future.t_sender_s = 1e9;
  peer.Send(stylus.port(), future);
  ASSERT_TRUE(ReadOnceReceived(&stylus, 0.62, 4, &s));
  EXPECT_EQ(s.t_s, 0.62);
  EXPECT_FALSE(stylus.Read(kNan, &s));
  EXPECT_FALSE(s.valid);
}

TEST(UdpStylusTest, ForceGoesBackToTheSenderClampedAndNaNAsZero) {
  UdpStylus stylus(AnyPort());
  Peer peer;
  StylusSample s;
  peer.Send(stylus.port(), PositionDatagram(7, 0.0));
  ASSERT_TRUE(ReadOnceReceived(&stylus, 0.25, 1, &s));

  stylus.WriteForce(0.25, Eigen::Vector3d(1.0, 2.0, 2.0));  // 3 N, within 3.3 N
  ForceDatagram f;
  ASSERT_TRUE(peer.Receive(&f));
  EXPECT_EQ(f.sequence, 0u);
  EXPECT_EQ(f.answers, 7u);
  EXPECT_EQ(f.t_s, 0.25);
  EXPECT_EQ(f.f_D_n, (std::array<double, 3>{1.0, 2.0, 2.0}));

  // the Touch's peak force 3.3 N (its data sheet) is the default spec's limit
  stylus.WriteForce(0.26, Eigen::Vector3d(10.0, 0.0, 0.0));
  ASSERT_TRUE(peer.Receive(&f));
  EXPECT_EQ(f.sequence, 1u);
  EXPECT_EQ(f.f_D_n, (std::array<double, 3>{3.3, 0.0, 0.0}));
  EXPECT_EQ(stylus.force_D(), Eigen::Vector3d(3.3, 0.0, 0.0));

  stylus.WriteForce(0.27, Eigen::Vector3d(kNan, 1.0, 0.0));
  ASSERT_TRUE(peer.Receive(&f));
  EXPECT_EQ(f.sequence, 2u);
  EXPECT_EQ(f.f_D_n, (std::array<double, 3>{0.0, 0.0, 0.0}));
  stylus.WriteForce(0.28, Eigen::Vector3d(0.0, kInf, 0.0));
  ASSERT_TRUE(peer.Receive(&f));
  EXPECT_EQ(f.f_D_n, (std::array<double, 3>{0.0, 0.0, 0.0}));

  // a force at a non-finite time would not decode on the other end: not sent, counted
  stylus.WriteForce(kNan, Eigen::Vector3d::Zero());
  EXPECT_EQ(stylus.counters().forces_sent, 4u);
  EXPECT_EQ(stylus.counters().send_errors, 1u);
  EXPECT_TRUE(peer.NothingPending());

  // the answer follows the newest accepted datagram
  peer.Send(stylus.port(), PositionDatagram(8, 0.0));
  ASSERT_TRUE(ReadOnceReceived(&stylus, 0.29, 2, &s));
  stylus.WriteForce(0.29, Eigen::Vector3d::Zero());
  ASSERT_TRUE(peer.Receive(&f));
  EXPECT_EQ(f.answers, 8u);
  EXPECT_EQ(f.sequence, 4u);  // numbered as sent: the one never built took no number
}

TEST(UdpStylusTest, ReadAndWriteForceAllocateNothing) {
  UdpStylus stylus(AnyPort());
  Peer peer;
  StylusSample s;
  peer.Send(stylus.port(), FullDatagram());
  ReadOnceReceived(&stylus, 0.0, 1, &s);
  peer.Send(stylus.port(), PositionDatagram(0x01020305, 0.1));
  peer.Send(stylus.port(), Bytes{1, 2, 3});
  const testing::AllocationCounter counter;
  for (int k = 0; k < 100; ++k) {
    stylus.Read(0.001 * k, &s);
    stylus.WriteForce(0.001 * k, Eigen::Vector3d(0.1, 0.2, 0.3));
  }
  EXPECT_EQ(counter.count(), 0u);
}

// ---- a whole run with master.source: udp ----

// a port free a moment ago on 127.0.0.1
int FreePort() {
  const Peer probe;
  return probe.port();
}

// the number after "key": inside the "group": {...} of a pretty-printed summary, NaN if absent
double SummaryNumber(const std::string& json, const std::string& group, const std::string& key) {
  const std::size_t at = json.find("\"" + group + "\": {");
  if (at == std::string::npos) return kNan;
  const std::size_t end = json.find('}', at);
  const std::size_t k = json.find("\"" + key + "\": ", at);
  if (k == std::string::npos || k > end) return kNan;
  return std::strtod(json.c_str() + k + key.size() + 4, nullptr);
}

// the ScenarioError message of loading `yaml`, or "<loaded>"
std::string LoadError(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    LoadScenario(testing::WriteTempFile("udp_fields.yaml", yaml), overrides);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "<loaded>";
}

TEST(UdpStylusRunTest, TheScenarioReadsAndChecksMasterUdp) {
  const Scenario defaults = LoadScenario(testing::WriteTempFile("udp_defaults.yaml", "{}\n"));
  EXPECT_EQ(defaults.master.udp.address, "127.0.0.1");
  EXPECT_EQ(defaults.master.udp.port, 9871);
  EXPECT_EQ(defaults.master.udp.stale_after_s, 0.05);
  const Scenario s = LoadScenario(testing::WriteTempFile(
      "udp_set.yaml",
      "master:\n  source: udp\n  udp: {address: 0.0.0.0, port: 9900, stale_after_s: 0.02}\n"));
  EXPECT_EQ(s.master.source, MasterSource::kUdp);
  EXPECT_EQ(s.master.udp.address, "0.0.0.0");
  EXPECT_EQ(s.master.udp.port, 9900);
  EXPECT_EQ(s.master.udp.stale_after_s, 0.02);
  // the resolved file carries the section and loads back to it
  const std::string resolved = ResolvedYaml(s);
  EXPECT_NE(resolved.find("udp:"), std::string::npos) << resolved;
  const Scenario back = LoadScenario(testing::WriteTempFile("udp_back.yaml", resolved));
  EXPECT_EQ(back.master.udp.port, 9900);

  const std::string port = LoadError("master:\n  udp: {port: 0}\n");
  EXPECT_NE(port.find("udp_fields.yaml:2:"), std::string::npos) << port;
  EXPECT_NE(port.find("master.udp.port"), std::string::npos) << port;
  EXPECT_NE(LoadError("{}\n", {"master.udp.port=70000"}).find("master.udp.port"),
            std::string::npos);
  EXPECT_NE(LoadError("master: {udp: {stale_after_s: 0}}\n").find("master.udp.stale_after_s"),
            std::string::npos);
  EXPECT_NE(LoadError("master: {udp: {address: localhost}}\n")
                .find("master.udp.address: expected an IPv4 address literal"),
            std::string::npos);
  EXPECT_NE(LoadError("master: {udp: {host: 127.0.0.1}}\n").find("master.udp.host"),
            std::string::npos);
}

TEST(UdpStylusRunTest, ATeleopRunFollowsAUdpSenderAndSummarisesTheCounters) {
  const int port = FreePort();
  const std::string scenario =
      testing::WriteTempFile("udp_run.yaml",
                             "name: udp_run\n"
                             "duration_s: 0.3\n"
                             "robot: {settle_s: 0.2}\n"
                             "master:\n"
                             "  source: udp\n"
                             "  udp: {address: 127.0.0.1, port: " +
                                 std::to_string(port) + ", stale_after_s: 0.05}\n");
  const std::string out = ::testing::TempDir() + "/udp_run";

  // the sender: a small circle at 1 kHz, each datagram after the force that answered the last
  // one (or after 5 ms without an answer, as before the run has bound its socket)
  std::atomic<bool> stop{false};
  std::atomic<int> answers{0}, wrong_answers{0};
  std::thread sender([&] {
    Peer peer;
    peer.SetReceiveTimeout(5000);
    for (std::uint32_t k = 0; !stop; ++k) {
      StylusDatagram d;
      d.sequence = k;
      d.t_sender_s = 0.001 * k;
      d.p_DS_m = {0.01 * std::cos(0.01 * k), 0.01 * std::sin(0.01 * k), 0.0};
      peer.Send(port, d);
      ForceDatagram f;
      if (peer.Receive(&f)) {
        ++answers;
        if (f.answers > k) ++wrong_answers;
      }
    }
  });
  const testing::CliResult r =
      testing::RunTeleop({"run", scenario, "--out", out, "--quiet", "--no-plots"});
  stop = true;
  sender.join();

  ASSERT_EQ(r.code, kExitOk) << r.err;
  std::ifstream in(out + "/summary.json");
  std::stringstream text;
  text << in.rdbuf();
  const std::string json = text.str();
  const double received = SummaryNumber(json, "udp", "received");
  const double accepted = SummaryNumber(json, "udp", "accepted");
  EXPECT_GT(accepted, 0.0) << json;
  EXPECT_EQ(SummaryNumber(json, "udp", "malformed"), 0.0) << json;
  EXPECT_EQ(received, accepted + SummaryNumber(json, "udp", "out_of_order") +
                          SummaryNumber(json, "udp", "malformed"))
      << json;
  EXPECT_GT(SummaryNumber(json, "udp", "forces_sent"), 0.0) << json;
  EXPECT_EQ(SummaryNumber(json, "udp", "send_errors"), 0.0) << json;
  EXPECT_TRUE(std::isfinite(SummaryNumber(json, "udp", "stale"))) << json;
  EXPECT_TRUE(std::isfinite(SummaryNumber(json, "pacer", "overruns"))) << json;
  EXPECT_GT(answers.load(), 0);
  EXPECT_EQ(wrong_answers.load(), 0);
}

TEST(UdpStylusRunTest, APortInUseIsADeviceError) {
  const UdpStylus holder(AnyPort());
  const std::string scenario = testing::WriteTempFile(
      "udp_taken.yaml", "duration_s: 0.1\nmaster: {source: udp, udp: {port: " +
                            std::to_string(holder.port()) + "}}\n");
  const testing::CliResult r = testing::RunTeleop(
      {"run", scenario, "--out", ::testing::TempDir() + "/udp_taken", "--quiet", "--no-plots"});
  EXPECT_EQ(r.code, kExitDeviceError);
  EXPECT_NE(r.err.find("127.0.0.1:" + std::to_string(holder.port())), std::string::npos) << r.err;
}

}  // namespace
}  // namespace teleop::app
