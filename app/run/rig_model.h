#pragma once
/// RigModel: everything about a run that does not change while it runs, built once from a
/// Scenario and shared (const) by every Session made from it, as Drake's System is shared by its
/// Contexts: the kinematic chain, the robot's table (joint names, limits, servo model, the
/// Dynamixel servos), the compiled const mjModel with the arm settled at q_initial, the recorded
/// trace's samples, the pipeline configuration and the log columns.
///
/// Build() does every file read and every costly step (URDF, MJCF, trace, settling the arm under
/// gravity for robot.settle_s); a Session made from the model then reads no file and parses
/// nothing (app/run/session.h). Sessions over one model give byte-identical runs.

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "app/hardware/dynamixel_robot.h"
#include "app/scenario/scenario.h"
#include "app/sim/mujoco_handles.h"
#include "core/io_types.h"
#include "core/kinematics/serial_chain.h"
#include "core/pipeline.h"

namespace teleop::app {

/// The robot's numbers in one place: joints (chain order), their limits, the servo model and the
/// servos on the bus. The run path reads them from here only.
struct RobotTable {
  std::vector<std::string> joint_names;  ///< the chain's six arm joints
  JointVector lower_rad{JointVector::Zero()}, upper_rad{JointVector::Zero()};
  JointVector effort_n_m{JointVector::Zero()};  ///< the URDF effort limits
  /// The servo model: stiffness K [N·m/rad] and damping D [N·m·s/rad] per joint, from the MJCF's
  /// actuators and joints (on hardware too: the pipeline's compensation uses them), or
  /// kVx300sServoStiffness/Damping when a hardware scenario names no MJCF.
  JointVector servo_stiffness_n_m_per_rad{JointVector::Zero()};
  JointVector servo_damping_n_m_s_per_rad{JointVector::Zero()};
  /// The Dynamixel servos: IDs, model numbers, reverse flags, shadows
  /// (app/hardware/dynamixel_robot.h).
  std::vector<DynamixelServoSpec> servos;
};

/// The servo model of the real arm when no MJCF is given: the numbers models/vx300s/vx300s.xml
/// derives from the ROBOTIS data (stiffness = stall torque × 4.6038 per rad for position P gain
/// 800; damping = stall torque / no-load speed; shoulder and elbow have two XM540-W270 each).
inline const JointVector kVx300sServoStiffness_n_m_per_rad =
    (JointVector() << 48.80, 97.60, 97.60, 48.80, 48.80, 18.88).finished();
inline const JointVector kVx300sServoDamping_n_m_s_per_rad =
    (JointVector() << 3.374, 6.748, 6.748, 3.374, 3.374, 0.851).finished();

/// The simulation state after settling (copied into each session's mjData).
struct SettledState {
  std::vector<double> qpos, qvel, act, ctrl, qacc_warmstart;
};

/// The pipeline configuration a scenario asks for, with the servo model of the rig.
PipelineConfig MakePipelineConfig(const Scenario& scenario, const JointVector& servo_stiffness,
                                  const JointVector& servo_damping);

class RigModel {
 public:
  /// Loads and checks everything the scenario names: the URDF, the MJCF (simulation; on hardware
  /// only read for the servo model), the recorded trace; validates the pipeline configuration and
  /// settles the simulated arm. Throws ModelError, MujocoLoadError, TraceError or ScenarioError.
  static std::shared_ptr<const RigModel> Build(const Scenario& scenario);

  const Scenario& scenario() const { return scenario_; }
  const SerialChain& chain() const { return chain_; }
  const RobotTable& robot_table() const { return table_; }
  /// The compiled scene the simulation steps, without its purely visual geoms
  /// (MjcfParts::kPhysics); null with robot.backend: hardware.
  const std::shared_ptr<const mjModel>& mj_model() const { return mj_model_; }
  /// The same scene with everything that is drawn (MjcfParts::kAll, the scenario's world applied),
  /// for the video and the viewer: compiled on the first call (thread-safe), as only a drawn run
  /// needs it. Its qpos is mj_model()'s. Null with robot.backend: hardware. Throws
  /// MujocoLoadError.
  std::shared_ptr<const mjModel> visual_model() const;
  const SettledState& settled() const { return settled_; }
  /// master.source: recorded: the trace's samples; else null.
  const std::shared_ptr<const std::vector<StylusSample>>& recorded_samples() const {
    return recorded_;
  }
  const PipelineConfig& pipeline_config() const { return pipeline_config_; }
  /// log.csv's columns (TickLog with the solver's columns).
  const std::vector<std::string>& log_columns() const { return log_columns_; }
  /// What the scenario's input cannot deliver, known before the run (a trace shorter than
  /// duration_s, synthetic phases cut off by duration_s); written to the summary's warnings.
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  RigModel(const Scenario& scenario, SerialChain chain)
      : scenario_(scenario), chain_(std::move(chain)) {}

  Scenario scenario_;
  SerialChain chain_;
  RobotTable table_;
  std::shared_ptr<const mjModel> mj_model_;
  mutable std::once_flag visual_once_;
  mutable std::shared_ptr<const mjModel> visual_model_;  // set once, under visual_once_
  SettledState settled_;
  std::shared_ptr<const std::vector<StylusSample>> recorded_;
  PipelineConfig pipeline_config_;
  std::vector<std::string> log_columns_;
  std::vector<std::string> warnings_;
};

}  // namespace teleop::app
