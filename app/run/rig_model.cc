#include "app/run/rig_model.h"

#include <cstdio>
#include <stdexcept>

#include "app/model/urdf_chain_loader.h"
#include "app/run/tick_log.h"
#include "app/scenario/scenario_loader.h"
#include "app/sim/mujoco_robot.h"
#include "app/sim/mujoco_world.h"
#include "app/sim/scene_model.h"
#include "app/sources/recorded_trace.h"
#include "core/input/synthetic_trace.h"

namespace teleop::app {
namespace {

// K and D of each arm joint's servo, as the MJCF models it
void ReadServoModel(const mjModel& m, const SerialChain& chain, RobotTable* table) {
  for (int i = 0; i < kNumArmJoints; ++i) {
    const int joint = RequireId(m, mjOBJ_JOINT, chain.joint(i).name, "joint");
    int actuator = -1;
    for (int a = 0; a < m.nu; ++a) {
      if (m.actuator_trntype[a] == mjTRN_JOINT && m.actuator_trnid[2 * a] == joint) actuator = a;
    }
    if (actuator < 0) throw MujocoLoadError("no actuator on joint " + chain.joint(i).name);
    table->servo_stiffness_n_m_per_rad[i] = m.actuator_gainprm[mjNGAIN * actuator];
    table->servo_damping_n_m_s_per_rad[i] = m.dof_damping[m.jnt_dofadr[joint]];
  }
}

std::vector<double> Copy(const mjtNum* values, int n) { return {values, values + n}; }

// the arm placed at q_initial and held there under gravity for settle_s (MujocoRobot::Configure),
// once: every session starts from this copy
SettledState Settle(const std::shared_ptr<const mjModel>& model, const SerialChain& chain,
                    const Scenario& scenario) {
  MujocoWorld world(model);
  MujocoRobotConfig config;
  config.q_initial = scenario.robot.q_initial;
  config.settle_s = scenario.robot.settle_s;
  config.profile = scenario.command.profile;
  MujocoRobot robot(&world, chain, config);
  robot.Configure();
  const mjModel& m = *model;
  const mjData& d = world.data();
  return {Copy(d.qpos, m.nq), Copy(d.qvel, m.nv), Copy(d.act, m.na), Copy(d.ctrl, m.nu),
          Copy(d.qacc_warmstart, m.nv)};
}

std::string Seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g s", s);
  return text;
}

}  // namespace

PipelineConfig MakePipelineConfig(const Scenario& s, const JointVector& servo_stiffness,
                                  const JointVector& servo_damping) {
  PipelineConfig c;
  c.filter_enabled = s.filter.enabled;
  c.filter = s.filter.params;
  c.mapping = s.mapping.params;
  c.anchor_at_start = s.mapping.anchor_at_start;
  c.ik.k_t_per_s = s.ik.k_t_per_s;
  c.ik.k_r_per_s = s.ik.k_r_per_s;
  c.ik.damping = s.ik.damping;
  c.ik.sigma_threshold = s.ik.sigma_threshold;
  c.ik.max_linear_m_per_s = s.ik.max_linear_m_per_s;
  c.ik.max_angular_rad_per_s = s.ik.max_angular_rad_per_s;
  c.ik_solver = s.ik.solver;
  c.seiko = s.ik.seiko;
  c.seiko.dt_s = 1.0 / s.rates.haptic_hz;
  c.seiko_contact = s.ik.seiko_contact;
  c.ik_feedback = s.ik.feedback;
  c.position_only = s.ik.position_only;
  c.gravity_compensation = s.ik.gravity_compensation;
  c.velocity_compensation = s.ik.velocity_compensation;
  c.command.command_hz = s.rates.command_hz;
  c.command.profile = s.command.profile;
  c.command.stale_after_s = s.command.stale_after_s;
  c.coupling = s.haptics.coupling;
  c.reference = s.haptics.reference;
  c.passivity_enabled = s.haptics.passivity_enabled;
  c.passivity = s.haptics.passivity;
  c.servo_stiffness_n_m_per_rad = servo_stiffness;
  c.servo_damping_n_m_s_per_rad = servo_damping;
  c.stale_after_s = s.master.stale_after_s;
  return c;
}

