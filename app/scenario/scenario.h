#pragma once
/// A scenario: everything one `teleop run` needs, as plain config structs (the core ones where a
/// core stage consumes them). Loaded from YAML by LoadScenario (scenario_loader.h); every field
/// has a default, so a scenario file only says what differs.

#include <memory>
#include <string>
#include <vector>

#include "app/hardware/touch_device.h"
#include "app/hardware/udp_stylus.h"
#include "app/scenario/key_origin.h"
#include "app/sim/world_config.h"
#include "core/command/time_profile.h"
#include "core/filter/one_euro_filter.h"
#include "core/haptics/passivity_observer.h"
#include "core/haptics/virtual_coupling.h"
#include "core/ik/seiko_contact_switch.h"
#include "core/ik/seiko_ik.h"
#include "core/input/operator_hand.h"
#include "core/input/synthetic_trace.h"
#include "core/mapping/frame_mapping.h"
#include "core/pipeline.h"
#include "core/types.h"

namespace teleop::app {

// Every enumerated key of a scenario is one of these (or a core enum: IkSolverKind, IkFeedback,
// CouplingReference, OneEuroVectorMode, TraceKind). The loader alone turns their YAML names into
// values (scenario_loader.cc); no other code compares a choice as a string.

/// robot.backend: the simulated arm in MuJoCo, or the real one on a Dynamixel bus.
enum class RobotBackendKind { kSim, kHardware };
/// master.source: where the stylus samples come from: a synthetic trace, a recorded one, the
/// Touch, a UDP peer, or the viewer window's mouse (teleop run --view).
enum class MasterSource { kSynthetic, kRecorded, kTouch, kUdp, kMouse };
/// mapping.rotation: a named device-to-robot rotation, or mapping.matrix.
enum class MappingRotation { kTouchToRobot, kIdentity, kMatrix };
/// render.camera: a named camera of the scene, or the free camera of render.azimuth_deg etc.
enum class CameraMode { kNamed, kFree };

struct RatesConfig {
  double haptic_hz{1000.0};    ///< pipeline ticks per second
  double command_hz{40.0};     ///< servo goals per second (Sync Write rate)
  double physics_dt_s{0.001};  ///< MuJoCo timestep; the haptic period is a whole multiple
  int log_every{1};            ///< one log row every N haptic ticks
};

struct RobotConfig {
  RobotBackendKind backend{RobotBackendKind::kSim};
  std::string model;           ///< MJCF scene (default: models/scene_box.xml of the source tree)
  std::string urdf;            ///< URDF of the arm (default: models/vx300s/vx300s.urdf)
  std::string port{"/dev/ttyDXL"};  ///< serial port of the Dynamixel bus (hardware)
  /// Simulation only: where the arm starts (the real arm starts where it is).
  JointVector q_initial{(JointVector() << 0.0, -0.96, 1.16, 0.0, -0.3, 0.0).finished()};
  double settle_s{1.0};  ///< simulation only: settle under gravity before t = 0
  // hardware only: the Dynamixel bus (DynamixelRobotConfig)
  int baud{1000000};            ///< bus speed [bit/s]
  double timeout_s{0.01};       ///< wait for a status packet, per attempt [s]
  int max_retries{2};           ///< further attempts after a failed transaction
  double state_period_s{0.01};  ///< refresh the joint state at most this often [s] (100 Hz)
  double stale_command_s{0.5};  ///< hold position after this long without a command [s]
  bool torque_off_on_deactivate{false};  ///< at the end of the run (the arm then falls)
};

struct MasterConfig {
  MasterSource source{MasterSource::kSynthetic};
  /// A stylus sample older than this when the pipeline reads it is stale: the arm holds and the
  /// force goes to zero [s]. Raise it with faults.latency_s above it.
  double stale_after_s{0.05};
  SyntheticTraceParams synthetic;
  std::string recorded_file;     ///< CSV for source: recorded
  bool operator_enabled{false};  ///< hand model: the feedback force moves the stylus
  OperatorHandParams operator_hand;
  /// source: udp: the address and port to listen on and when a sample is too old (the device
  /// spec stays the Touch's); the run is then paced on the wall clock
  UdpStylusConfig udp;
  /// source: touch (a build with OpenHaptics): the device name from Touch_Setup (empty: the
  /// default device), when a sample or a force is too old, how long to wait for calibration
  TouchDeviceConfig touch;
};

struct MappingConfig {
  FrameMappingParams params;
  MappingRotation rotation{MappingRotation::kTouchToRobot};  ///< kMatrix: params.R_BD as read
  /// Re-anchor at start so the stylus's first sample maps onto the arm's present end effector
  /// (otherwise the absolute mapping with offset_m applies from the first tick).
  bool anchor_at_start{true};
};

struct FilterConfig {
  bool enabled{true};
  OneEuroParams3 params;
};

struct IkConfig {
  IkSolverKind solver{IkSolverKind::kResolvedRate};  ///< rrmc | seiko
  IkFeedback feedback{IkFeedback::kModel};  ///< model | measured (close the loop on the measured EE)
  bool position_only{false};
  double k_t_per_s{4.0};
  double k_r_per_s{4.0};
  double damping{0.02};
  double sigma_threshold{0.05};
  double max_linear_m_per_s{1.0};
  double max_angular_rad_per_s{3.0};
  bool gravity_compensation{true};    ///< add K⁻¹·g(q) to the servo goals
  bool velocity_compensation{false};  ///< add K⁻¹·D·q̇ too (servo damping lag)
  /// solver: seiko (ik.seiko in YAML): the QP's weights and limits, and when and how hard it
  /// presses. dt_s is not read: the runner sets it to the haptic period.
  SeikoParams seiko;
  SeikoContactSwitchParams seiko_contact;
};

struct CommandConfig {
  TimeProfileParams profile;
  double stale_after_s{0.1};
};

struct HapticsConfig {
  VirtualCouplingParams coupling;     ///< R_BD and force_scale are taken from the mapping
  CouplingReference reference{CouplingReference::kExpected};  ///< raw | expected
  bool passivity_enabled{false};
  PassivityObserverParams passivity;
};

struct FaultsConfig {
  double latency_s{0.0};  ///< stylus samples arrive this late
  double jitter_s{0.0};   ///< plus a seeded uniform [0, jitter] delay
  double drop_rate{0.0};  ///< fraction of samples lost
  double noise_m{0.0};    ///< white noise added to the stylus position
};

struct RenderConfig {
  bool enabled{false};
  double fps{30.0};             ///< frames per second of simulated time
  int width{640};               ///< even, at most the model's offwidth
  int height{480};              ///< even, at most the model's offheight
  CameraMode camera_mode{CameraMode::kNamed};  ///< YAML camera: free, or a camera's name
  std::string camera_name{"front"};            ///< with kNamed: a camera of the scene
  double azimuth_deg{140.0};
  double elevation_deg{-20.0};
  double distance_m{1.3};
  Eigen::Vector3d lookat_m{0.35, 0.0, 0.15};
  bool shadows{false};  ///< shadow mapping (costly in software rendering)
  int multisamples{0};  ///< off-screen anti-aliasing samples
};

/// One `expect:` line: a summary figure and its bounds.
struct Expectation {
  std::string metric;  ///< a dotted summary key, e.g. "feedback.free_space_rms_n"
  double min{-1e300};
  double max{1e300};
};

struct Scenario;

/// A re-run of the scenario with some values changed, reported next to the main run.
struct Variant {
  std::string name;
  std::vector<std::string> set;  ///< "dotted.key=value" overrides
  /// The main scenario with `set` applied on top of its --set overrides, loaded and checked like
  /// the main one (its own variants and expectations empty). Null only if built by hand.
  std::shared_ptr<const Scenario> scenario;
};

struct Scenario {
  std::string name;
  std::string source_path;             ///< the file it was loaded from
  std::vector<std::string> overrides;  ///< the --set assignments applied on top
  KeyOrigins origins;                  ///< where each key's value was set (for messages)
  double duration_s{8.0};  ///< simulated seconds; +infinity (.inf): until stopped (a live run)
  unsigned seed{7};
  RatesConfig rates;
  RobotConfig robot;
  MasterConfig master;
  MappingConfig mapping;
  FilterConfig filter;
  IkConfig ik;
  CommandConfig command;
  HapticsConfig haptics;
  FaultsConfig faults;
  RenderConfig render;
  WorldConfig world;  ///< the scene: the box's place, size and contact (app/sim/world_config.h)
  std::vector<Expectation> expect;
  std::vector<Variant> variants;
};

}  // namespace teleop::app
