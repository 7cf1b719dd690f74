// Dynamixel Protocol 2.0 packets: the CRC, the worked examples of the ROBOTIS e-Manual (Protocol
// 2.0, Instruction Details) and a few computed ones byte for byte, byte stuffing, and a decoder
// that survives truncated, corrupted and random input.
#include "app/hardware/dynamixel_protocol.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "app/hardware/dynamixel_control_table.h"
#include "tests/support/allocation_counter.h"

namespace teleop::app {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes ToVector(const DxlBytes& b) { return Bytes(b.data.begin(), b.data.begin() + b.size); }

Bytes Params(const DxlPacket& p) { return Bytes(p.params.begin(), p.params.begin() + p.n_params); }

// the bitwise form of the CRC (polynomial 0x8005, initial 0, most significant bit first), an
// independent reference for the table form
std::uint16_t BitwiseCrc(const Bytes& bytes) {
  unsigned crc = 0;
  for (std::uint8_t byte : bytes) {
    crc ^= unsigned{byte} << 8;
    for (int bit = 0; bit < 8; ++bit) crc = (crc & 0x8000u) ? (crc << 1) ^ 0x8005u : crc << 1;
    crc &= 0xFFFFu;
  }
  return static_cast<std::uint16_t>(crc);
}

DxlPacket DecodeStatusOk(const Bytes& bytes) {
  DxlPacket p;
  const DxlDecodeResult r = DecodeStatus(bytes.data(), bytes.size(), &p);
  EXPECT_EQ(r.status, DxlDecodeStatus::kOk) << ToString(r.status);
  EXPECT_EQ(r.start, 0u);
  EXPECT_EQ(r.consumed, bytes.size());
  return p;
}

DxlPacket DecodeInstructionOk(const Bytes& bytes) {
  DxlPacket p;
  const DxlDecodeResult r = DecodeInstruction(bytes.data(), bytes.size(), &p);
  EXPECT_EQ(r.status, DxlDecodeStatus::kOk) << ToString(r.status);
  EXPECT_EQ(r.consumed, bytes.size());
  return p;
}

TEST(DynamixelCrc, CheckValueAndTableEntries) {
  const Bytes check = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(Crc16(check.data(), check.size()), 0xFEE8);  // CRC-16/BUYPASS (RevEng catalogue)
  // table[0..7] of the ROBOTIS SDK (DynamixelSDK protocol2_packet_handler.cpp, updateCRC; the
  // ROBOTIS e-Manual, CRC Calculation): the CRC of the single byte n
  const std::uint16_t table[8] = {0x0000, 0x8005, 0x800F, 0x000A, 0x801B, 0x001E, 0x0014, 0x8011};
  for (std::uint8_t n = 0; n < 8; ++n) EXPECT_EQ(Crc16(&n, 1), table[n]) << int{n};
  // continuing from a partial CRC is the same as one pass
  EXPECT_EQ(Crc16(check.data() + 4, 5, Crc16(check.data(), 4)), 0xFEE8);
}

TEST(DynamixelCrc, TableFormEqualsTheBitwiseFormOnRandomInputs) {
  std::mt19937_64 rng(20240710);
  std::uniform_int_distribution<int> byte(0, 255), length(0, 300);
  for (int trial = 0; trial < 1000; ++trial) {
    Bytes data(length(rng));
    for (auto& b : data) b = static_cast<std::uint8_t>(byte(rng));
    ASSERT_EQ(Crc16(data.data(), data.size()), BitwiseCrc(data)) << trial;
  }
}

// ---- worked examples as exact bytes: the ROBOTIS e-Manual's (Protocol 2.0, Instruction Details)
// and computed ones (their CRCs are BitwiseCrc's) ----

TEST(DynamixelPacketExamples, Ping) {
  DxlBytes b;
  ASSERT_TRUE(EncodePing(1, &b));
  // e-Manual, Ping example 1: Ping ID 1
  EXPECT_EQ(ToVector(b), (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x03, 0x00, 0x01, 0x19, 0x4E}));
  ASSERT_TRUE(EncodePing(kDxlBroadcastId, &b));
  // e-Manual, Ping example 2: Ping broadcast
  EXPECT_EQ(ToVector(b), (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x03, 0x00, 0x01, 0x31, 0x42}));
  const DxlPacket p = DecodeInstructionOk(ToVector(b));
  EXPECT_EQ(p.id, 0xFE);
  EXPECT_EQ(p.instruction, 0x01);
  EXPECT_EQ(p.n_params, 0u);
}

