#pragma once
/// A Dynamixel Protocol 2.0 bus with the ViperX 300s's nine servos, on a pseudo-terminal: the code
/// under test opens port() (the slave side) as it would open /dev/ttyDXL, and a thread serves the
/// master side. Requests are split and decoded with DxlPacketStream / DecodeInstruction and
/// answered with EncodeStatus; replies go out in request order, one status packet per servo.
///
/// The servos (Interbotix's vx300s.yaml and servos_vx300s.csv, typed in here independently of the
/// backend's table): IDs, model numbers, Drive Modes (reverse on 2, 4, 7, velocity-based as after a
/// factory setup), Secondary IDs (3 → 2, 5 → 4) and position limits. Each has a control-table byte
/// array, addresses 0..146, with the XM defaults of the ROBOTIS e-Manual (XM540-W270, Control
/// Table) and the real servo's rules:
///   - read-only items (0..6, 70, 120..146) and addresses past 146 refuse writes: Access Error;
///   - EEPROM items (below 64) are writable only with torque off: Access Error;
///   - a Goal Position outside Min/Max Position Limit: Data Limit Error, nothing written;
///   - a servo whose Secondary ID is a master's ID executes the RAM part of that master's Write and
///     Sync Write without replying (and never answers a Read, Ping or Sync Read for it);
///   - Status Return Level 0 answers only Ping, 1 also reads, 2 (default) everything.
///
/// Motion, on the emulator's own clock (a steady clock, or a manual one the test advances): with
/// torque on, each Goal Position write plans from the present position and velocity to the goal.
/// Time-based (Drive Mode bit 2; ROBOTIS e-Manual, Control Table: Profile Velocity (112)): total
/// time t3 = Profile Velocity [ms], acceleration time t1 = min(Profile Acceleration, t3/2);
/// velocity ramps to the cruise velocity v_c = (D − v0·t1/2)/(t3 − t1) over t1, cruises, ramps to
/// zero over the last t1; t3 = 0 steps, t1 = 0 moves at constant D/t3. Velocity-based (bit 2
/// clear), simplified: constant speed Profile Velocity × 0.229 rpm, 0 = step. With torque off the
/// horn stays where it is; at torque on it plans to the Goal Position register from rest (so a
/// stale goal shows as a jump). Reverse mode (bit 0) reports position mirrored about tick 2048
/// (4096 − horn) and negates velocity and current; the horn's own angle is PhysicalTicks(). Present
/// Current is what the test sets: there is no load model.
///
/// Faults: corrupt the CRC of the next N replies, drop them, address them to the wrong ID or
/// shorten them; give a servo's replies an error byte (the request then is not executed), a
/// hardware error (alert bit on every reply, Hardware Error Status set, torque off, until a
/// Reboot), or make a servo absent (silent), at once or after a number of Sync Reads.
/// Line noise: with reply_fault_probability > 0 each reply is, with that probability, corrupted
/// (one byte after the header's 0xFF 0xFF 0xFD 0x00 flipped) or lost (not sent), half each, drawn
/// from a generator seeded with `seed`: the n-th reply's fate depends only on the seed and n.
/// A reboot (a Reboot instruction, or RebootServo: a power blip) restarts a servo as the ROBOTIS
/// e-Manual describes it (Protocol 2.0, Instruction Details: Reboot (0x08); XM540-W270, Control
/// Table: the RAM area, addresses 64 and above, takes its initial values at power-on): the servo
/// is silent for a while (it answers nothing and executes nothing), then back with every RAM item
/// at its power-on value (Torque Enable 0, Profile Acceleration / Velocity 0, Hardware Error
/// Status 0, Goal Position as at the emulator's start — deliberately stale, so a backend that
/// turns torque on without writing the goal first shows as a jump). The EEPROM items (Drive
/// Mode, Operating Mode, limits, IDs) are kept. The horn stays where it is (no gravity model).
///
/// Every public call is thread-safe. Serving allocates nothing, so a test may count the
/// allocations of the code under test while the emulator answers it.

#include <array>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <random>
#include <string>
#include <thread>

#include "app/hardware/dynamixel_control_table.h"
#include "app/hardware/dynamixel_protocol.h"
#include "core/types.h"

namespace teleop::testing {

struct DynamixelEmulatorOptions {
  /// Time moves only by AdvanceTime (deterministic tests); otherwise a steady clock.
  bool manual_clock{false};
  /// The arm's joint angles at start [rad] (URDF signs); the gripper starts at tick 2048.
  JointVector q_initial{JointVector::Zero()};
  std::uint8_t firmware_version{46};
  /// The chance that a reply is corrupted or lost (see the file comment), in [0, 1].
  double reply_fault_probability{0.0};
  /// Seeds the line noise.
  std::uint64_t seed{1};
  /// How long a servo stays silent after acknowledging a Reboot instruction [s, emulator clock].
  double reboot_silent_s{0.0};
};

class DynamixelEmulator {
 public:
  static constexpr int kServos = 9;

  /// Opens the pseudo-terminal and starts serving. Throws std::runtime_error if it cannot.
  explicit DynamixelEmulator(const DynamixelEmulatorOptions& options = {});
  ~DynamixelEmulator();
  DynamixelEmulator(const DynamixelEmulator&) = delete;
  DynamixelEmulator& operator=(const DynamixelEmulator&) = delete;

  /// The slave side's path, e.g. /dev/pts/7.
  const std::string& port() const { return port_; }

  /// Returns once every byte written to the port before the call has been served: a barrier
  /// packet (a Ping of ID 252, which no servo has) goes through the same queue. Every call
  /// below makes it first, so a Sync Write, which has no reply, has taken effect when a test
  /// looks, sets a fault or moves the clock. Throws std::runtime_error if the serving thread does
  /// not get there within 5 s.
  void Settle() const;

