#pragma once
/// The test side of the OpenHaptics HD API emulator (HD/hd.h next to this file): a test scripts
/// the device, the backend under test talks to it through the HD calls, and the test reads back
/// what the backend did.
///
/// What it emulates: one device; hdInitDevice (which fails on request, or for an unknown name),
/// the nominal limits, calibration that is OK, needs an update (fixed by hdUpdateCalibration with
/// a style the device offers) or needs manual input (until the test says otherwise), and a
/// scheduler whose own thread runs the scheduled callbacks every 1 ms (1 kHz), highest priority
/// first, with hdScheduleSynchronous waiting for its callback to have run there. Inside a frame
/// the callbacks see the scripted pose as it was at hdBeginFrame; the force set in a frame is
/// rendered at hdEndFrame (zero while HD_FORCE_OUTPUT is off) and recorded.
///
/// It checks the call contract: current-state parameters and HD_CURRENT_FORCE only inside a
/// frame, frames only on the scheduler thread and for the open device, known parameters only.
/// A violation is an HD error (kContractViolation) on the calling thread's error stack, which is
/// thread-local as the backend expects. The emulator is process-global, like the C API it
/// stands in for; Reset() starts a test afresh.

#include <array>
#include <string>
#include <vector>

#include "HD/hd.h"

namespace teleop::testing::hd_emulator {

/// Error codes the emulator reports (its own values).
constexpr HDerror kDeviceNotFound = 0x0100;     ///< hdInitDevice with an unknown name
constexpr HDerror kContractViolation = 0x0101;  ///< a call the HD API does not allow there

/// The device as it is when hdInitDevice opens it.
struct DeviceScript {
  std::string name{"Default Device"};  ///< the name hdInitDevice accepts besides the default
  HDerror init_error{HD_SUCCESS};      ///< not HD_SUCCESS: hdInitDevice fails with this code
  int init_internal_error{0};
  std::string init_error_text{"emulated initialisation failure"};  ///< its hdGetErrorString
  double max_force_n{3.3};                                         ///< HD_NOMINAL_MAX_FORCE
  double max_continuous_force_n{0.88};  ///< HD_NOMINAL_MAX_CONTINUOUS_FORCE
  double max_stiffness_n_per_mm{1.02};  ///< HD_NOMINAL_MAX_STIFFNESS
  std::array<double, 6> workspace_mm{-80, -60, -35, 80, 60, 35};  ///< usable, min then max
  int update_rate_hz{1000};                                       ///< HD_UPDATE_RATE
  int calibration_styles{HD_CALIBRATION_INKWELL};                 ///< HD_CALIBRATION_STYLE
  HDenum calibration{HD_CALIBRATION_OK};  ///< what hdCheckCalibration reports first
};

/// The stylus as the device measures it (HD units).
struct Pose {
  std::array<double, 3> p_mm{0, 0, 0};
  std::array<double, 16> transform{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  std::array<double, 3> joint_rad{0, 0, 0};
  int buttons{0};
};

/// What the backend did.
struct Record {
  /// The calls made outside the servo ticks, in order ("hdInitDevice", "hdEnable", ...).
  std::vector<std::string> calls;
  int init_calls{0};
  std::string init_name;    ///< the name passed to hdInitDevice; "<default>" for HD_DEFAULT_DEVICE
  bool device_open{false};  ///< hdInitDevice succeeded and hdDisableDevice was not called yet
  bool device_disabled{false};
  bool force_output_enabled{false};
  bool scheduler_running{false};
  int scheduler_starts{0}, scheduler_stops{0};
  int async_scheduled{0}, async_unscheduled{0};  ///< scheduled, and unscheduled by handle
  int last_async_priority{-1};
  int sync_calls{0};
  int calibration_updates{0};
  HDenum last_calibration_style{0};
  int contract_violations{0};
  long ticks{0};                                ///< scheduler ticks run
  long frames{0};                               ///< hdEndFrame calls
  std::array<double, 3> last_force_n{0, 0, 0};  ///< rendered at the last hdEndFrame
  /// Every rendered force, in order (the first 100,000).
  std::vector<std::array<double, 3>> forces_n;
};

/// Forgets everything and scripts a new device. The scheduler must not be running.
void Reset(const DeviceScript& script = {});
/// Moves the stylus; frames that begin afterwards see it.
void SetPose(const Pose& pose);
/// What hdCheckCalibration reports from now on.
void SetCalibration(HDenum status);
/// The next `count` frames end with `code` on the error stack of the scheduler thread.
void FailFrames(int count, HDerror code);
/// Stops running the scheduled (asynchronous) callbacks, as if the servo loop stopped calling
/// them, until ResumeServo; synchronous calls still run. Returns when no tick is in progress.
/// Paused ticks do not count for WaitForTicks.
void PauseServo();
void ResumeServo();
/// Blocks until `count` more scheduler ticks have run; false if that took over 2 s (the
/// scheduler is not running or paused).
bool WaitForTicks(long count);
/// A copy of what the backend did so far.
Record Snapshot();

}  // namespace teleop::testing::hd_emulator