std::shared_ptr<const RigModel> RigModel::Build(const Scenario& scenario) {
  std::shared_ptr<RigModel> rig(new RigModel(scenario, LoadUrdfChain(scenario.robot.urdf)));
  const SerialChain& chain = rig->chain_;
  RobotTable& table = rig->table_;
  for (const RevoluteJoint& j : chain.joints()) table.joint_names.push_back(j.name);
  table.lower_rad = chain.lower_limits();
  table.upper_rad = chain.upper_limits();
  table.effort_n_m = chain.effort_limits();
  table.servos.assign(kVx300sServos.begin(), kVx300sServos.end());

  // the scene: simulated, or on hardware only read for the servo model
  const bool hardware = scenario.robot.backend == RobotBackendKind::kHardware;
  if (!scenario.robot.model.empty()) {
    // simulated: the scene with the scenario's world: edits and physics step; on hardware the
    // MJCF is only read for the servo model
    MjModelPtr scene =
        hardware ? LoadMjcf(scenario.robot.model)
                 : LoadSceneModel(scenario.robot.model, scenario.world, MjcfParts::kPhysics);
    scene->opt.timestep = scenario.rates.physics_dt_s;
    std::shared_ptr<const mjModel> model = std::move(scene);
    ReadServoModel(*model, chain, &table);
    if (!hardware) {
      rig->settled_ = Settle(model, chain, scenario);
      rig->mj_model_ = std::move(model);
    }
  } else if (hardware) {
    table.servo_stiffness_n_m_per_rad = kVx300sServoStiffness_n_m_per_rad;
    table.servo_damping_n_m_s_per_rad = kVx300sServoDamping_n_m_s_per_rad;
  } else {
    throw ScenarioError("robot.model: a simulated run needs an MJCF scene");
  }

  // the pipeline: checked here, so a session's construction cannot throw on it
  rig->pipeline_config_ = MakePipelineConfig(scenario, table.servo_stiffness_n_m_per_rad,
                                             table.servo_damping_n_m_s_per_rad);
  try {
    const TeleopPipeline pipeline(rig->pipeline_config_, chain);
    rig->log_columns_ = TickLog(chain, &pipeline.ik()).columns();
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(scenario.source_path + ": " + e.what());
  }

  // the input, and what it cannot deliver within duration_s
  const MasterConfig& master = scenario.master;
  if (master.source == MasterSource::kRecorded) {
    const RecordedTrace trace(master.recorded_file);
    rig->recorded_ = trace.shared_samples();
    if (trace.end_s() < scenario.duration_s - 1.0 / scenario.rates.haptic_hz) {
      rig->warnings_.push_back("master.recorded.file: the trace ends at " + Seconds(trace.end_s()) +
                               ", before duration_s " + Seconds(scenario.duration_s) +
                               ": the rest of the run has no input");
    }
  } else if (master.source == MasterSource::kSynthetic &&
             master.synthetic.kind == TraceKind::kApproachAndPress) {
    const double motion_s = SyntheticTrace(master.synthetic).duration_s();
    if (motion_s > scenario.duration_s) {
      rig->warnings_.push_back("master.synthetic: its phases take " + Seconds(motion_s) +
                               ", duration_s " + Seconds(scenario.duration_s) + " cuts them off");
    }
  }
  return rig;
}

std::shared_ptr<const mjModel> RigModel::visual_model() const {
  if (!mj_model_) return nullptr;
  // call_once: a failed compile throws and leaves the flag unset, so a later call tries again
  std::call_once(visual_once_, [this] {
    MjModelPtr scene = LoadSceneModel(scenario_.robot.model, scenario_.world, MjcfParts::kAll);
    scene->opt.timestep = mj_model_->opt.timestep;
    visual_model_ = std::move(scene);
  });
  return visual_model_;
}

}  // namespace teleop::app