TEST(DynamixelPacketExamples, PingStatusCarriesModelAndFirmware) {
  // e-Manual, Ping example 1: the status from ID 1 (XM430-W210, model 1030, firmware 38)
  const Bytes bytes = {0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x07, 0x00,
                       0x55, 0x00, 0x06, 0x04, 0x26, 0x65, 0x5D};
  const DxlPacket p = DecodeStatusOk(bytes);
  EXPECT_EQ(p.id, 1);
  EXPECT_TRUE(p.is_status());
  EXPECT_EQ(p.error, 0);
  ASSERT_EQ(p.n_params, 3u);
  EXPECT_EQ(GetLittleEndian(p.params.data(), 2), 1030u);
  EXPECT_EQ(p.params[2], 38);
  DxlBytes b;
  ASSERT_TRUE(EncodeStatus(1, 0, p.params.data(), 3, &b));
  EXPECT_EQ(ToVector(b), bytes);
}

TEST(DynamixelPacketExamples, ReadPresentPositionAndItsStatus) {
  DxlBytes b;
  ASSERT_TRUE(EncodeRead(1, kDxlPresentPosition.address, 4, &b));
  // e-Manual, Read example: Read Present Position (132, 4 B) ID 1
  EXPECT_EQ(ToVector(b), (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x07, 0x00, 0x02, 0x84, 0x00, 0x04,
                                0x00, 0x1D, 0x15}));
  // e-Manual, Read example: its status, value 166
  const Bytes status = {0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x08, 0x00, 0x55,
                        0x00, 0xA6, 0x00, 0x00, 0x00, 0x8C, 0xC0};
  const DxlPacket p = DecodeStatusOk(status);
  ASSERT_EQ(p.n_params, 4u);
  EXPECT_EQ(GetLittleEndian(p.params.data(), 4), 166u);
  std::uint8_t value[4];
  PutLittleEndian(166, 4, value);
  ASSERT_TRUE(EncodeStatus(1, 0, value, 4, &b));
  EXPECT_EQ(ToVector(b), status);
}

TEST(DynamixelPacketExamples, WritesOfSingleItems) {
  DxlBytes b;
  std::uint8_t data[4];
  PutLittleEndian(512, 4, data);
  ASSERT_TRUE(EncodeWrite(1, kDxlGoalPosition.address, data, 4, &b));
  // e-Manual, Write example: Write Goal Position 512 to ID 1
  EXPECT_EQ(ToVector(b), (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x09, 0x00, 0x03, 0x74, 0x00, 0x00,
                                0x02, 0x00, 0x00, 0xCA, 0x89}));
  const std::uint8_t one = 1;
  ASSERT_TRUE(EncodeWrite(1, kDxlTorqueEnable.address, &one, 1, &b));
  // computed: Torque Enable = 1 (64) on ID 1
  EXPECT_EQ(ToVector(b),
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x06, 0x00, 0x03, 0x40, 0x00, 0x01, 0xDB, 0x66}));
  const std::uint8_t four = 4;
  ASSERT_TRUE(EncodeWrite(1, kDxlDriveMode.address, &four, 1, &b));
  // computed: Drive Mode = 4 (time-based, normal) on ID 1
  EXPECT_EQ(ToVector(b),
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x06, 0x00, 0x03, 0x0A, 0x00, 0x04, 0x4E, 0xE3}));
  PutLittleEndian(300, 4, data);
  ASSERT_TRUE(EncodeWrite(1, kDxlProfileAcceleration.address, data, 4, &b));
  // computed: Profile Acceleration = 300 ms (108) on ID 1
  EXPECT_EQ(ToVector(b), (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x09, 0x00, 0x03, 0x6C, 0x00, 0x2C,
                                0x01, 0x00, 0x00, 0xE1, 0x39}));
  PutLittleEndian(2000, 4, data);
  ASSERT_TRUE(EncodeWrite(2, kDxlProfileVelocity.address, data, 4, &b));
  // computed: Profile Velocity = 2000 ms (112) on ID 2
  const Bytes velocity = {0xFF, 0xFF, 0xFD, 0x00, 0x02, 0x09, 0x00, 0x03,
                          0x70, 0x00, 0xD0, 0x07, 0x00, 0x00, 0x90, 0x89};
  EXPECT_EQ(ToVector(b), velocity);
  const DxlPacket p = DecodeInstructionOk(velocity);
  EXPECT_EQ(p.id, 2);
  EXPECT_EQ(p.instruction, static_cast<std::uint8_t>(DxlInstruction::kWrite));
  EXPECT_EQ(Params(p), (Bytes{0x70, 0x00, 0xD0, 0x07, 0x00, 0x00}));
}

