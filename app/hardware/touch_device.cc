#include "app/hardware/touch_device.h"

#include <HD/hd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include "app/hardware/device_error.h"
#include "core/haptics/saturate_norm.h"

namespace teleop::app {

struct TouchDevice::Hd {
  HHD device{HD_INVALID_HANDLE};
  HDSchedulerHandle servo{};
  bool scheduler_started{false};
  bool servo_scheduled{false};
};

/// The functions OpenHaptics calls in its servo thread.
struct TouchServoLoop {
  static HDCallbackCode HDCALLBACK Tick(void* user) {
    static_cast<TouchDevice*>(user)->ServoTick();
    return HD_CALLBACK_CONTINUE;
  }

  /// One calibration step, run synchronously in the servo thread inside a frame (the way
  /// OpenHaptics programs query calibration): the status, and an update if the device asks.
  struct Calibration {
    HHD device;
    HDenum style;
    HDenum status;
    bool updated;
    HDErrorInfo error;
  };
  static HDCallbackCode HDCALLBACK Calibrate(void* user) {
    auto* c = static_cast<Calibration*>(user);
    hdBeginFrame(c->device);
    c->status = hdCheckCalibration();
    c->updated = false;
    if (c->status == HD_CALIBRATION_NEEDS_UPDATE && c->style != 0) {
      hdUpdateCalibration(c->style);
      c->updated = true;
    }
    hdEndFrame(c->device);
    c->error = hdGetError();
    return HD_CALLBACK_DONE;
  }
};

namespace {

constexpr double kMillimetresPerMetre = 1000.0;
constexpr int kMaxCalibrationUpdates = 10;
constexpr int kMaxErrorsDrainedPerTick = 8;

// "HD error 0x0302 (text), internal 5"
std::string Describe(const HDErrorInfo& error) {
  char code[16];
  std::snprintf(code, sizeof(code), "0x%04X", static_cast<unsigned>(error.errorCode));
  const HDstring text = hdGetErrorString(error.errorCode);
  return std::string("HD error ") + code + " (" + (text != nullptr ? text : "no description") +
         "), internal error " + std::to_string(error.internalErrorCode);
}

// throws if the calling thread has an HD error pending
void Check(const std::string& label, const char* step) {
  const HDErrorInfo error = hdGetError();
  if (HD_DEVICE_ERROR(error)) {
    throw DeviceError(label + ": " + step + " failed: " + Describe(error));
  }
}

// the calibration style that needs the least from the operator: auto, then inkwell, then reset
HDenum PreferredCalibration(HDint styles) {
  if ((styles & HD_CALIBRATION_AUTO) != 0) return HD_CALIBRATION_AUTO;
  if ((styles & HD_CALIBRATION_INKWELL) != 0) return HD_CALIBRATION_INKWELL;
  if ((styles & HD_CALIBRATION_ENCODER_RESET) != 0) return HD_CALIBRATION_ENCODER_RESET;
  return 0;
}

}  // namespace

std::string TouchDeviceConfig::Validate() const {
  if (!(stale_after_s >= 0.002 && stale_after_s <= 1.0)) {
    return "stale_after_s must be in [0.002, 1] s (at least two servo ticks)";
  }
  if (!(calibration_wait_s >= 0.0 && calibration_wait_s <= 600.0)) {
    return "calibration_wait_s must be in [0, 600] s";
  }
  return {};
}

double TouchDevice::SteadyClockSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

TouchDevice::TouchDevice(const TouchDeviceConfig& config, Clock clock)
    : config_(config), clock_(std::move(clock)), hd_(std::make_unique<Hd>()) {
  if (const std::string error = config_.Validate(); !error.empty()) {
    throw std::invalid_argument("TouchDeviceConfig: " + error);
  }
  if (!clock_) throw std::invalid_argument("TouchDevice: the clock must be callable");
  label_ = config_.device_name.empty() ? "Geomagic Touch (HD_DEFAULT_DEVICE)"
                                       : "Geomagic Touch \"" + config_.device_name + "\"";
  try {
    Open();
  } catch (...) {
    Close();
    throw;
  }
}

TouchDevice::~TouchDevice() { Close(); }

void TouchDevice::Open() {
  // 1. the device
  hd_->device =
      hdInitDevice(config_.device_name.empty() ? HD_DEFAULT_DEVICE : config_.device_name.c_str());
  Check(label_, "hdInitDevice");
  if (hd_->device == HD_INVALID_HANDLE) {
    throw DeviceError(label_ + ": hdInitDevice returned no device and no error");
  }

  // what it can render, in SI units (HD: N, mm, and stiffness in N/mm as its lengths are mm)
  HDdouble value = 0.0;
  hdGetDoublev(HD_NOMINAL_MAX_FORCE, &value);
  Check(label_, "hdGetDoublev(HD_NOMINAL_MAX_FORCE)");
  spec_.max_force_n = value;
  hdGetDoublev(HD_NOMINAL_MAX_CONTINUOUS_FORCE, &value);
  Check(label_, "hdGetDoublev(HD_NOMINAL_MAX_CONTINUOUS_FORCE)");
  spec_.max_continuous_force_n = value;
  hdGetDoublev(HD_NOMINAL_MAX_STIFFNESS, &value);
  Check(label_, "hdGetDoublev(HD_NOMINAL_MAX_STIFFNESS)");
  spec_.max_stiffness_n_per_m = value * kMillimetresPerMetre;
  HDdouble workspace_mm[6] = {};
  hdGetDoublev(HD_USABLE_WORKSPACE_DIMENSIONS, workspace_mm);
  Check(label_, "hdGetDoublev(HD_USABLE_WORKSPACE_DIMENSIONS)");
  for (int i = 0; i < 3; ++i) {
    spec_.workspace_m[i] = (workspace_mm[i + 3] - workspace_mm[i]) / kMillimetresPerMetre;
  }
  HDint rate_hz = 0;
  hdGetIntegerv(HD_UPDATE_RATE, &rate_hz);
  Check(label_, "hdGetIntegerv(HD_UPDATE_RATE)");
  spec_.servo_rate_hz = rate_hz;
  if (const std::string error = spec_.Validate(); !error.empty()) {
    throw DeviceError(label_ + ": the device reports limits out of range: " + error);
  }

  // 2. forces on, the servo loop running
  hdEnable(HD_FORCE_OUTPUT);
  Check(label_, "hdEnable(HD_FORCE_OUTPUT)");
  hdStartScheduler();
  hd_->scheduler_started = true;
  Check(label_, "hdStartScheduler");

  // 3. calibration, in the servo thread; the operator may have to put the stylus in the inkwell
  HDint styles = 0;
  hdGetIntegerv(HD_CALIBRATION_STYLE, &styles);
  Check(label_, "hdGetIntegerv(HD_CALIBRATION_STYLE)");
  TouchServoLoop::Calibration calibration{hd_->device, PreferredCalibration(styles), 0, false, {}};
  const auto give_up = std::chrono::steady_clock::now() +
                       std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                           std::chrono::duration<double>(config_.calibration_wait_s));
  for (int updates = 0;;) {
    hdScheduleSynchronous(TouchServoLoop::Calibrate, &calibration, HD_MAX_SCHEDULER_PRIORITY);
    Check(label_, "hdScheduleSynchronous(calibration)");
    if (HD_DEVICE_ERROR(calibration.error)) {
      throw DeviceError(label_ + ": calibration failed: " + Describe(calibration.error));
    }
    if (calibration.status == HD_CALIBRATION_OK) break;
    if (calibration.status == HD_CALIBRATION_NEEDS_UPDATE) {
      if (calibration.style == 0) {
        throw DeviceError(label_ + ": calibration needs an update, but the device offers no style");
      }
      if (++updates > kMaxCalibrationUpdates) {
        throw DeviceError(label_ + ": calibration still needs an update after " +
                          std::to_string(kMaxCalibrationUpdates) + " hdUpdateCalibration calls");
      }
      continue;
    }
    if (calibration.status == HD_CALIBRATION_NEEDS_MANUAL_INPUT) {
      if (std::chrono::steady_clock::now() >= give_up) {
        char waited[32];
        std::snprintf(waited, sizeof(waited), "%g", config_.calibration_wait_s);
        throw DeviceError(label_ + ": calibration needs manual input: put the stylus in its " +
                          "inkwell (waited " + waited + " s)");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      continue;
    }
    char status[16];
    std::snprintf(status, sizeof(status), "0x%04X", static_cast<unsigned>(calibration.status));
    throw DeviceError(label_ + ": hdCheckCalibration returned an unknown status " + status);
  }

  // 4. the servo callback, every tick from now on
  hd_->servo = hdScheduleAsynchronous(TouchServoLoop::Tick, this, HD_MAX_SCHEDULER_PRIORITY);
  Check(label_, "hdScheduleAsynchronous(servo callback)");
  hd_->servo_scheduled = true;
}

void TouchDevice::Close() noexcept {
  if (hd_->servo_scheduled) {
    // zero force first, and let one whole tick render it while the device is still live
    zero_force_.store(true, std::memory_order_release);
    const long seen = servo_ticks();
    for (int waited_ms = 0; servo_ticks() < seen + 2 && waited_ms < 100; ++waited_ms) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  if (hd_->scheduler_started) hdStopScheduler();
  if (hd_->servo_scheduled) hdUnschedule(hd_->servo);
  if (hd_->device != HD_INVALID_HANDLE) hdDisableDevice(hd_->device);
  // nothing to report to in a destructor; drop what the shutdown calls left on the error stack
  for (int i = 0; i < kMaxErrorsDrainedPerTick && HD_DEVICE_ERROR(hdGetError()); ++i) {
  }
  *hd_ = Hd{};
}

void TouchDevice::ServoTick() noexcept {
  const HHD device = hd_->device;
  hdBeginFrame(device);
  ServoSample sample{};
  HDdouble p_mm[3] = {};
  HDdouble X_mm[16] = {};
  HDint buttons = 0;
  hdGetDoublev(HD_CURRENT_POSITION, p_mm);
  hdGetDoublev(HD_CURRENT_TRANSFORM, X_mm);
  hdGetDoublev(HD_CURRENT_JOINT_ANGLES, sample.theta_rad);
  hdGetIntegerv(HD_CURRENT_BUTTONS, &buttons);
  const double now_s = clock_();

  // the force: the pipeline's newest if it is recent, finite and nothing asks for zero, clamped
  HDdouble f_D_n[3] = {0.0, 0.0, 0.0};
  ForceCommand command;
  if (!zero_force_.load(std::memory_order_acquire) && forces_.Read(&command) &&
      now_s - command.stamp_s <= config_.stale_after_s) {
    Eigen::Vector3d f(command.f_D_n[0], command.f_D_n[1], command.f_D_n[2]);
    if (f.allFinite()) {
      SaturateNorm(spec_.max_force_n, &f);
      for (int i = 0; i < 3; ++i) f_D_n[i] = f[i];
    }
  }
  hdSetDoublev(HD_CURRENT_FORCE, f_D_n);
  hdEndFrame(device);

  // a frame that failed tells nothing reliable: count it, publish nothing
  HDErrorInfo error = hdGetError();
  if (HD_DEVICE_ERROR(error)) {
    last_servo_error_.store(error.errorCode, std::memory_order_relaxed);
    for (int i = 0; i < kMaxErrorsDrainedPerTick && HD_DEVICE_ERROR(error); ++i) {
      error = hdGetError();
    }
    servo_errors_.fetch_add(1, std::memory_order_relaxed);
  } else {
    // mm → m here, at the device boundary; the rotation is the transform's upper-left 3×3
    sample.stamp_s = now_s;
    for (int i = 0; i < 3; ++i) sample.p_DS_m[i] = p_mm[i] / kMillimetresPerMetre;
    for (int c = 0; c < 3; ++c) {
      for (int r = 0; r < 3; ++r) sample.R_DS[3 * c + r] = X_mm[4 * c + r];
    }
    sample.clutch = (buttons & HD_DEVICE_BUTTON_1) != 0;
    sample.button2 = (buttons & HD_DEVICE_BUTTON_2) != 0;
    samples_.Publish(sample);
  }
  servo_ticks_.fetch_add(1, std::memory_order_release);
}

bool TouchDevice::Read(double t_s, StylusSample* out) noexcept {
  const double now_s = clock_();
  // the pipeline's time axis: t_s of the first call is the clock then
  if (!anchored_) {
    t_offset_s_ = t_s - now_s;
    anchored_ = true;
  }
  ServoSample sample;
  if (!samples_.Read(&sample)) {
    out->valid = false;
    return false;
  }
  out->t_s = sample.stamp_s + t_offset_s_;
  out->p_DS = Eigen::Vector3d(sample.p_DS_m[0], sample.p_DS_m[1], sample.p_DS_m[2]);
  out->R_DS = Eigen::Map<const Eigen::Matrix3d>(sample.R_DS);  // Eigen's default is column-major
  out->theta_rad = Eigen::Vector3d(sample.theta_rad[0], sample.theta_rad[1], sample.theta_rad[2]);
  out->has_joint_angles = true;
  out->v_DS.setZero();
  out->has_velocity = false;
  out->clutch = sample.clutch;
  out->button2 = sample.button2;
  out->valid = now_s - sample.stamp_s <= config_.stale_after_s;
  return out->valid;
}

void TouchDevice::WriteForce(double /*t_s*/, const Eigen::Vector3d& f_D) noexcept {
  // as given: the servo tick refuses and clamps, right where the force leaves for the device
  forces_.Publish(ForceCommand{clock_(), {f_D.x(), f_D.y(), f_D.z()}});
}

}  // namespace teleop::app
