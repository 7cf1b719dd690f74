#pragma once
/// Session: one run's mutable state over a shared RigModel (app/run/rig_model.h), as a Drake
/// Context is over its System: the pipeline, its own mjData (a MujocoWorld over the model's const
/// mjModel, started from the model's settled state), the arm backend, the stylus device, the
/// link faults in front of it and the wall-clock pacer of a live run.
///
/// The constructor is the one place that turns the scenario's backend choices into objects (the
/// simulated or real arm; a simulated, recorded, Touch or UDP stylus); nothing else in the
/// program asks "sim or hardware?". A simulated session reads no file and parses nothing: it is
/// created in well under a millisecond (tests/bench/session_bench.cc), and sessions of one model
/// run byte-identically.

#include <memory>
#include <string>
#include <vector>

#include "app/hardware/device_error.h"
#include "app/run/rig_model.h"
#include "app/run/run_metrics.h"
#include "app/run/wall_clock_pacer.h"
#include "app/sim/mujoco_world.h"
#include "core/haptics/haptic_device.h"
#include "core/input/synthetic_trace.h"
#include "core/pipeline.h"
#include "core/robot_backend.h"

namespace teleop::app {

class DynamixelRobot;
class MujocoRobot;
class MouseStylus;
class UdpStylus;

/// How a session keeps time. A live device (the real arm, the Touch, a UDP stylus) always runs on
/// the wall clock at speed 1, and the viewer's mouse stylus on the wall clock at `speed`; a
/// simulated run only when asked (a viewed run, --speed).
struct SessionPacing {
  bool wall_clock{false};
  double speed{1.0};  ///< simulated s per wall s, > 0; +inf: as fast as it can (still pausable)
};

class Session {
 public:
  /// Builds, configures and activates the backends. With robot.backend: hardware this opens and
  /// configures the Dynamixel bus (DeviceError if it cannot). Throws DeviceError, ScenarioError
  /// (a speed other than 1 with a live device).
  explicit Session(std::shared_ptr<const RigModel> model, const SessionPacing& pacing = {});
  /// Holds the arm (RobotBackend::Deactivate) if the run did not.
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  const RigModel& model() const { return *model_; }
  TeleopPipeline& pipeline() { return pipeline_; }
  RobotBackend& robot() { return *robot_; }
  /// What the pipeline reads: the device, or the faulty link in front of it.
  StylusSource& stylus() { return *stylus_; }
  HapticDevice& device() { return *device_; }
  /// The simulated world; null on hardware.
  MujocoWorld* world() { return world_.get(); }
  /// The operator's intended motion, when synthetic and without the hand model (for the filter
  /// figures); else null.
  const SyntheticTrace* intention() const { return intention_.get(); }
  /// Whether the loop runs on the wall clock (a live device is in it, or it was asked to).
  bool paced() const { return pacer_ != nullptr; }
  /// The pacer of a paced run (its pause, step and release are thread-safe); else null.
  WallClockPacer* pacer() { return pacer_.get(); }
  /// The stylus of master.source: mouse, for the viewer to move; else null.
  MouseStylus* mouse() { return mouse_; }

  /// Advances the world to t_s; with a live device it then waits for the wall clock too.
  void AdvanceTo(double t_s);
  /// Ends the run at t_s: the stylus force goes to zero and the arm holds where it is (on
  /// hardware the goal becomes the present position, torque stays on unless configured off).
  void Stop(double t_s) noexcept;

  /// The figures the live devices add (DeviceFigureNames(): the UDP stylus's counters, the pacer's
  /// overruns); only those that apply.
  Figures DeviceFigures() const;
  static const std::vector<std::string>& DeviceFigureNames();
  /// What the live devices met and recovered from (a servo restarted mid-run), in words.
  std::vector<std::string> DeviceWarnings() const;

 private:
  std::shared_ptr<const RigModel> model_;
  std::unique_ptr<MujocoWorld> world_;
  std::unique_ptr<RobotBackend> robot_;
  MujocoRobot* sim_{nullptr};
  std::unique_ptr<WallClockPacer> pacer_;
  std::unique_ptr<HapticDevice> device_;
  const UdpStylus* udp_{nullptr};
  const DynamixelRobot* dxl_{nullptr};
  MouseStylus* mouse_{nullptr};
  std::unique_ptr<StylusSource> link_;
  StylusSource* stylus_{nullptr};
  std::unique_ptr<SyntheticTrace> intention_;
  TeleopPipeline pipeline_;
  bool stopped_{false};
};

}  // namespace teleop::app
