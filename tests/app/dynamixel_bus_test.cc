// The serial port on a pseudo-terminal, and Dynamixel bus transactions against the emulated
// ViperX 300s bus: pings, reads and writes, sync reads and writes, retries after injected
// faults and a clear error once they are used up.
#include "app/hardware/dynamixel_bus.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <vector>

#include "app/hardware/device_error.h"
#include "app/hardware/dynamixel_control_table.h"
#include "app/hardware/serial_port.h"
#include "tests/support/allocation_counter.h"
#include "tests/support/dynamixel_emulator.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

using testing::DynamixelEmulator;

// a bare pseudo-terminal pair: the test holds the master, the port opens the slave
class PtyPair {
 public:
  PtyPair() {
    master_ = ::posix_openpt(O_RDWR | O_NOCTTY);
    char name[128];
    if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0 ||
        ::ptsname_r(master_, name, sizeof(name)) != 0) {
      throw std::runtime_error("no pseudo-terminal");
    }
    path_ = name;
  }
  ~PtyPair() { ::close(master_); }
  int master() const { return master_; }
  const std::string& path() const { return path_; }

 private:
  int master_;
  std::string path_;
};

std::string MessageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const DeviceError& e) {
    return e.what();
  }
  return "(no DeviceError)";
}

TEST(SerialPort, AMissingOrWrongDeviceIsADeviceErrorNamingThePath) {
  const std::string path = testing::TestTempDir() + "/ttyDXL";  // nothing is there
  const std::string missing = MessageOf([&] { SerialPort port(path); });
  EXPECT_NE(missing.find(path), std::string::npos) << missing;
  EXPECT_NE(missing.find("cannot open"), std::string::npos) << missing;
  const std::string file = ::testing::TempDir() + "/not_a_tty";
  std::ofstream(file) << "x";
  const std::string not_tty = MessageOf([&] { SerialPort port(file); });
  EXPECT_NE(not_tty.find(file + ": not a serial device"), std::string::npos) << not_tty;
  EXPECT_THROW(SerialPort(path, 1234567), std::invalid_argument);  // before it opens anything
  EXPECT_TRUE(SerialPort::IsSupportedBaud(1000000));
  EXPECT_TRUE(SerialPort::IsSupportedBaud(57600));
  EXPECT_FALSE(SerialPort::IsSupportedBaud(4500000));
}

TEST(SerialPort, RawBytesBothWaysOnAPseudoTerminal) {
  PtyPair pty;
  SerialPort port(pty.path());
  EXPECT_EQ(port.baud(), 1000000);
  // bytes a cooked terminal would eat or change: CR, LF, ^C, ^D, XON, XOFF, DEL, 0xFF
  const std::uint8_t bytes[] = {0x0D, 0x0A, 0x03, 0x04, 0x11, 0x13, 0x7F, 0xFF, 0x00, 0xFD};
  ASSERT_TRUE(port.WriteAll(bytes, sizeof(bytes), 0.1));
  std::uint8_t got[32];
  std::size_t n = 0;
  while (n < sizeof(bytes)) {
    const ssize_t k = ::read(pty.master(), got + n, sizeof(got) - n);
    ASSERT_GT(k, 0);
    n += static_cast<std::size_t>(k);
  }
  EXPECT_EQ(std::vector<std::uint8_t>(got, got + n),
            std::vector<std::uint8_t>(bytes, bytes + sizeof(bytes)));
  ASSERT_EQ(::write(pty.master(), bytes, sizeof(bytes)), static_cast<ssize_t>(sizeof(bytes)));
  n = 0;
  while (n < sizeof(bytes)) {
    const long k = port.Read(got + n, sizeof(got) - n, 1.0);
    ASSERT_GT(k, 0);
    n += static_cast<std::size_t>(k);
  }
  EXPECT_EQ(std::vector<std::uint8_t>(got, got + n),
            std::vector<std::uint8_t>(bytes, bytes + sizeof(bytes)));  // no echo came back either
  // nothing more: a read times out with 0
  EXPECT_EQ(port.Read(got, sizeof(got), 0.001), 0);
  // input that arrived but was not read is flushed
  ASSERT_EQ(::write(pty.master(), bytes, 3), 3);
  ASSERT_EQ(port.Read(got, 1, 1.0), 1);
  port.FlushInput();
  EXPECT_EQ(port.Read(got, sizeof(got), 0.001), 0);
}

class DynamixelBusTest : public ::testing::Test {
 protected:
  DynamixelBusTest() : port_(emulator_.port()), bus_(&port_, Config()) {}

