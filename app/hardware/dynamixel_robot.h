#pragma once
/// DynamixelRobot: the RobotBackend of the real ViperX 300s, nine Dynamixel X servos on one
/// Protocol 2.0 bus behind a serial port (ROBOTIS e-Manual, Protocol 2.0).
///
/// Servos (Interbotix's interbotix_xsarm_control/config/vx300s.yaml): IDs 1–8 drive the six joints,
/// shoulder and elbow with a shadow servo each (IDs 3 and 5, Secondary ID = their master's ID, so
/// they execute the master's packets without replying); ID 9 is the gripper. Only the six primary
/// IDs (1, 2, 4, 6, 7, 8) are commanded and read.
///
///   Configure()  opens the port (DeviceError naming the path), pings all nine servos and checks
///                their model numbers (1120 XM540-W270, 1020 XM430-W350) and firmware (≥ 42 for
///                time-based profiles), checks every Secondary ID (the shadows' = their master,
///                the others' off), sets Drive Mode time-based (bit 2) with the reverse bit (bit 0)
///                where vx300s.yaml has it and Operating Mode position, reads the position limits
///                and writes Profile Acceleration / Velocity = config.profile in ms (as
///                Interbotix's set_trajectory_time, interbotix_xs_modules arm.py). Those two modes
///                are EEPROM, writable only with torque off: torque is turned off (all nine) only
///                if one of them has to change, so configuring an arm that is already set up and
///                holding does not drop it. Every failure is a DeviceError naming the port, the
///                servo ID and what went wrong.
///   Activate()   goal := present position for every servo (no jump), then torque on.
///   Write()      only when command.issued: one Sync Write of addresses 108..119 (Profile
///                Acceleration, Profile Velocity, Goal Position) to the six primary IDs; the
///                shadows follow through their Secondary ID; the gripper is held where it was at
///                Activate (position mode, no gripper command yet). Goals are clamped to the
///                chain's joint limits (kLimited) and to the servos' position-limit registers; the
///                profile is command.moving_time_s / accel_time_s rounded to ms, t1 ≤ t3/2.
///   Read()       one Sync Read of 126..135 (Present Current, Velocity, Position) from the primary
///                IDs, at most every state_period_s of t_s (the bus cannot answer it at 1 kHz:
///                100 Hz by default, as Interbotix's driver); in between the latest state is
///                returned with its own t_s. X_BE is FK of the measured q; valid is true.
///   Deactivate() holds; torque stays on unless torque_off_on_deactivate, because without torque
///                the arm falls (about 4 N·m of gravity on the shoulder at the zero pose:
///                GravityTorques, core/dynamics/gravity.h).
///
/// Hold = goal := the latest present position read (one Sync Write). The arm holds when no
/// command has been issued for stale_command_s after the last one (Write returns kStaleInput until
/// the next command), on a non-finite command (refused, kNonFiniteInput), while a servo is away
/// (below), and on a fatal error.
///
/// A servo away: a state read that fails on every attempt for a reply lost or garbled on the line
/// (timeout, CRC, malformed, wrong ID or length) is not fatal. The arm holds at once; until a good
/// read, Read returns the previous state with valid false (kStaleInput) and tries the bus again
/// every state_period_s, and Write sends nothing (kStaleInput). The first good read after that
/// checks Torque Enable on all nine servos (one Sync Read): a servo that restarted meanwhile (a
/// power blip, a Reboot — the ROBOTIS e-Manual, Protocol 2.0, Reboot (0x08): it comes back with
/// torque off and its RAM items at their initial values) gets its RAM setup again, in the order
/// Activate uses — goal := its present position, Profile Acceleration / Velocity, torque on — and
/// the run goes on; warnings() names it. A servo that gives no good state for servo_lost_s of wall
/// time is lost: fatal. Limitation: a shadow (IDs 3, 5) never answers a state read, so its restart
/// is seen only at the check after some other servo's away period.
///
/// Fatal: a transaction that still fails after its retries (other than the state read above),
/// a servo lost, a servo's hardware-error alert (only a reboot clears it: left to the operator);
/// Read and Write then return kFailed (latched until Activate) and DescribeFailure() names the
/// port, the servo and the cause.
///
/// Joint ↔ tick: q = (tick − 2048)·2π/4096 for every joint, q̇ = value·0.229 rpm. No sign is
/// applied in software: the reverse bit makes the shoulder, elbow and wrist_angle servos invert
/// position, velocity and current themselves, so their ticks grow with the URDF joint angle.
///
/// effort = Present Current × torque constant, twice that on shoulder and elbow (the shadow,
/// whose current is not read, is taken to share the load equally). The torque constants default
/// to stall torque / stall current at 12 V (ROBOTIS e-Manual, XM540-W270 and XM430-W350,
/// Specifications: 10.6 N·m at 4.4 A, 4.1 N·m at 2.3 A): a linear approximation.
///
/// No force sensor: f_contact_B is zero and in_contact false.
///
/// Read and Write are noexcept and allocation-free; they block on the bus for at most
/// (max_retries + 1) × timeout_s per transaction.

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "app/hardware/dynamixel_bus.h"
#include "app/hardware/serial_port.h"
#include "core/command/time_profile.h"
#include "core/kinematics/serial_chain.h"
#include "core/robot_backend.h"

