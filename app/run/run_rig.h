#pragma once
/// The one place that turns a scenario's backend choices into objects: the simulated or real arm,
/// the stylus (simulated, recorded, Touch, UDP) and the link faults in front of it. Nothing else
/// in the program asks "sim or hardware?".

#include <functional>
#include <memory>

#include "app/hardware/device_error.h"
#include "app/run/run_metrics.h"
#include "app/scenario/scenario.h"
#include "app/sim/mujoco_world.h"
#include "core/haptics/haptic_device.h"
#include "core/input/synthetic_trace.h"
#include "core/kinematics/serial_chain.h"
#include "core/robot_backend.h"

namespace teleop::app {

struct RunRig {
  std::unique_ptr<MujocoWorld> world;  ///< simulation only
  std::unique_ptr<RobotBackend> robot;
  /// Advances the world until t_s; with a live device it then waits for the wall clock too.
  std::function<void(double t_s)> advance_to;
  /// Figures a live device adds to the summary once the run is over (the UDP stylus's counters,
  /// the pacer's overruns); empty when there are none.
  std::function<Figures()> device_figures;
  std::unique_ptr<HapticDevice> device;  ///< receives the force
  std::unique_ptr<StylusSource> link;    ///< reads through the link faults (or the device)
  StylusSource* stylus{nullptr};         ///< what the pipeline reads: link or device
  /// The operator's intended motion, when synthetic and without the hand model (for the filter
  /// figures); else null.
  std::unique_ptr<SyntheticTrace> intention;
  /// The servo model, from the MJCF actuators: stiffness K [N·m/rad] and damping D.
  JointVector servo_stiffness_n_m_per_rad;
  JointVector servo_damping_n_m_s_per_rad;
};

/// Builds, configures and activates everything. Throws ScenarioError, MujocoLoadError,
/// TraceError or DeviceError.
RunRig MakeRunRig(const Scenario& scenario, const SerialChain& chain);

}  // namespace teleop::app