  static DynamixelBusConfig Config() {
    DynamixelBusConfig c;
    c.timeout_s = 0.05;  // generous for a loaded machine; faults below cost one each
    c.max_retries = 2;
    return c;
  }

  DynamixelEmulator emulator_;
  SerialPort port_;
  DynamixelBus bus_;
};

TEST_F(DynamixelBusTest, PingsEveryServoOfTheArm) {
  // vx300s.yaml, servos_vx300s.csv: IDs 1–7 XM540-W270 (1120), 8 (wrist_rotate) and 9 XM430-W350
  // (1020)
  const int models[9] = {1120, 1120, 1120, 1120, 1120, 1120, 1120, 1020, 1020};
  for (std::uint8_t id = 1; id <= 9; ++id) {
    DxlPingInfo info;
    ASSERT_TRUE(bus_.Ping(id, &info).ok()) << int{id};
    EXPECT_EQ(info.model_number, models[id - 1]) << int{id};
    EXPECT_EQ(info.firmware_version, 46);
  }
  EXPECT_EQ(bus_.retries(), 0);
  EXPECT_EQ(emulator_.Count(DxlInstruction::kPing), 9);
  // nobody at ID 10
  DxlPingInfo info;
  const Status missing = bus_.Ping(10, &info);
  EXPECT_EQ(missing.code, StatusCode::kFailed);
  EXPECT_EQ(bus_.last_fault().failure, DxlFailure::kTimeout);
  EXPECT_EQ(bus_.last_fault().id, 10);
  EXPECT_EQ(bus_.last_fault().attempts, 3);
}

TEST_F(DynamixelBusTest, ReadsAndWritesWithStatus) {
  const std::uint8_t on = 1;
  ASSERT_TRUE(bus_.Write(6, 65, &on, 1).ok());  // LED
  EXPECT_EQ(emulator_.Register(6, {65, 1}), 1u);
  std::uint8_t modes[3];
  ASSERT_TRUE(bus_.Read(2, kDxlDriveMode.address, 3, modes).ok());
  EXPECT_EQ(modes[0], 1);    // shoulder: reverse (vx300s.yaml)
  EXPECT_EQ(modes[1], 3);    // position mode
  EXPECT_EQ(modes[2], 255);  // no Secondary ID
  EXPECT_EQ(bus_.ReadOrThrow(3, kDxlSecondaryId.address, 1), 2u);  // the shoulder's shadow
  bus_.WriteOrThrow(1, kDxlProfileVelocity.address, 4, 2000);
  EXPECT_EQ(emulator_.Register(1, kDxlProfileVelocity), 2000u);
  EXPECT_EQ(bus_.ReadOrThrow(1, kDxlProfileVelocity.address, 4), 2000u);
}

TEST_F(DynamixelBusTest, AServoErrorIsRetriedThenNamed) {
  // EEPROM with torque on: the servo refuses with Access Error on every attempt
  bus_.WriteOrThrow(1, kDxlTorqueEnable.address, 1, 1);
  const std::uint8_t mode = 4;
  const Status s = bus_.Write(1, kDxlDriveMode.address, &mode, 1);
  EXPECT_EQ(s.code, StatusCode::kFailed);
  const DxlFault& f = bus_.last_fault();
  EXPECT_EQ(f.failure, DxlFailure::kServoError);
  EXPECT_EQ(f.error, 0x07);
  EXPECT_EQ(f.attempts, 3);
  bus_.SetServoName(1, "waist");
  const std::string text = bus_.Describe(f);
  EXPECT_NE(text.find("serial port " + emulator_.port() +
                      ", servo ID 1 (waist): the servo "
                      "answered Access Error (ERR 0x07) in reply to Write of 1 byte at address "
                      "10 (3 attempts)"),
            std::string::npos)
      << text;
  EXPECT_EQ(emulator_.Register(1, kDxlDriveMode), 0u);  // unchanged
  try {
    bus_.WriteOrThrow(1, kDxlDriveMode.address, 1, 4);
    ADD_FAILURE() << "no DeviceError";
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("servo ID 1 (waist)"), std::string::npos);
  }
}

