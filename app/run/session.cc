#include "app/run/session.h"

#include <algorithm>

#include "app/hardware/dynamixel_robot.h"
#include "app/hardware/udp_stylus.h"
#include "app/scenario/scenario_loader.h"
#include "app/sim/mujoco_robot.h"
#ifdef TELEOP_HAVE_OPENHAPTICS
#include "app/hardware/touch_device.h"
#endif
#include "app/sources/faulty_link.h"
#include "app/sources/recorded_trace.h"
#include "app/sources/simulated_stylus.h"
#include "app/viewer/mouse_stylus.h"

namespace teleop::app {
namespace {

void Restore(const std::vector<double>& from, mjtNum* to) {
  std::copy(from.begin(), from.end(), to);
}

std::unique_ptr<DynamixelRobot> MakeHardwareArm(const Scenario& scenario,
                                                const SerialChain& chain) {
  DynamixelRobotConfig config;
  config.port = scenario.robot.port;
  config.baud = scenario.robot.baud;
  config.timeout_s = scenario.robot.timeout_s;
  config.max_retries = scenario.robot.max_retries;
  config.state_period_s = scenario.robot.state_period_s;
  config.stale_command_s = scenario.robot.stale_command_s;
  config.torque_off_on_deactivate = scenario.robot.torque_off_on_deactivate;
  config.profile = scenario.command.profile;
  if (const std::string error = config.Validate(); !error.empty()) {
    throw ScenarioError("robot: " + error);
  }
  return std::make_unique<DynamixelRobot>(chain, config);
}

// the Dynamixel figures, in DeviceFigureNames' order
constexpr std::size_t kFirstDynamixelFigure = 9;
constexpr std::size_t kDynamixelFigures = 10;

}  // namespace

Session::Session(std::shared_ptr<const RigModel> model, const SessionPacing& pacing)
    : model_(std::move(model)), pipeline_(model_->pipeline_config(), model_->chain()) {
  const Scenario& scenario = model_->scenario();
  const MasterSource source = scenario.master.source;
  const bool live_device = scenario.robot.backend == RobotBackendKind::kHardware ||
                           source == MasterSource::kTouch || source == MasterSource::kUdp;
  if (live_device && pacing.wall_clock && pacing.speed != 1.0) {
    throw ScenarioError(
        "--speed: a run with a live device (the arm, the Touch or a UDP stylus) keeps the wall "
        "clock's pace; expected --speed 1");
  }
  const SerialChain& chain = model_->chain();

  // the arm
  if (scenario.robot.backend == RobotBackendKind::kHardware) {
    std::unique_ptr<DynamixelRobot> arm = MakeHardwareArm(scenario, chain);
    dxl_ = arm.get();
    robot_ = std::move(arm);
    robot_->Configure();
    robot_->Activate();
    // the loop runs on the wall clock: the arm moves in real time
    pacer_ = std::make_unique<WallClockPacer>();
  } else {
    world_ = std::make_unique<MujocoWorld>(model_->mj_model());
    MujocoRobotConfig config;
    config.q_initial = scenario.robot.q_initial;
    config.settle_s = 0.0;  // the model settled the arm once; start from its copy
    config.profile = scenario.command.profile;
    auto robot = std::make_unique<MujocoRobot>(world_.get(), chain, config);
    sim_ = robot.get();
    robot_ = std::move(robot);
    robot_->Configure();
    mjData& d = world_->data();
    const SettledState& settled = model_->settled();
    Restore(settled.qpos, d.qpos);
    Restore(settled.qvel, d.qvel);
    Restore(settled.act, d.act);
    Restore(settled.ctrl, d.ctrl);
    Restore(settled.qacc_warmstart, d.qacc_warmstart);
    d.time = 0.0;
    mj_forward(&world_->model(), &d);
    robot_->Activate();
  }

  // the stylus: a live peer, or an intention optionally moved by the operator hand
  const MasterConfig& master = scenario.master;
  switch (master.source) {
    case MasterSource::kTouch:
#ifdef TELEOP_HAVE_OPENHAPTICS
      device_ = std::make_unique<TouchDevice>(master.touch);
      break;
#else
      throw DeviceError(
          "master.source: touch: this build has no OpenHaptics; install OpenHaptics and configure "
          "with -DTELEOP_WITH_OPENHAPTICS=ON");
#endif
    case MasterSource::kUdp: {
      auto udp = std::make_unique<UdpStylus>(master.udp);
      udp_ = udp.get();
      device_ = std::move(udp);
      break;
    }
    case MasterSource::kMouse: {
      const PipelineConfig& config = model_->pipeline_config();
      auto mouse = std::make_unique<MouseStylus>(config.mapping.R_BD, config.mapping.scale,
                                                 HapticDeviceSpec{});
      mouse_ = mouse.get();
      device_ = std::move(mouse);
      break;
    }
    case MasterSource::kSynthetic:
    case MasterSource::kRecorded: {
      std::unique_ptr<SyntheticTrace> trace;
      std::unique_ptr<StylusSource> recording;
      if (master.source == MasterSource::kSynthetic) {
        trace = std::make_unique<SyntheticTrace>(master.synthetic);
        // the filter figures compare with the intention; the operator hand's own motion is not
        // noise
        if (!master.operator_enabled) {
          intention_ = std::make_unique<SyntheticTrace>(master.synthetic);
        }
      } else {
        recording = std::make_unique<RecordedTrace>(model_->recorded_samples());
      }
      device_ = std::make_unique<SimulatedStylus>(
          std::move(trace), std::move(recording),
          master.operator_enabled ? &master.operator_hand : nullptr, HapticDeviceSpec{});
      break;
    }
  }
  // a live master device: the simulation keeps pace with the wall clock so that the device's
  // samples and the rendered force line up with real time (the real arm already does); a mouse
  // or a viewed run at the pace asked for
  if (!pacer_ && live_device) pacer_ = std::make_unique<WallClockPacer>();
  if (!pacer_ && (pacing.wall_clock || source == MasterSource::kMouse)) {
    pacer_ = std::make_unique<WallClockPacer>(pacing.wall_clock ? pacing.speed : 1.0);
  }

  // the link from the device, with its faults
  FaultyLinkParams faults;
  faults.latency_s = scenario.faults.latency_s;
  faults.jitter_s = scenario.faults.jitter_s;
  faults.drop_rate = scenario.faults.drop_rate;
  faults.noise_m = scenario.faults.noise_m;
  faults.seed = scenario.seed;
  if (faults.transparent()) {
    stylus_ = device_.get();
  } else {
    link_ = std::make_unique<FaultyLink>(device_.get(), faults, scenario.rates.haptic_hz);
    stylus_ = link_.get();
  }
}

Session::~Session() {
  if (!stopped_ && robot_) robot_->Deactivate();
}

void Session::AdvanceTo(double t_s) {
  if (sim_ != nullptr) sim_->Advance(t_s);
  if (pacer_) pacer_->WaitUntil(t_s);
}

void Session::Stop(double t_s) noexcept {
  if (stopped_) return;
  stopped_ = true;
  if (device_) device_->WriteForce(t_s, Eigen::Vector3d::Zero());
  if (robot_) robot_->Deactivate();
}

std::vector<std::string> Session::DeviceWarnings() const {
  return dxl_ != nullptr ? dxl_->warnings() : std::vector<std::string>{};
}

Figures Session::DeviceFigures() const {
  Figures figures;
  const std::vector<std::string>& names = DeviceFigureNames();
  if (udp_ != nullptr) {
    const UdpStylusCounters& c = udp_->counters();
    const std::uint64_t values[] = {c.received,       c.accepted,    c.malformed,
                                    c.out_of_order,   c.stale,       c.empty,
                                    c.receive_errors, c.forces_sent, c.send_errors};
    for (std::size_t i = 0; i < std::size(values); ++i) {
      figures.push_back({names[i], static_cast<double>(values[i])});
    }
  }
  if (dxl_ != nullptr && dxl_->bus() != nullptr) {
    const DynamixelRobotCounters& r = dxl_->counters();
    const DxlBusCounters& b = dxl_->bus()->counters();
    const double values[kDynamixelFigures] = {static_cast<double>(r.state_reads),
                                              static_cast<double>(r.missed_reads),
                                              static_cast<double>(dxl_->bus()->retries()),
                                              static_cast<double>(b.bad_crc),
                                              static_cast<double>(b.timeouts),
                                              static_cast<double>(b.wrong_id),
                                              static_cast<double>(b.malformed + b.wrong_length),
                                              static_cast<double>(r.away),
                                              static_cast<double>(r.restarts),
                                              r.longest_away_s};
    for (std::size_t i = 0; i < kDynamixelFigures; ++i) {
      figures.push_back({names[kFirstDynamixelFigure + i], values[i]});
    }
  }
  if (pacer_) {
    figures.push_back({names[names.size() - 2], static_cast<double>(pacer_->overruns())});
    figures.push_back({names.back(), pacer_->realtime() ? 1.0 : 0.0});
  }
  return figures;
}

}  // namespace teleop::app
