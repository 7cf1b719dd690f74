#pragma once
/// TouchDevice: the Geomagic Touch (formerly Phantom Omni) through the OpenHaptics HD API, the
/// master of a live run (OpenHaptics 3.4, HD API: HD/hd.h).
///
/// Construction opens the device and starts its servo loop, in the order the ROS Touch driver uses
/// (omni_state.cpp of bharatm11/Geomagic_Touch_ROS_Drivers):
/// hdInitDevice, the nominal limits into spec() (HD_NOMINAL_MAX_FORCE, ..._CONTINUOUS_FORCE,
/// ..._STIFFNESS, HD_USABLE_WORKSPACE_DIMENSIONS, HD_UPDATE_RATE), hdEnable(HD_FORCE_OUTPUT),
/// hdStartScheduler, calibration (hdCheckCalibration / hdUpdateCalibration in the servo thread),
/// and hdScheduleAsynchronous of the servo callback at HD_MAX_SCHEDULER_PRIORITY. Any failure
/// throws DeviceError naming the device, the step and the HD error code and text; whatever was
/// opened is closed again.
///
/// Every servo tick (1 kHz, OpenHaptics' servo thread) reads HD_CURRENT_POSITION,
/// HD_CURRENT_TRANSFORM, HD_CURRENT_JOINT_ANGLES and HD_CURRENT_BUTTONS and publishes them as the
/// newest sample; then it renders the newest force from WriteForce through HD_CURRENT_FORCE:
/// clamped to spec().max_force_n, zero if non-finite, zero if older than stale_after_s (the
/// pipeline stopped writing), zero before the first write and while shutting down. A tick whose
/// frame reports an HD error publishes no sample (a device that keeps failing goes stale).
///
/// Frames and units: frame D is the OpenHaptics device frame, +X to the user's right, +Y up,
/// +Z toward the user (OpenHaptics' device frame; omni_state.cpp's axis swaps agree), the frame of
/// FrameMapping's "touch_to_robot" preset. Positions are metres (HD millimetres are converted
/// here), R_DS is the stylus orientation (the rotation of HD_CURRENT_TRANSFORM, read column-major),
/// joint angles are HD's in rad, forces N. Button 1 is the clutch, button 2 is passed through.
///
/// Time: samples and forces are stamped with a monotonic clock (steady_clock by default; tests
/// inject their own). hdGetSchedulerTimeStamp cannot serve: it is the time since the start of the
/// current servo tick, not a clock. A sample's t_s is its stamp on the pipeline's time axis, which
/// is anchored at the first Read (t_s of that call = the clock then).
///
/// Threads: Read and WriteForce belong to one pipeline thread and are RT-safe (noexcept, no
/// allocation, no lock, no blocking); the servo callback shares nothing else with them. The
/// destructor zeroes the force, waits (at most 0.1 s) for a tick to render it, then
/// hdStopScheduler, hdUnschedule, hdDisableDevice. One TouchDevice per physical device.

#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "app/hardware/latest_value.h"
#include "core/haptics/haptic_device.h"

namespace teleop::app {

struct TouchDeviceConfig {
  /// The device name given in Touch_Setup (e.g. "Default Device"); empty = HD_DEFAULT_DEVICE.
  std::string device_name;
  /// A sample older than this is not returned as valid, and a force older than this is not
  /// rendered [s]: 50 servo ticks.
  double stale_after_s{0.05};
  /// How long construction waits for calibration that needs the operator (stylus into the
  /// inkwell) before it gives up [s].
  double calibration_wait_s{10.0};

  /// Empty if valid, otherwise the field that is wrong and the expected range.
  std::string Validate() const;
};

class TouchDevice final : public HapticDevice {
 public:
  /// Seconds on a monotonic clock; called from the pipeline and the servo thread.
  using Clock = std::function<double()>;
  /// std::chrono::steady_clock in seconds.
  static double SteadyClockSeconds();

  /// Opens the device and starts the servo loop (see above). Throws std::invalid_argument if
  /// config.Validate() fails or clock is empty, DeviceError if the device does not come up.
  explicit TouchDevice(const TouchDeviceConfig& config, Clock clock = SteadyClockSeconds);
  ~TouchDevice() override;

  /// The newest servo sample (p_DS [m], R_DS, theta_rad, clutch, button2), stamped on the
  /// pipeline's time axis. Returns false with out->valid = false if there is none yet or it is
  /// older than stale_after_s (the servo loop stopped); out then keeps the last sample's values.
  /// RT-safe.
  bool Read(double t_s, StylusSample* out) noexcept override;
  /// Hands f_D [N] (device frame) to the servo loop, which renders it clamped to
  /// spec().max_force_n, or zero if it is non-finite. RT-safe.
  void WriteForce(double t_s, const Eigen::Vector3d& f_D) noexcept override;
  /// The device's own limits, as it reported them at construction.
  HapticDeviceSpec spec() const override { return spec_; }

  /// Servo ticks run so far, and those whose frame reported an HD error. Any thread.
  long servo_ticks() const noexcept { return servo_ticks_.load(std::memory_order_relaxed); }
  long servo_errors() const noexcept { return servo_errors_.load(std::memory_order_relaxed); }
  /// The HD error code of the last failed tick (0 if none). Any thread.
  unsigned last_servo_error() const noexcept {
    return last_servo_error_.load(std::memory_order_relaxed);
  }

 private:
  friend struct TouchServoLoop;  // the servo callbacks, in touch_device.cc

  /// What one servo tick saw, already in SI units (LatestValue needs a trivially copyable T).
  struct ServoSample {
    double stamp_s;        ///< the clock when it was read
    double p_DS_m[3];      ///< HD_CURRENT_POSITION / 1000
    double R_DS[9];        ///< the rotation of HD_CURRENT_TRANSFORM, column-major
    double theta_rad[3];   ///< HD_CURRENT_JOINT_ANGLES
    bool clutch, button2;  ///< HD_DEVICE_BUTTON_1, HD_DEVICE_BUTTON_2
  };
  /// The pipeline's newest force, as written.
  struct ForceCommand {
    double stamp_s;   ///< the clock when it was written
    double f_D_n[3];  ///< not yet checked or clamped
  };
  struct Hd;  // the HD handles, in touch_device.cc

  void Open();
  void Close() noexcept;
  void ServoTick() noexcept;

  TouchDeviceConfig config_;
  Clock clock_;
  std::string label_;  ///< how errors name the device
  HapticDeviceSpec spec_;
  std::unique_ptr<Hd> hd_;

  LatestValue<ServoSample> samples_;  ///< servo thread → pipeline
  LatestValue<ForceCommand> forces_;  ///< pipeline → servo thread
  std::atomic<bool> zero_force_{false};
  std::atomic<long> servo_ticks_{0};
  std::atomic<long> servo_errors_{0};
  std::atomic<unsigned> last_servo_error_{0};

  // pipeline thread only
  bool anchored_{false};
  double t_offset_s_{0.0};  ///< pipeline time − clock
};

}  // namespace teleop::app