TEST_F(DynamixelBusTest, SyncWriteAndSyncReadInTheOrderOfTheIds) {
  for (std::uint8_t id : {1, 6}) bus_.WriteOrThrow(id, kDxlTorqueEnable.address, 1, 1);
  const std::uint8_t ids[2] = {1, 6};
  std::uint8_t goals[8];
  PutLittleEndian(2100, 4, goals);
  PutLittleEndian(1900, 4, goals + 4);
  const long replies = emulator_.replies();
  ASSERT_TRUE(bus_.SyncWrite(kDxlGoalPosition.address, 4, ids, 2, goals).ok());
  EXPECT_EQ(emulator_.replies(), replies);  // a Sync Write has no reply
  EXPECT_EQ(emulator_.goal_sync_writes(), 1);
  EXPECT_EQ(emulator_.Register(1, kDxlGoalPosition), 2100u);
  EXPECT_EQ(emulator_.Register(6, kDxlGoalPosition), 1900u);
  // the profile registers are 0: the servos step to the goal (ROBOTIS e-Manual, Control Table:
  // Profile Velocity (112))
  const std::uint8_t order[4] = {6, 4, 1, 9};
  std::uint8_t positions[16];
  ASSERT_TRUE(bus_.SyncRead(kDxlPresentPosition.address, 4, order, 4, positions).ok());
  EXPECT_EQ(GetLittleEndian(positions, 4), 1900u);
  EXPECT_EQ(GetLittleEndian(positions + 4, 4), 2048u);
  EXPECT_EQ(GetLittleEndian(positions + 8, 4), 2100u);
  EXPECT_EQ(GetLittleEndian(positions + 12, 4), 2048u);
  // the shadows never reply: a Sync Read of a master gets exactly one packet
  const long before = emulator_.replies();
  const std::uint8_t shoulder = 2;
  ASSERT_TRUE(bus_.SyncRead(kDxlPresentPosition.address, 4, &shoulder, 1, positions).ok());
  EXPECT_EQ(emulator_.replies(), before + 1);
}

TEST_F(DynamixelBusTest, RetriesSucceedAfterOneOrTwoFaults) {
  DxlPingInfo info;
  emulator_.CorruptNextReplies(1);
  EXPECT_TRUE(bus_.Ping(2, &info).ok());
  EXPECT_EQ(info.model_number, 1120);
  EXPECT_EQ(bus_.retries(), 1);
  emulator_.DropNextReplies(2);
  std::uint8_t data[4];
  EXPECT_TRUE(bus_.Read(4, kDxlPresentPosition.address, 4, data).ok());
  EXPECT_EQ(bus_.retries(), 3);
  emulator_.SetStatusError(6, 0x01, 1);  // one Result Fail
  EXPECT_TRUE(bus_.Read(6, kDxlModelNumber.address, 2, data).ok());
  EXPECT_EQ(bus_.retries(), 4);
  emulator_.MisaddressNextReplies(1);
  EXPECT_TRUE(bus_.Ping(7, &info).ok());
  emulator_.ShortenNextReplies(2);
  EXPECT_TRUE(bus_.Read(8, kDxlPresentPosition.address, 4, data).ok());
  EXPECT_EQ(bus_.retries(), 7);
  // a corrupted reply in the middle of a Sync Read: the whole read is repeated
  const std::uint8_t ids[6] = {1, 2, 4, 6, 7, 8};
  std::uint8_t block[60];
  emulator_.CorruptNextReplies(1);
  emulator_.DropNextReplies(0);
  EXPECT_TRUE(bus_.SyncRead(kDxlPresentCurrent.address, 10, ids, 6, block).ok());
  EXPECT_EQ(bus_.retries(), 8);
  EXPECT_EQ(bus_.last_fault().failure, DxlFailure::kNone);
}

TEST_F(DynamixelBusTest, AClearErrorOnceTheRetriesAreUsedUp) {
  std::uint8_t data[10];
  const auto describe = [&] { return bus_.Describe(bus_.last_fault()); };
  emulator_.DropNextReplies(3);
  EXPECT_EQ(bus_.Read(4, kDxlPresentPosition.address, 4, data).code, StatusCode::kFailed);
  EXPECT_EQ(bus_.last_fault().failure, DxlFailure::kTimeout);
  EXPECT_NE(describe().find("servo ID 4: no status packet within 50 ms in reply to Read of 4 "
                            "bytes at address 132 (3 attempts)"),
            std::string::npos)
      << describe();
  emulator_.CorruptNextReplies(3);
  EXPECT_EQ(bus_.Read(4, kDxlPresentPosition.address, 4, data).code, StatusCode::kFailed);
  EXPECT_EQ(bus_.last_fault().failure, DxlFailure::kBadCrc);
  EXPECT_NE(describe().find("failed its CRC check"), std::string::npos) << describe();
  emulator_.MisaddressNextReplies(3);
  EXPECT_EQ(bus_.Read(4, kDxlPresentPosition.address, 4, data).code, StatusCode::kFailed);
  EXPECT_EQ(bus_.last_fault().failure, DxlFailure::kWrongId);
  EXPECT_NE(describe().find("servo ID 4: the status packet came from ID 5"), std::string::npos)
      << describe();
  emulator_.ShortenNextReplies(3);
  EXPECT_EQ(bus_.Read(4, kDxlPresentPosition.address, 4, data).code, StatusCode::kFailed);
  EXPECT_EQ(bus_.last_fault().failure, DxlFailure::kWrongLength);
  EXPECT_NE(describe().find("carried 3 parameter bytes, expected 4"), std::string::npos)
      << describe();
  // and the bus works again afterwards
  EXPECT_TRUE(bus_.Read(4, kDxlPresentPosition.address, 4, data).ok());
}

