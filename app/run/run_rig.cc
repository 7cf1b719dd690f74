#include "app/run/run_rig.h"

#include "app/sim/mujoco_robot.h"
#ifdef TELEOP_HAVE_OPENHAPTICS
#include "app/hardware/touch_device.h"
#include "app/run/wall_clock_pacer.h"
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

// master.source: touch, the real stylus in the operator's hand (so master.operator, a model of
// that hand, is unused); the run then keeps pace with the wall clock
void AttachTouchDevice(RunRig* rig) {
#ifdef TELEOP_HAVE_OPENHAPTICS
  rig->device = std::make_unique<TouchDevice>(TouchDeviceConfig{});
  // step the simulation, then wait for real time to catch up
  auto pacer = std::make_shared<WallClockPacer>();
  rig->advance_to = [advance = std::move(rig->advance_to), pacer](double t_s) {
    advance(t_s);
    pacer->WaitUntil(t_s);
  };
#else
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
  if (scenario.robot.backend == "hardware") {
    throw DeviceError("robot.backend: hardware: the Dynamixel bus backend (port " +
                      scenario.robot.port + ") is not part of this build yet");
  }
  rig.world = std::make_unique<MujocoWorld>(scenario.robot.model);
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

  // the stylus: an intention, optionally moved by the operator hand under the rendered force
  const MasterConfig& master = scenario.master;
  if (master.source == "touch") AttachTouchDevice(&rig);
  if (master.source == "udp") {
    throw DeviceError("master.source: " + master.source +
                      ": this device backend is not part of this build yet");
  }
  std::unique_ptr<SyntheticTrace> trace;
  std::unique_ptr<StylusSource> recording;
  if (master.source == "synthetic") {
    trace = std::make_unique<SyntheticTrace>(master.synthetic);
    // the filter figures compare with the intention; the operator hand's own motion is not noise
    if (!master.operator_enabled) {
      rig.intention = std::make_unique<SyntheticTrace>(master.synthetic);
    }
  } else if (master.source == "recorded") {
    recording = std::make_unique<RecordedTrace>(master.recorded_file);
  }
  if (!rig.device) {
    rig.device = std::make_unique<SimulatedStylus>(
        std::move(trace), std::move(recording),
        master.operator_enabled ? &master.operator_hand : nullptr, HapticDeviceSpec{});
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