namespace teleop::app {

/// One servo of the arm (Interbotix vx300s.yaml; the models as in Trossen's interbotix_xsarms_docs,
/// docs/_data/servos_vx300s.csv).
struct DynamixelServoSpec {
  std::uint8_t id;
  const char* name;
  std::uint16_t model_number;
  bool reverse;               ///< Drive Mode bit 0
  std::uint8_t secondary_id;  ///< the master's ID for a shadow, 255 (off) otherwise
  int joint;                  ///< the arm joint it drives (shadows too), −1 for the gripper
};

/// What the backend met on the bus during a run (since Activate).
struct DynamixelRobotCounters {
  long state_reads{0};         ///< Sync Reads of the state
  long missed_reads{0};        ///< state reads that failed on every attempt (the state was held)
  long away{0};                ///< periods of consecutive missed reads
  long restarts{0};            ///< servos found restarted (torque off) and set up again
  double longest_away_s{0.0};  ///< the longest away period [s, wall clock]
};

/// One away period that ended with a restarted servo set up again (for warnings()).
struct DynamixelRecovery {
  double t_s{0.0};             ///< the run's time at the first missed read
  double away_s{0.0};          ///< wall time without a good state
  std::uint16_t restarted{0};  ///< bit k: kVx300sServos[k] was found with torque off
};

/// The nine servos of the ViperX 300s, by ID.
inline constexpr std::array<DynamixelServoSpec, 9> kVx300sServos = {{
    {1, "waist", 1120, false, 255, 0},
    {2, "shoulder", 1120, true, 255, 1},
    {3, "shoulder_shadow", 1120, false, 2, 1},
    {4, "elbow", 1120, true, 255, 2},
    {5, "elbow_shadow", 1120, false, 4, 2},
    {6, "forearm_roll", 1120, false, 255, 3},
    {7, "wrist_angle", 1120, true, 255, 4},
    {8, "wrist_rotate", 1020, false, 255, 5},
    {9, "gripper", 1020, false, 255, -1},
}};

struct DynamixelRobotConfig {
  std::string port{"/dev/ttyDXL"};  ///< the U2D2's udev name (vx300s.yaml `port`)
  int baud{1000000};                ///< bus speed [bit/s]; SerialPort::IsSupportedBaud
  double timeout_s{0.01};           ///< per attempt, in (0, 1]
  int max_retries{2};               ///< further attempts per transaction, 0–10
  double state_period_s{0.01};      ///< Read() refreshes at most this often [s], in [0, 1]
  double stale_command_s{0.5};      ///< hold after this long without a command [s], in (0, 3600]
  /// A servo without a good state read for this long is lost [s of wall time], in (0, 60].
  double servo_lost_s{2.0};
  bool torque_off_on_deactivate{false};
  double xm540_torque_constant_n_m_per_a{10.6 / 4.4};  ///< XM540-W270 at 12 V
  double xm430_torque_constant_n_m_per_a{4.1 / 2.3};   ///< XM430-W350 at 12 V
  /// Profile registers written at Configure and Activate (each command then brings its own).
  TimeProfileParams profile;
  /// Empty if valid, else what is wrong.
  std::string Validate() const;
};

class DynamixelRobot final : public RobotBackend {
 public:
  /// `chain` gives FK and the joint limits. Throws std::invalid_argument if config.Validate()
  /// fails. Opens nothing until Configure().
  DynamixelRobot(const SerialChain& chain, const DynamixelRobotConfig& config);
  /// Deactivates (holds) if still active.
  ~DynamixelRobot() override;