TEST_F(DynamixelBusTest, ASyncReadNamesTheFirstServoThatDidNotAnswer) {
  emulator_.SetAbsent(6, true);
  const std::uint8_t ids[6] = {1, 2, 4, 6, 7, 8};
  std::uint8_t block[60];
  const Status s = bus_.SyncRead(kDxlPresentCurrent.address, 10, ids, 6, block);
  EXPECT_EQ(s.code, StatusCode::kFailed);
  EXPECT_STREQ(s.detail, "dynamixel: a status packet from the wrong servo ID, on every attempt");
  // 7 answered where 6 was expected
  EXPECT_EQ(bus_.last_fault().id, 6);
  EXPECT_EQ(bus_.last_fault().received_id, 7);
  // at the end of the list, nobody answers instead: a timeout
  const std::uint8_t tail[3] = {1, 2, 6};
  EXPECT_EQ(bus_.SyncRead(kDxlPresentCurrent.address, 10, tail, 3, block).code,
            StatusCode::kFailed);
  EXPECT_EQ(bus_.last_fault().failure, DxlFailure::kTimeout);
  EXPECT_EQ(bus_.last_fault().id, 6);
}

TEST_F(DynamixelBusTest, AHardwareAlertDeliversTheDataAndNamesTheErrorBits) {
  emulator_.InjectHardwareError(2, 0x20);  // overload
  DxlPingInfo info;
  const Status s = bus_.Ping(2, &info);
  EXPECT_EQ(s.code, StatusCode::kFailed);
  EXPECT_EQ(info.model_number, 1120);  // the reply itself was good
  const DxlFault& f = bus_.last_fault();
  EXPECT_EQ(f.failure, DxlFailure::kHardwareAlert);
  EXPECT_EQ(f.attempts, 1);  // not retried: only a reboot clears it
  EXPECT_EQ(f.hardware_error_status, 0x20);
  const std::string text = bus_.Describe(f);
  EXPECT_NE(text.find("servo ID 2: the servo reports a hardware error (alert bit; Hardware Error "
                      "Status 0x20: overload); reboot"),
            std::string::npos)
      << text;
  EXPECT_TRUE(bus_.Reboot(2).ok() || bus_.last_fault().failure == DxlFailure::kHardwareAlert);
  EXPECT_TRUE(bus_.Ping(2, &info).ok());
}

// 200 pings on a bus with line noise, no retries: the emulator's noise and the bus's counts
struct NoisyPings {
  long corrupted{0}, lost{0}, failed_pings{0};
  DxlBusCounters counters;
};

NoisyPings PingThroughNoise(std::uint64_t seed) {
  testing::DynamixelEmulatorOptions options;
  options.reply_fault_probability = 0.2;
  options.seed = seed;
  DynamixelEmulator emulator(options);
  SerialPort port(emulator.port());
  DynamixelBus bus(&port, DynamixelBusConfig{0.05, 0});
  NoisyPings r;
  for (int k = 0; k < 200; ++k) {
    DxlPingInfo info;
    if (!bus.Ping(static_cast<std::uint8_t>(1 + k % 9), &info).ok()) ++r.failed_pings;
  }
  r.corrupted = emulator.corrupted_replies();
  r.lost = emulator.lost_replies();
  r.counters = bus.counters();
  return r;
}