TEST(DynamixelPacketExamples, StatusWithoutErrorOrDataAndReboot) {
  DxlBytes b;
  ASSERT_TRUE(EncodeStatus(1, 0, nullptr, 0, &b));
  // e-Manual, Write example: its status, no error, no data (ID 1)
  const Bytes status = {0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x04, 0x00, 0x55, 0x00, 0xA1, 0x0C};
  EXPECT_EQ(ToVector(b), status);
  EXPECT_EQ(DecodeStatusOk(status).n_params, 0u);
  ASSERT_TRUE(EncodeReboot(1, &b));
  // e-Manual, Reboot example: Reboot ID 1
  EXPECT_EQ(ToVector(b), (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x03, 0x00, 0x08, 0x2F, 0x4E}));
}

TEST(DynamixelPacketExamples, SyncReadSyncWriteAndBulkRead) {
  DxlBytes b;
  const std::uint8_t two[2] = {1, 2};
  ASSERT_TRUE(EncodeSyncRead(kDxlPresentPosition.address, 4, two, 2, &b));
  // e-Manual, Sync Read example: Sync Read 132/4 B from IDs 1, 2
  EXPECT_EQ(ToVector(b), (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x09, 0x00, 0x82, 0x84, 0x00, 0x04,
                                0x00, 0x01, 0x02, 0xCE, 0xFA}));
  const std::uint8_t nine[9] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  ASSERT_TRUE(EncodeSyncRead(kDxlPresentCurrent.address, 12, nine, 9, &b));
  // computed: Sync Read 126/12 B (Interbotix joint-state block), IDs 1–9
  EXPECT_EQ(ToVector(b),
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x10, 0x00, 0x82, 0x7E, 0x00, 0x0C, 0x00,
                   0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08, 0x09, 0x38, 0x58}));
  std::uint8_t goals[8];
  PutLittleEndian(150, 4, goals);
  PutLittleEndian(170, 4, goals + 4);
  ASSERT_TRUE(EncodeSyncWrite(kDxlGoalPosition.address, 4, two, 2, goals, &b));
  // e-Manual, Sync Write example: Goal Position ID1 = 150, ID2 = 170
  const Bytes sync_write = {0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x11, 0x00, 0x83, 0x74, 0x00, 0x04, 0x00,
                            0x01, 0x96, 0x00, 0x00, 0x00, 0x02, 0xAA, 0x00, 0x00, 0x00, 0x82, 0x87};
  EXPECT_EQ(ToVector(b), sync_write);
  const DxlPacket p = DecodeInstructionOk(sync_write);
  EXPECT_EQ(p.instruction, static_cast<std::uint8_t>(DxlInstruction::kSyncWrite));
  EXPECT_EQ(p.n_params, 14u);
  const std::uint8_t bulk[10] = {0x01, 0x90, 0x00, 0x02, 0x00, 0x02, 0x92, 0x00, 0x01, 0x00};
  ASSERT_TRUE(EncodeInstruction(kDxlBroadcastId, DxlInstruction::kBulkRead, bulk, 10, &b));
  // e-Manual, Bulk Read example: ID1 144/2 B, ID2 146/1 B
  EXPECT_EQ(ToVector(b), (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x0D, 0x00, 0x92, 0x01, 0x90,
                                0x00, 0x02, 0x00, 0x02, 0x92, 0x00, 0x01, 0x00, 0x1A, 0x05}));
}

TEST(DynamixelPacketExamples, StuffingOfAHeaderInsideTheParameters) {
  DxlBytes b;
  const std::uint8_t data[4] = {0xFF, 0xFF, 0xFD, 0x00};
  ASSERT_TRUE(EncodeWrite(1, kDxlGoalPosition.address, data, 4, &b));
  // computed (e-Manual, Packet Process: byte stuffing): Write 116 with data FF FF FD 00, ID 1:
  // LEN becomes 0x0A, CRC over the stuffed bytes
  const Bytes stuffed = {0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x0A, 0x00, 0x03, 0x74,
                         0x00, 0xFF, 0xFF, 0xFD, 0xFD, 0x00, 0x21, 0xE7};
  EXPECT_EQ(ToVector(b), stuffed);
  const DxlPacket p = DecodeInstructionOk(stuffed);
  EXPECT_EQ(Params(p), (Bytes{0x74, 0x00, 0xFF, 0xFF, 0xFD, 0x00}));  // the FD removed again
}