  void Configure() override;
  void Activate() override;
  void Deactivate() noexcept override;

  Status Read(double t_s, RobotState* state) noexcept override;
  Status Write(double t_s, const JointCommand& command) noexcept override;
  std::string DescribeFailure() const override;

  /// True while the arm holds because commands went stale.
  bool holding() const { return holding_; }
  /// True after a fatal error, until the next Activate().
  bool faulted() const { return faulted_; }
  /// The bus, after Configure() (for its retry count).
  const DynamixelBus* bus() const { return bus_.get(); }
  const DynamixelRobotCounters& counters() const { return counters_; }
  /// True while a servo is away (see the file comment).
  bool away() const { return away_; }
  /// The restarts recovered since Activate, in words ("robot: servo ID 4 (elbow) restarted ...").
  /// Not real-time (allocates).
  std::vector<std::string> warnings() const;

 private:
  static constexpr int kPrimaries = kNumArmJoints;
  void Hold() noexcept;
  // latches a fatal error (detail: a string literal), holds, returns kFailed
  Status Fail(const char* detail, bool from_bus) noexcept;
  Status WriteProfileAndGoals(std::uint32_t accel_ms, std::uint32_t moving_ms,
                              const std::array<std::int32_t, kPrimaries>& ticks) noexcept;
  // a state read (or the check after it) failed on every attempt: away, lost or fatal
  Status Missed(double t_s, const Status& status, RobotState* state) noexcept;
  // after an away period: true once every servo has torque on again (restarted ones set up)
  bool Recover(Status* fatal) noexcept;
  [[noreturn]] void ThrowServo(const DynamixelServoSpec& servo, const std::string& what) const;

  SerialChain chain_;
  DynamixelRobotConfig config_;
  std::unique_ptr<SerialPort> port_;
  std::unique_ptr<DynamixelBus> bus_;
  std::array<std::uint8_t, kPrimaries> primary_ids_{};
  std::array<double, kPrimaries> torque_constant_n_m_per_unit_{};  ///< per current unit, ×servos
  std::array<std::int32_t, kPrimaries> min_tick_{}, max_tick_{};
  std::array<std::int32_t, kPrimaries> present_ticks_{};
  std::array<std::uint8_t, kPrimaries * 12> write_buffer_{};
  std::array<std::uint8_t, kPrimaries * 10> read_buffer_{};
  std::uint32_t accel_ms_{0}, moving_ms_{0};  ///< the profile last written
  RobotState state_;
  double last_read_t_s_{0.0};
  double last_command_t_s_{0.0};
  bool configured_{false};
  bool active_{false};
  bool have_state_{false};
  bool have_command_{false};
  bool holding_{false};
  bool faulted_{false};
  const char* fault_detail_{""};
  DxlFault fault_;    ///< the bus fault behind a fatal error (failure kNone if not from the bus)
  bool lost_{false};  ///< the fatal error is a servo lost (servo_lost_s)
  bool away_{false};
  double away_t_s_{0.0};
  std::chrono::steady_clock::time_point away_since_{};
  DynamixelRobotCounters counters_;
  static constexpr int kMaxRecoveries = 16;
  std::array<DynamixelRecovery, kMaxRecoveries> recoveries_{};
  int n_recoveries_{0};  ///< may exceed kMaxRecoveries (the first ones are kept)
};

}  // namespace teleop::app