TEST(DynamixelEmulatorNoise, ReplyFaultsAreDrawnFromTheSeedAndEachFailsItsAttempt) {
  const NoisyPings r = PingThroughNoise(7);
  // the n-th reply's fate depends on the seed alone
  const NoisyPings again = PingThroughNoise(7);
  EXPECT_EQ(again.corrupted, r.corrupted);
  EXPECT_EQ(again.lost, r.lost);
  const NoisyPings other = PingThroughNoise(8);
  EXPECT_NE(std::make_pair(other.corrupted, other.lost), std::make_pair(r.corrupted, r.lost));
  // 20 % of 200, half each
  EXPECT_GT(r.corrupted, 8);
  EXPECT_GT(r.lost, 8);
  EXPECT_LT(r.corrupted + r.lost, 75);
  // each corrupted or lost reply fails its ping (a machine too busy to answer in 50 ms fails
  // more), and every failure is counted under its cause
  EXPECT_GE(r.failed_pings, r.corrupted + r.lost);
  EXPECT_EQ(r.counters.failed, r.failed_pings);
  EXPECT_EQ(r.counters.transactions, 200);
  EXPECT_EQ(r.counters.garbled(), r.failed_pings);
  EXPECT_GE(r.counters.timeouts, r.lost);  // a corrupted length can leave it waiting too
}

TEST_F(DynamixelBusTest, ARestartedServoIsSilentThenBackWithItsRamReset) {
  bus_.WriteOrThrow(2, kDxlProfileVelocity.address, 4, 300);
  bus_.WriteOrThrow(2, kDxlTorqueEnable.address, 1, 1);
  bus_.WriteOrThrow(2, kDxlGoalPosition.address, 4, 2100);
  const std::uint32_t drive = emulator_.Register(2, kDxlDriveMode);
  emulator_.RebootServo(2, 0.3);
  EXPECT_TRUE(emulator_.Rebooting(2));
  DxlPingInfo info;
  EXPECT_EQ(bus_.Ping(2, &info).code, StatusCode::kFailed);
  EXPECT_EQ(bus_.last_fault().failure, DxlFailure::kTimeout);
  // its neighbours answer meanwhile
  EXPECT_TRUE(bus_.Ping(1, &info).ok());
  while (emulator_.Rebooting(2)) ::usleep(20000);
  EXPECT_TRUE(bus_.Ping(2, &info).ok());
  // RAM at its power-on values, EEPROM kept
  EXPECT_EQ(bus_.ReadOrThrow(2, kDxlTorqueEnable.address, 1), 0u);
  EXPECT_EQ(bus_.ReadOrThrow(2, kDxlProfileVelocity.address, 4), 0u);
  EXPECT_EQ(bus_.ReadOrThrow(2, kDxlGoalPosition.address, 4), 2048u);
  EXPECT_EQ(emulator_.Register(2, kDxlDriveMode), drive);
  EXPECT_EQ(emulator_.reboots(), 1);
  // a Reboot instruction restarts it the same way
  bus_.WriteOrThrow(2, kDxlProfileVelocity.address, 4, 300);
  EXPECT_TRUE(bus_.Reboot(2).ok());
  EXPECT_EQ(bus_.ReadOrThrow(2, kDxlProfileVelocity.address, 4), 0u);
  EXPECT_EQ(emulator_.reboots(), 2);
}

TEST_F(DynamixelBusTest, TransactionsAllocateNothing) {
  const std::uint8_t ids[6] = {1, 2, 4, 6, 7, 8};
  std::uint8_t block[72] = {};
  ASSERT_TRUE(bus_.SyncRead(kDxlPresentCurrent.address, 10, ids, 6, block).ok());  // warm up
  testing::AllocationCounter counter;
  for (int k = 0; k < 10; ++k) {
    ASSERT_TRUE(bus_.SyncRead(kDxlPresentCurrent.address, 10, ids, 6, block).ok());
    ASSERT_TRUE(bus_.SyncWrite(kDxlProfileAcceleration.address, 8, ids, 6, block).ok());
  }
  EXPECT_EQ(counter.count(), 0u);
}

TEST(DynamixelBusConfig, Validate) {
  EXPECT_EQ(DynamixelBusConfig{}.Validate(), "");
  EXPECT_EQ((DynamixelBusConfig{0.0, 2}).Validate(), "timeout_s must be in (0, 1] s");
  EXPECT_EQ((DynamixelBusConfig{0.01, 11}).Validate(), "max_retries must be in [0, 10]");
  SerialPort* no_port = nullptr;
  EXPECT_THROW(DynamixelBus bus(no_port, DynamixelBusConfig{-1.0, 2}), std::invalid_argument);
}

}  // namespace
}  // namespace teleop::app