TEST(DynamixelControlTable, AddressesAndConversionsOfTheFactSheet) {
  // ROBOTIS e-Manual, XM540-W270 / XM430-W350, Control Table
  EXPECT_EQ(kDxlModelNumber.address, 0);
  EXPECT_EQ(kDxlDriveMode.address, 10);
  EXPECT_EQ(kDxlOperatingMode.address, 11);
  EXPECT_EQ(kDxlSecondaryId.address, 12);
  EXPECT_EQ(kDxlMaxPositionLimit.address, 48);
  EXPECT_EQ(kDxlMinPositionLimit.address, 52);
  EXPECT_EQ(kDxlTorqueEnable.address, 64);
  EXPECT_EQ(kDxlHardwareErrorStatus.address, 70);
  EXPECT_EQ(kDxlProfileAcceleration.address, 108);
  EXPECT_EQ(kDxlProfileVelocity.address, 112);
  EXPECT_EQ(kDxlGoalPosition.address, 116);
  EXPECT_EQ(kDxlPresentCurrent.address, 126);
  EXPECT_EQ(kDxlPresentVelocity.address, 128);
  EXPECT_EQ(kDxlPresentPosition.address, 132);
  EXPECT_EQ(kXm540W270Model, 1120);
  EXPECT_EQ(kXm430W350Model, 1020);
  // DynamixelWorkbench's XM conversions: 2π/4096 = 0.00153398 rad per tick, 0.229 rpm =
  // 0.0239808 rad/s per unit
  EXPECT_NEAR(kDxlRadPerTick, 0.00153398, 1e-8);
  EXPECT_NEAR(kDxlRadPerSPerVelocityUnit, 0.0239808, 1e-7);
  EXPECT_EQ(kDxlAmpsPerCurrentUnit, 0.00269);
}

// ---- stuffing and decoding properties ----

// random parameters rich in FF and FD, so that stuffing patterns are frequent
Bytes RandomParams(std::mt19937_64& rng, int max_length) {
  std::uniform_int_distribution<int> length(0, max_length), pick(0, 9), any(0, 255);
  Bytes params(length(rng));
  for (auto& b : params) {
    const int k = pick(rng);
    b = k < 4 ? 0xFF : k < 7 ? 0xFD : k < 8 ? 0x00 : static_cast<std::uint8_t>(any(rng));
  }
  return params;
}

TEST(DynamixelStuffing, RoundTripOfRandomPacketsOfBothKinds) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> id(0, 252), err(0, 255);
  int stuffed_packets = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const Bytes params = RandomParams(rng, 40);
    const std::uint8_t servo = static_cast<std::uint8_t>(id(rng));
    const std::uint8_t error = static_cast<std::uint8_t>(err(rng));
    DxlBytes status, instruction;
    ASSERT_TRUE(EncodeStatus(servo, error, params.data(), params.size(), &status));
    ASSERT_TRUE(EncodeInstruction(servo, DxlInstruction::kWrite, params.data(), params.size(),
                                  &instruction));
    for (const DxlBytes* b : {&status, &instruction}) {
      // LEN counts everything after it; no header appears anywhere but at the start
      EXPECT_EQ(GetLittleEndian(b->data.data() + 5, 2), b->size - 7);
      for (std::size_t k = 1; k + 4 <= b->size; ++k) {
        ASSERT_FALSE(b->data[k] == 0xFF && b->data[k + 1] == 0xFF && b->data[k + 2] == 0xFD &&
                     b->data[k + 3] == 0x00)
            << trial << " at " << k;
      }
    }
    stuffed_packets += status.size > 11 + params.size();
    const DxlPacket s = DecodeStatusOk(ToVector(status));
    EXPECT_EQ(s.id, servo);
    EXPECT_EQ(s.error, error);
    ASSERT_EQ(Params(s), params) << trial;
    const DxlPacket i = DecodeInstructionOk(ToVector(instruction));
    EXPECT_EQ(i.instruction, static_cast<std::uint8_t>(DxlInstruction::kWrite));
    ASSERT_EQ(Params(i), params) << trial;
  }
  EXPECT_GT(stuffed_packets, 300);  // the inputs did exercise stuffing
}

