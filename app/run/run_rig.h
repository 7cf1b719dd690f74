#pragma once
/// The one place that turns a scenario's backend choices into objects: the simulated or real arm,
/// the stylus (simulated, recorded, Touch, UDP) and the link faults in front of it. Nothing else
/// in the program asks "sim or hardware?".

#include <functional>
#include <memory>

#include "app/hardware/device_error.h"
#include "app/run/run_metrics.h"
#include "app/run/wall_clock_pacer.h"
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
  /// Paces the loop on the wall clock when a live device is in it (real arm, Touch, UDP); null
  /// for a simulated run, which runs as fast as it can.
  std::shared_ptr<WallClockPacer> pacer;
  std::unique_ptr<HapticDevice> device;  ///< receives the force
  std::unique_ptr<StylusSource> link;    ///< reads through the link faults (or the device)
  StylusSource* stylus{nullptr};         ///< what the pipeline reads: link or device
  /// The operator's intended motion, when synthetic and without the hand model (for the filter
  /// figures); else null.
  std::unique_ptr<SyntheticTrace> intention;
  /// The servo model, from the MJCF actuators: stiffness K [N·m/rad] and damping D (on hardware
  /// too: the pipeline's gravity and lag compensation use them).
  JointVector servo_stiffness_n_m_per_rad;
  JointVector servo_damping_n_m_s_per_rad;
};

/// The servo model of the real arm when no MJCF is given: the numbers models/vx300s/vx300s.xml
/// derives from the ROBOTIS data (stiffness = stall torque × 4.6038 per rad for position P gain
/// 800; damping = stall torque / no-load speed; shoulder and elbow have two XM540-W270 each).
inline const JointVector kVx300sServoStiffness_n_m_per_rad =
    (JointVector() << 48.80, 97.60, 97.60, 48.80, 48.80, 18.88).finished();
inline const JointVector kVx300sServoDamping_n_m_s_per_rad =
    (JointVector() << 3.374, 6.748, 6.748, 3.374, 3.374, 0.851).finished();

/// Builds, configures and activates everything. robot.backend "hardware": a DynamixelRobot on
/// robot.port, the servo model read from robot.model, advance_to waiting for the wall clock. Throws
/// ScenarioError, MujocoLoadError, TraceError or DeviceError.
RunRig MakeRunRig(const Scenario& scenario, const SerialChain& chain);

}  // namespace teleop::app
