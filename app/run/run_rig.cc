#include "app/run/run_rig.h"

#include "app/hardware/dynamixel_robot.h"
#include "app/hardware/udp_stylus.h"
#include "app/run/wall_clock_pacer.h"
#include "app/sim/mujoco_robot.h"
#include "app/sim/scene_model.h"
#ifdef TELEOP_HAVE_OPENHAPTICS
#include "app/hardware/touch_device.h"
#endif
#include "app/sources/faulty_link.h"
#include "app/sources/recorded_trace.h"
#include "app/sources/simulated_stylus.h"

namespace teleop::app {
namespace {

// K and D of each arm joint's servo, as the MJCF models it
void ReadServoModel(const mjModel& m, const SerialChain& chain, RunRig* rig) {
  for (int i = 0; i < kNumArmJoints; ++i) {
    const int joint = RequireId(m, mjOBJ_JOINT, chain.joint(i).name, "joint");
    int actuator = -1;
    for (int a = 0; a < m.nu; ++a) {
      if (m.actuator_trntype[a] == mjTRN_JOINT && m.actuator_trnid[2 * a] == joint) actuator = a;
    }
    if (actuator < 0) throw MujocoLoadError("no actuator on joint " + chain.joint(i).name);
    rig->servo_stiffness_n_m_per_rad[i] = m.actuator_gainprm[mjNGAIN * actuator];
    rig->servo_damping_n_m_s_per_rad[i] = m.dof_damping[m.jnt_dofadr[joint]];
  }
}

// the real arm: the servo model comes from the scenario's MJCF (only read, never simulated),
// else from the numbers models/vx300s/vx300s.xml derives from the ROBOTIS data
void MakeHardwareArm(const Scenario& scenario, const SerialChain& chain, RunRig* rig) {
  if (!scenario.robot.model.empty()) {
    const MjModelPtr model = LoadMjcf(scenario.robot.model);
    ReadServoModel(*model, chain, rig);
  } else {
    rig->servo_stiffness_n_m_per_rad = kVx300sServoStiffness_n_m_per_rad;
    rig->servo_damping_n_m_s_per_rad = kVx300sServoDamping_n_m_s_per_rad;
  }
  DynamixelRobotConfig config;
  config.port = scenario.robot.port;
  config.baud = scenario.robot.baud;
  config.timeout_s = scenario.robot.timeout_s;
  config.max_retries = scenario.robot.max_retries;
  config.state_period_s = scenario.robot.state_period_s;
  config.stale_command_s = scenario.robot.stale_command_s;
  config.torque_off_on_deactivate = scenario.robot.torque_off_on_deactivate;
  config.profile = scenario.command.profile;
  rig->robot = std::make_unique<DynamixelRobot>(chain, config);
  rig->robot->Configure();
  rig->robot->Activate();
  // the loop runs on the wall clock: the arm moves in real time
  rig->pacer = std::make_shared<WallClockPacer>();
  rig->advance_to = [pacer = rig->pacer](double t_s) { pacer->WaitUntil(t_s); };
}

// a live master device: the simulation keeps pace with the wall clock so that the device's samples
// and the rendered force line up with real time (the real arm already does)
void PaceOnWallClock(RunRig* rig) {
  if (rig->pacer) return;
  rig->pacer = std::make_shared<WallClockPacer>();
  rig->advance_to = [advance = rig->advance_to, pacer = rig->pacer](double t_s) {
    advance(t_s);
    pacer->WaitUntil(t_s);
  };
}

// the intention (synthetic or recorded), moved by the operator hand under the force if enabled
void AddSimulatedStylus(const MasterConfig& master, RunRig* rig) {
  std::unique_ptr<SyntheticTrace> trace;
  std::unique_ptr<StylusSource> recording;
  if (master.source == MasterSource::kSynthetic) {
    trace = std::make_unique<SyntheticTrace>(master.synthetic);
    // the filter figures compare with the intention; the operator hand's own motion is not noise
    if (!master.operator_enabled) {
      rig->intention = std::make_unique<SyntheticTrace>(master.synthetic);
    }
  } else {
    recording = std::make_unique<RecordedTrace>(master.recorded_file);
  }
  rig->device = std::make_unique<SimulatedStylus>(
      std::move(trace), std::move(recording),
      master.operator_enabled ? &master.operator_hand : nullptr, HapticDeviceSpec{});
}

// a live peer over UDP; its counters go into the summary
void AddUdpStylus(const UdpStylusConfig& config, RunRig* rig) {
  auto udp = std::make_unique<UdpStylus>(config);
  const UdpStylus* stylus = udp.get();
  rig->device = std::move(udp);
  PaceOnWallClock(rig);
  rig->device_figures = [stylus] {
    const UdpStylusCounters& c = stylus->counters();
    return Figures{{"udp.received", static_cast<double>(c.received)},
                   {"udp.accepted", static_cast<double>(c.accepted)},
                   {"udp.malformed", static_cast<double>(c.malformed)},
                   {"udp.out_of_order", static_cast<double>(c.out_of_order)},
                   {"udp.stale", static_cast<double>(c.stale)},
                   {"udp.empty", static_cast<double>(c.empty)},
                   {"udp.receive_errors", static_cast<double>(c.receive_errors)},
                   {"udp.forces_sent", static_cast<double>(c.forces_sent)},
                   {"udp.send_errors", static_cast<double>(c.send_errors)}};
  };
}

// master.source: touch, the real stylus in the operator's hand (so master.operator, a model of
// that hand, is unused)
void AttachTouchDevice(const TouchDeviceConfig& config, RunRig* rig) {
#ifdef TELEOP_HAVE_OPENHAPTICS
  rig->device = std::make_unique<TouchDevice>(config);
  PaceOnWallClock(rig);
#else
  (void)config;
  (void)rig;
  throw DeviceError(
      "master.source: touch: this build has no OpenHaptics; install OpenHaptics and configure "
      "with -DTELEOP_WITH_OPENHAPTICS=ON");
#endif
}

}  // namespace

RunRig MakeRunRig(const Scenario& scenario, const SerialChain& chain) {
  RunRig rig;

  // the arm
  if (scenario.robot.backend == RobotBackendKind::kHardware) {
    MakeHardwareArm(scenario, chain, &rig);
  } else {
    rig.world = std::make_unique<MujocoWorld>(
        std::shared_ptr<const mjModel>(LoadSceneModel(scenario.robot.model, scenario.world)));
    MujocoRobotConfig config;
    config.q_initial = scenario.robot.q_initial;
    config.settle_s = scenario.robot.settle_s;
    config.profile = scenario.command.profile;
    auto robot = std::make_unique<MujocoRobot>(rig.world.get(), chain, config);
    MujocoRobot* sim = robot.get();
    rig.advance_to = [sim](double t_s) { sim->Advance(t_s); };
    rig.robot = std::move(robot);
    rig.robot->Configure();
    rig.robot->Activate();
    ReadServoModel(rig.world->model(), chain, &rig);
  }

  // the stylus: a live peer, or an intention optionally moved by the operator hand
  const MasterConfig& master = scenario.master;
  if (master.source == MasterSource::kTouch) {
    AttachTouchDevice(master.touch, &rig);
  } else if (master.source == MasterSource::kUdp) {
    AddUdpStylus(master.udp, &rig);
  } else {
    AddSimulatedStylus(master, &rig);
  }

  // the link from the device, with its faults
  FaultyLinkParams faults;
  faults.latency_s = scenario.faults.latency_s;
  faults.jitter_s = scenario.faults.jitter_s;
  faults.drop_rate = scenario.faults.drop_rate;
  faults.noise_m = scenario.faults.noise_m;
  faults.seed = scenario.seed;
  if (faults.transparent()) {
    rig.stylus = rig.device.get();
  } else {
    rig.link = std::make_unique<FaultyLink>(rig.device.get(), faults, scenario.rates.haptic_hz);
    rig.stylus = rig.link.get();
  }
  return rig;
}

}  // namespace teleop::app