TEST(DynamixelStuffing, APatternSpanningTheErrorByteAndTheParameters) {
  // ERR = FF followed by FF FD: the pattern starts in ERR, so the stuffing FD comes after it
  const std::uint8_t params[2] = {0xFF, 0xFD};
  DxlBytes b;
  ASSERT_TRUE(EncodeStatus(3, 0xFF, params, 2, &b));
  EXPECT_EQ(b.size, 14u);  // 11 + 2 parameters + 1 stuffing byte
  EXPECT_EQ(b.data[11], 0xFD);
  const DxlPacket p = DecodeStatusOk(ToVector(b));
  EXPECT_EQ(p.error, 0xFF);
  EXPECT_EQ(Params(p), (Bytes{0xFF, 0xFD}));
}

TEST(DynamixelDecoder, ErrorByteNamesTheAlertAndTheErrorNumber) {
  DxlBytes b;
  ASSERT_TRUE(EncodeStatus(5, kDxlAlertBit | 0x04, nullptr, 0, &b));
  const DxlPacket p = DecodeStatusOk(ToVector(b));
  EXPECT_TRUE(p.alert());
  EXPECT_EQ(p.error_number(), 0x04);
  EXPECT_STREQ(DxlErrorName(p.error), "Data Range Error");
  EXPECT_STREQ(DxlErrorName(0x07), "Access Error");
  EXPECT_STREQ(DxlErrorName(0x00), "no error");
  EXPECT_STREQ(DxlErrorName(0x80 | 0x55), "unknown error number");
}

TEST(DynamixelDecoder, EveryPrefixOfAPacketIsTruncatedAndKeepsItsBytes) {
  const Bytes status = {0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x08, 0x00, 0x55,
                        0x00, 0xA6, 0x00, 0x00, 0x00, 0x8C, 0xC0};
  DxlPacket p;
  for (std::size_t n = 0; n < status.size(); ++n) {
    const DxlDecodeResult r = DecodeStatus(status.data(), n, &p);
    if (n < 4) {
      // FF, FF FF, FF FF FD could still become a header: nothing may be dropped
      EXPECT_EQ(r.status, DxlDecodeStatus::kNoHeader) << n;
    } else {
      EXPECT_EQ(r.status, DxlDecodeStatus::kTruncated) << n;
      EXPECT_EQ(r.start, 0u);
    }
    EXPECT_EQ(r.consumed, 0u) << n;
  }
}

TEST(DynamixelDecoder, EverySingleByteCorruptionIsDetected) {
  const Bytes status = {0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x08, 0x00, 0x55,
                        0x00, 0xA6, 0x00, 0x00, 0x00, 0x8C, 0xC0};
  DxlPacket p;
  int cases = 0;
  for (std::size_t k = 0; k < status.size(); ++k) {
    for (int value = 0; value < 256; ++value) {
      if (value == status[k]) continue;
      Bytes bad = status;
      bad[k] = static_cast<std::uint8_t>(value);
      const DxlDecodeResult r = DecodeStatus(bad.data(), bad.size(), &p);
      ++cases;
      ASSERT_NE(r.status, DxlDecodeStatus::kOk) << "byte " << k << " = " << value;
      ASSERT_LE(r.consumed, bad.size());
      if (k >= 7) {
        // INST, ERR, parameters and CRC are covered by the CRC-16: a single changed byte fails it
        EXPECT_EQ(r.status, DxlDecodeStatus::kBadCrc) << "byte " << k << " = " << value;
      } else if (k == 4) {
        EXPECT_TRUE(r.status == DxlDecodeStatus::kBadId || r.status == DxlDecodeStatus::kBadCrc)
            << value;
      } else if (k >= 5) {
        EXPECT_TRUE(r.status == DxlDecodeStatus::kBadLength ||
                    r.status == DxlDecodeStatus::kTruncated || r.status == DxlDecodeStatus::kBadCrc)
            << "byte " << k << " = " << value << ": " << ToString(r.status);
      } else {
        EXPECT_EQ(r.status, DxlDecodeStatus::kNoHeader) << "byte " << k << " = " << value;
      }
    }
  }
  EXPECT_EQ(cases, 15 * 255);
}