  /// Moves the manual clock on by dt_s [s].
  void AdvanceTime(double dt_s);
  double now_s() const;

  /// Servo `id` (1–9, its ID at start) as the bus would read it now (live items evaluated).
  std::uint32_t Register(int id, const app::DxlItem& item) const;
  /// Sets an item directly, bypassing the access rules (test setup: a wrong model, a stale goal).
  void SetRegister(int id, const app::DxlItem& item, std::uint32_t value);
  /// Present Position as reported (signed).
  std::int32_t PresentPosition(int id) const;
  /// The horn's position in the servo's normal direction [tick] (not mirrored, not rounded).
  double PhysicalTicks(int id) const;
  /// Present Current in the normal direction [2.69 mA units]; reported negated in reverse mode.
  void SetPhysicalCurrent(int id, std::int16_t current);

  /// Requests received, by instruction.
  long Count(app::DxlInstruction instruction) const;
  /// Sync Writes whose block covers Goal Position (116).
  long goal_sync_writes() const;
  /// Reply packets sent (the corrupted ones included, the lost ones not).
  long replies() const;
  /// Replies the line noise corrupted, and lost (reply_fault_probability).
  long corrupted_replies() const;
  long lost_replies() const;
  /// Reboots so far (instructions and RebootServo).
  long reboots() const;

  void CorruptNextReplies(int n);
  void DropNextReplies(int n);
  /// The next n replies carry the servo's ID + 1 (a reply that looks like another servo's).
  void MisaddressNextReplies(int n);
  /// The next n replies lose their last parameter byte (well formed, wrong length).
  void ShortenNextReplies(int n);
  /// Servo `id` stops answering once n more Sync Reads have been served (a fault mid-run).
  void MakeAbsentAfterSyncReads(int id, int n);
  /// The next `replies` replies of servo `id` (−1: all, until called again with 0) carry ERR =
  /// `error`; a non-zero error number means the request was not executed.
  void SetStatusError(int id, std::uint8_t error, int replies = -1);
  /// A hardware error (Hardware Error Status bits): torque off, alert bit on every reply until
  /// a Reboot.
  void InjectHardwareError(int id, std::uint8_t hardware_error_status);
  void SetAbsent(int id, bool absent);
  /// Servo `id` restarts now, as after a power blip: torque off and RAM reset at once, silent for
  /// silent_s [s on the emulator's clock], then answering again (see the file comment).
  void RebootServo(int id, double silent_s);
  /// Whether servo `id` is still silent after a reboot.
  bool Rebooting(int id) const;

 private:
  struct Servo {
    std::uint8_t start_id{0};
    std::array<std::uint8_t, app::kDxlTableSize> table{};
    bool absent{false};
    // the horn's motion in its normal direction [tick, tick/s]: a plan started at t0_s
    double t0_s{0.0}, q0{0.0}, v0{0.0}, goal{0.0}, v_cruise{0.0}, t1_s{0.0}, t3_s{0.0};
    std::int16_t current{0};
    std::uint8_t error{0};
    int error_replies{0};
    // silent until then after a reboot [s, emulator clock]
    double silent_until_s{-1.0};
    // the RAM items at power-on (addresses kDxlRamStart..)
    std::array<std::uint8_t, app::kDxlTableSize - app::kDxlRamStart> ram_at_power_on{};
  };

  void Serve();
  void Handle(const app::DxlPacket& packet);
  // executes a write of n bytes at `address`; returns the error number (0 = written)
  std::uint8_t ApplyWrite(Servo* s, std::uint16_t address, const std::uint8_t* data, std::size_t n,
                          bool as_shadow);
  void Reply(Servo* s, std::uint8_t error, const std::uint8_t* params, std::size_t n);
  // a reply with the servo's injected error; false if the request must not be executed
  bool Injected(Servo* s, std::uint8_t* error);
  Servo* Find(std::uint8_t id);
  // absent, or silent after a reboot
  bool Silent(const Servo& s) const;
  // torque off, RAM items at their power-on values, silent for silent_s
  void Restart(Servo* s, double silent_s);
  // the line noise's draw in [0, 1)
  double Draw();
  void Refresh(Servo* s) const;  // live items at now
  void Evaluate(const Servo& s, double t_s, double* q, double* v) const;
  void Plan(Servo* s, double t_s, double goal);
  void Freeze(Servo* s, double t_s);
  double Now() const;  // under the lock
  const Servo& At(int id) const;
  Servo& At(int id);

  DynamixelEmulatorOptions options_;
  std::string port_;
  int master_fd_{-1};
  int slave_fd_{-1};
  int wake_[2]{-1, -1};
  std::thread thread_;

  mutable std::mutex mutex_;
  mutable std::condition_variable settled_;
  mutable long barriers_sent_{0};
  long barriers_served_{0};
  mutable std::array<Servo, kServos> servos_;
  double manual_time_s_{0.0};
  std::int64_t start_ns_{0};
  std::array<long, 256> counts_{};
  long goal_sync_writes_{0};
  long replies_{0};
  int corrupt_{0};
  int drop_{0};
  int misaddress_{0};
  int shorten_{0};
  int absent_after_id_{0};
  int absent_after_sync_reads_{0};
  std::mt19937_64 noise_;
  long corrupted_{0};
  long lost_{0};
  long reboots_{0};
  app::DxlPacketStream stream_{app::DxlPacketStream::Kind::kInstruction};
  app::DxlPacket request_;
  app::DxlBytes reply_;
  std::array<std::uint8_t, app::kDxlMaxPacketBytes> read_buffer_{};
};

}  // namespace teleop::testing