Bytes WithCrc(Bytes bytes) {
  const std::uint16_t crc = Crc16(bytes.data(), bytes.size());
  bytes.push_back(crc & 0xFF);
  bytes.push_back(crc >> 8);
  return bytes;
}

TEST(DynamixelDecoder, PreciseReasons) {
  DxlPacket p;
  const auto decode = [&](const Bytes& b) { return DecodeStatus(b.data(), b.size(), &p); };
  // LEN 2: below INST + CRC
  EXPECT_EQ(decode(WithCrc({0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x02, 0x00})).status,
            DxlDecodeStatus::kBadLength);
  // LEN 3 is enough for an instruction, but a status needs its ERR byte
  EXPECT_EQ(decode(WithCrc({0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x03, 0x00, 0x55})).status,
            DxlDecodeStatus::kBadLength);
  // a LEN beyond any real packet is rejected at once, not waited for
  const DxlDecodeResult huge = decode({0xFF, 0xFF, 0xFD, 0x00, 0x01, 0xFF, 0xFF, 0x55});
  EXPECT_EQ(huge.status, DxlDecodeStatus::kBadLength);
  EXPECT_EQ(huge.consumed, 1u);  // the search resumes behind the first header byte
  // reserved IDs, and a status from the broadcast ID
  EXPECT_EQ(decode({0xFF, 0xFF, 0xFD, 0x00, 0xFD}).status, DxlDecodeStatus::kBadId);
  EXPECT_EQ(decode(WithCrc({0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x04, 0x00, 0x55, 0x00})).status,
            DxlDecodeStatus::kBadId);
  // FF FF FD inside without its stuffing FD
  EXPECT_EQ(decode(WithCrc({0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x08, 0x00, 0x55, 0x00, 0xFF, 0xFF, 0xFD,
                            0x01}))
                .status,
            DxlDecodeStatus::kBadStuffing);
  // the two kinds do not pass for each other
  const Bytes ping = {0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x03, 0x00, 0x01, 0x19, 0x4E};
  const DxlDecodeResult not_status = decode(ping);
  EXPECT_EQ(not_status.status, DxlDecodeStatus::kNotStatus);
  EXPECT_EQ(not_status.consumed, ping.size());  // skipped whole: an echo of a request
  const Bytes status = {0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x04, 0x00, 0x55, 0x00, 0xA1, 0x0C};
  EXPECT_EQ(DecodeInstruction(status.data(), status.size(), &p).status,
            DxlDecodeStatus::kNotInstruction);
  // garbage in front is skipped, and said so
  Bytes noisy = {0x12, 0xFF, 0x00, 0xFF, 0xFF};
  noisy.insert(noisy.end(), status.begin(), status.end());
  const DxlDecodeResult r = decode(noisy);
  EXPECT_EQ(r.status, DxlDecodeStatus::kOk);
  EXPECT_EQ(r.start, 5u);
  EXPECT_EQ(r.consumed, noisy.size());
  // nothing but garbage: all of it can go except a possible header start
  const Bytes tail = {0x00, 0x13, 0xFF, 0xFF, 0xFD};
  EXPECT_EQ(decode(tail).consumed, 2u);
}

TEST(DynamixelDecoder, RandomBytesNeverBreakTheInvariants) {
  // FuzzDecodeStatus aborts the test binary if any invariant breaks
  std::mt19937_64 rng(99);
  std::uniform_int_distribution<int> length(0, 200), any(0, 255), pick(0, 5);
  for (int trial = 0; trial < 1000; ++trial) {
    Bytes data(length(rng));
    for (auto& b : data) {
      const int k = pick(rng);
      b = k == 0 ? 0xFF : k == 1 ? 0xFD : static_cast<std::uint8_t>(any(rng));
    }
    // half of the inputs get real packets spliced in
    if (trial % 2 == 0) {
      DxlBytes packet;
      const Bytes params = RandomParams(rng, 12);
      EncodeStatus(static_cast<std::uint8_t>(trial % 253), 0, params.data(), params.size(),
                   &packet);
      const std::size_t at = data.empty() ? 0 : static_cast<std::size_t>(any(rng)) % data.size();
      data.insert(data.begin() + at, packet.data.begin(), packet.data.begin() + packet.size);
    }
    FuzzDecodeStatus(data.data(), data.size());
    DxlPacket p;
    const DxlDecodeResult r = DecodeStatus(data.data(), data.size(), &p);
    ASSERT_LE(r.start, data.size());
    ASSERT_LE(r.consumed, data.size());
  }
}

TEST(DynamixelPacketStream, SplitsASyncReadReplyWithNoiseAndACorruptPacket) {
  Bytes stream = {0x00, 0xFF, 0x42};  // line noise before the first reply
  Bytes expected_params[6];
  for (std::uint8_t id = 1; id <= 6; ++id) {
    Bytes params(10);
    for (std::size_t k = 0; k < params.size(); ++k)
      params[k] = static_cast<std::uint8_t>(id * 16 + k);
    params[3] = 0xFF;  // and some stuffing
    params[4] = 0xFF;
    params[5] = 0xFD;
    expected_params[id - 1] = params;
    DxlBytes b;
    ASSERT_TRUE(EncodeStatus(id, 0, params.data(), params.size(), &b));
    Bytes packet = ToVector(b);
    if (id == 4) packet[packet.size() - 1] ^= 0x01;  // a corrupted CRC
    stream.insert(stream.end(), packet.begin(), packet.end());
    if (id == 2) stream.insert(stream.end(), {0xFF, 0xFF, 0x00});  // noise in between
  }
  // fed one byte at a time, as a slow port would deliver it
  DxlPacketStream splitter;
  DxlPacket p;
  std::vector<int> ids;
  int bad_crc = 0;
  for (std::uint8_t byte : stream) {
    ASSERT_EQ(splitter.Append(&byte, 1), 1u);
    while (true) {
      const DxlDecodeStatus s = splitter.Next(&p);
      if (s == DxlDecodeStatus::kNoHeader || s == DxlDecodeStatus::kTruncated) break;
      if (s == DxlDecodeStatus::kBadCrc) {
        ++bad_crc;
        continue;
      }
      ASSERT_EQ(s, DxlDecodeStatus::kOk);
      ids.push_back(p.id);
      EXPECT_EQ(Params(p), expected_params[p.id - 1]);
    }
  }
  EXPECT_EQ(ids, (std::vector<int>{1, 2, 3, 5, 6}));
  EXPECT_EQ(bad_crc, 1);
  EXPECT_EQ(splitter.buffered(), 0u);
}

TEST(DynamixelPacketStream, AlwaysHasRoomAfterAskingForMore) {
  // a header claiming the longest packet, then nothing: the stream waits with room to spare
  DxlPacketStream splitter;
  DxlPacket p;
  const std::uint16_t length = kDxlMaxPacketBytes - 7;
  const std::uint8_t header[8] = {0xFF, 0xFF, 0xFD, 0x00, 0x01, length & 0xFF, length >> 8, 0x55};
  ASSERT_EQ(splitter.Append(header, 8), 8u);
  ASSERT_EQ(splitter.Next(&p), DxlDecodeStatus::kTruncated);
  const Bytes filler(kDxlMaxPacketBytes, 0x00);
  EXPECT_EQ(splitter.Append(filler.data(), filler.size()), filler.size());
  EXPECT_EQ(splitter.Next(&p), DxlDecodeStatus::kBadCrc);
}

TEST(DynamixelProtocol, EncodingAndDecodingAllocateNothing) {
  DxlBytes b;
  DxlPacket p;
  DxlPacketStream splitter;
  const std::uint8_t ids[6] = {1, 2, 4, 6, 7, 8};
  std::uint8_t data[72] = {};
  testing::AllocationCounter counter;
  EncodeSyncWrite(kDxlProfileAcceleration.address, 12, ids, 6, data, &b);
  DecodeInstruction(b.data.data(), b.size, &p);
  EncodeStatus(1, 0, data, 10, &b);
  splitter.Append(b.data.data(), b.size);
  splitter.Next(&p);
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_EQ(p.n_params, 10u);
}

TEST(DynamixelProtocol, EncodersRefuseWhatCannotBeSent) {
  DxlBytes b;
  EXPECT_FALSE(EncodePing(0xFD, &b));  // reserved ID
  EXPECT_EQ(b.size, 0u);
  EXPECT_FALSE(EncodeStatus(kDxlBroadcastId, 0, nullptr, 0, &b));  // status from no one
  const Bytes big(kDxlMaxPacketBytes, 0x11);
  EXPECT_FALSE(EncodeWrite(1, 0, big.data(), big.size(), &b));
  EXPECT_EQ(b.size, 0u);
}

}  // namespace
}  // namespace teleop::app
