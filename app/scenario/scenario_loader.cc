#include "app/scenario/scenario_loader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <type_traits>

#include "app/hardware/serial_port.h"
#include "app/model/source_tree.h"
#include "app/run/figure_catalog.h"
#include "core/haptics/haptic_device_spec.h"

namespace teleop::app {
namespace {

// a number for a message: six significant digits
std::string FormatNumber(double x) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", x);
  return text;
}

// ---- the YAML names of every enumerated key ----

const EnumNames<RobotBackendKind> kBackendNames = {{RobotBackendKind::kSim, "sim"},
                                                   {RobotBackendKind::kHardware, "hardware"}};
const EnumNames<MasterSource> kSourceNames = {{MasterSource::kSynthetic, "synthetic"},
                                              {MasterSource::kRecorded, "recorded"},
                                              {MasterSource::kTouch, "touch"},
                                              {MasterSource::kUdp, "udp"},
                                              {MasterSource::kMouse, "mouse"}};
const EnumNames<MappingRotation> kRotationNames = {
    {MappingRotation::kTouchToRobot, "touch_to_robot"},
    {MappingRotation::kIdentity, "identity"},
    {MappingRotation::kMatrix, "matrix"}};
const EnumNames<IkSolverKind> kSolverNames = {{IkSolverKind::kResolvedRate, "rrmc"},
                                              {IkSolverKind::kSeiko, "seiko"}};
const EnumNames<IkFeedback> kFeedbackNames = {{IkFeedback::kModel, "model"},
                                              {IkFeedback::kMeasured, "measured"}};
const EnumNames<CouplingReference> kReferenceNames = {{CouplingReference::kRaw, "raw"},
                                                      {CouplingReference::kExpected, "expected"}};
const EnumNames<OneEuroVectorMode> kFilterModeNames = {
    {OneEuroVectorMode::kPerAxis, "per_axis"}, {OneEuroVectorMode::kSharedCutoff, "shared_cutoff"}};
const EnumNames<TraceKind> kTraceKindNames = {{TraceKind::kHold, "hold"},
                                              {TraceKind::kLine, "line"},
                                              {TraceKind::kCircle, "circle"},
                                              {TraceKind::kApproachAndPress, "approach_and_press"}};

// ---- the fields of every section, listed once for reading and writing ----

template <class V>
void VisitFields(V& v, OneEuroParams* p) {
  v.Number("min_cutoff_hz", &p->min_cutoff_hz, Range::Positive());
  v.Number("beta", &p->beta, Range::AtLeast(0));
  v.Number("d_cutoff_hz", &p->d_cutoff_hz, Range::Positive());
}

template <class V>
void VisitFields(V& v, FilterConfig* p) {
  v.Bool("enabled", &p->enabled);
  VisitFields(v, &p->params.axis);
  v.Enum("mode", &p->params.mode, kFilterModeNames);
}

template <class V>
void VisitFields(V& v, RatesConfig* p) {
  v.Number("haptic_hz", &p->haptic_hz, Range::Closed(1, 10000));
  v.Number("command_hz", &p->command_hz, {0, 1000, true, false});
  v.Number("physics_dt_s", &p->physics_dt_s, {0, 0.01, true, false});
  v.Integer("log_every", &p->log_every, 1, 1000000);
}

template <class V>
void VisitFields(V& v, RobotConfig* p) {
  v.Enum("backend", &p->backend, kBackendNames);
  v.File("model", &p->model);
  v.File("urdf", &p->urdf);
  v.String("port", &p->port);
  v.Vector6("q_initial", &p->q_initial, Range::Closed(-M_PI, M_PI));
  v.Number("settle_s", &p->settle_s, Range::Closed(0, 60));
  v.Integer("baud", &p->baud, 9600, 4000000);
  v.Number("timeout_s", &p->timeout_s, {0, 1, true, false});
  v.Integer("max_retries", &p->max_retries, 0, 10);
  v.Number("state_period_s", &p->state_period_s, Range::Closed(0, 1));
  v.Number("stale_command_s", &p->stale_command_s, {0, 3600, true, false});
  v.Bool("torque_off_on_deactivate", &p->torque_off_on_deactivate);
}

template <class V>
void VisitFields(V& v, TremorParams* p) {
  v.Number("amplitude_m", &p->amplitude_m, Range::Closed(0, 0.01));
  v.Number("min_hz", &p->min_hz, Range::Positive());
  v.Number("max_hz", &p->max_hz, Range::Positive());
  v.Number("noise_m", &p->noise_m, Range::Closed(0, 0.01));
}

template <class V>
void VisitFields(V& v, SyntheticTraceParams* p) {
  v.Enum("kind", &p->kind, kTraceKindNames);
  const Range position = Range::Closed(-0.5, 0.5);
  v.Vector3("start_m", &p->start_m, position);
  v.Vector3("end_m", &p->end_m, position);
  v.Number("period_s", &p->period_s, Range::Positive());
  v.Number("radius_m", &p->radius_m, Range::Closed(0, 0.5));
  v.Number("frequency_hz", &p->frequency_hz, Range::Closed(0, 20));
  v.Vector3("axis", &p->axis);
  v.Vector3("above_m", &p->above_m, position);
  v.Vector3("press_m", &p->press_m, position);
  v.Number("start_delay_s", &p->start_delay_s, Range::AtLeast(0));
  v.Number("approach_s", &p->approach_s, Range::Positive());
  v.Number("descend_s", &p->descend_s, Range::Positive());
  v.Number("hold_s", &p->hold_s, Range::AtLeast(0));
  v.Number("ascend_s", &p->ascend_s, Range::Positive());
  v.Number("retreat_s", &p->retreat_s, Range::Positive());
  v.Section("tremor", [&](V& s) { VisitFields(s, &p->tremor); });
}

template <class V>
void VisitFields(V& v, OperatorHandParams* p) {
  v.Number("mass_kg", &p->mass_kg, Range::Positive());
  v.Number("stiffness_n_per_m", &p->stiffness_n_per_m, Range::Positive());
  v.Number("damping_ns_per_m", &p->damping_ns_per_m, Range::AtLeast(0));
}

template <class V>
void VisitFields(V& v, MasterConfig* p) {
  v.Enum("source", &p->source, kSourceNames);
  v.Number("stale_after_s", &p->stale_after_s, {0, 10, true, false});
  v.Section("synthetic", [&](V& s) {
    VisitFields(s, &p->synthetic);
    s.Unsigned("seed", &p->synthetic.seed);
  });
  v.Section("recorded", [&](V& s) { s.File("file", &p->recorded_file); });
  v.Section("operator", [&](V& s) {
    s.Bool("enabled", &p->operator_enabled);
    VisitFields(s, &p->operator_hand);
  });
  v.Section("udp", [&](V& s) {
    s.String("address", &p->udp.address);       // an IPv4 literal, checked by UdpStylusConfig
    s.Integer("port", &p->udp.port, 1, 65535);  // not 0 (an OS-picked port): no peer could know it
    s.Number("stale_after_s", &p->udp.stale_after_s, {0, 10, true, false});
  });
  v.Section("touch", [&](V& s) {
    s.String("device", &p->touch.device_name);  // empty: OpenHaptics' default device
    s.Number("stale_after_s", &p->touch.stale_after_s, {0, 10, true, false});
    s.Number("calibration_wait_s", &p->touch.calibration_wait_s, Range::Closed(0, 600));
  });
}

template <class V>
void VisitFields(V& v, MappingConfig* p) {
  v.Number("scale", &p->params.scale, Range::Positive());
  v.Enum("rotation", &p->rotation, kRotationNames);
  if (p->rotation == MappingRotation::kMatrix) v.Matrix3("matrix", &p->params.R_BD);  // rows
  v.Vector3("offset_m", &p->params.p_BD_m, Range::Closed(-2, 2));
  v.Number("force_scale", &p->params.force_scale, Range::Positive());
  v.Bool("map_orientation", &p->params.map_orientation);
  v.Vector3("workspace_min_m", &p->params.workspace_min_m, Range::Closed(-2, 2));
  v.Vector3("workspace_max_m", &p->params.workspace_max_m, Range::Closed(-2, 2));
  v.Bool("anchor_at_start", &p->anchor_at_start);
}

template <class V>
void VisitFields(V& v, IkConfig* p) {
  v.Enum("solver", &p->solver, kSolverNames);
  v.Enum("feedback", &p->feedback, kFeedbackNames);
  v.Bool("position_only", &p->position_only);
  v.Number("k_t_per_s", &p->k_t_per_s, Range::Closed(0, 1000));
  v.Number("k_r_per_s", &p->k_r_per_s, Range::Closed(0, 1000));
  v.Number("damping", &p->damping, {0, 10, true, false});
  v.Number("sigma_threshold", &p->sigma_threshold, {0, 10, true, false});
  v.Number("max_linear_m_per_s", &p->max_linear_m_per_s, {0, 100, true, false});
  v.Number("max_angular_rad_per_s", &p->max_angular_rad_per_s, {0, 1000, true, false});
  v.Bool("gravity_compensation", &p->gravity_compensation);
  v.Bool("velocity_compensation", &p->velocity_compensation);
  v.Section("seiko", [&](V& x) {
    SeikoParams& q = p->seiko;
    x.Vector6("posture_rad", &q.posture_rad, Range::Closed(-M_PI, M_PI));
    x.Number("position_weight", &q.position_weight, Range::AtLeast(0));
    x.Number("orientation_weight", &q.orientation_weight, Range::AtLeast(0));
    x.Number("posture_weight", &q.posture_weight, Range::AtLeast(0));
    x.Number("step_weight", &q.step_weight, Range::Positive());
    x.Number("torque_weight", &q.torque_weight, Range::AtLeast(0));
    x.Number("force_tangent_weight", &q.force_tangent_weight, Range::AtLeast(0));
    x.Number("force_normal_weight", &q.force_normal_weight, Range::AtLeast(0));
    x.Number("force_step_weight", &q.force_step_weight, Range::Positive());
    x.Number("friction_coefficient", &q.friction_coefficient, Range::Positive());
    x.Number("max_normal_force_n", &q.max_normal_force_n, {0, 1000, true, false});
    x.Number("force_rate_n_per_s", &q.force_rate_n_per_s, {0, 1e4, true, false});
    x.Number("torque_limit_fraction", &q.torque_limit_fraction, {0, 1, true, false});
    SeikoContactSwitchParams& c = p->seiko_contact;
    x.Number("onset_force_n", &c.onset_force_n, {0, 100, true, false});
    x.Number("push_stiffness_n_per_m", &c.push_stiffness_n_per_m, {0, 1e5, true, false});
    x.Number("push_deadband_m", &c.push_deadband_m, Range::Closed(0, 0.1));
    x.Number("max_target_force_n", &c.max_target_force_n, {0, 1000, true, false});
    x.Number("release_margin_m", &c.release_margin_m, Range::Closed(0, 0.1));
    x.Number("force_gain_per_s", &c.force_gain_per_s, Range::Closed(0, 1000));
    x.Number("max_force_correction_n", &c.max_force_correction_n, Range::Closed(0, 100));
  });
}

template <class V>
void VisitFields(V& v, CommandConfig* p) {
  v.Number("moving_time_s", &p->profile.moving_time_s,
           Range::Closed(0, TimeProfileParams::kMaxTime_s));
  v.Number("accel_time_s", &p->profile.accel_time_s,
           Range::Closed(0, TimeProfileParams::kMaxTime_s));
  v.Number("stale_after_s", &p->stale_after_s, {0, 3600, true, false});
}

template <class V>
void VisitFields(V& v, HapticsConfig* p) {
  VirtualCouplingParams& c = p->coupling;
  v.Number("stiffness_n_per_m", &c.stiffness_n_per_m, Range::Closed(0, 1e5));
  v.Number("deadband_m", &c.deadband_m, Range::Closed(0, 0.1));
  v.Number("damping_ns_per_m", &c.damping_ns_per_m, Range::Closed(0, 100));
  v.Number("max_force_n", &c.max_force_n, {0, 100, true, false});
  v.Number("ramp_time_s", &c.ramp_time_s, Range::Closed(0, 60));
  v.Enum("reference", &p->reference, kReferenceNames);
  v.Section("passivity", [&](V& s) {
    s.Bool("enabled", &p->passivity_enabled);
    s.Number("alpha_max_ns_per_m", &p->passivity.alpha_max_ns_per_m, {0, 1e4, true, false});
    s.Number("v_eps_m_per_s", &p->passivity.v_eps_m_per_s, Range::Closed(0, 1));
  });
}

template <class V>
void VisitFields(V& v, FaultsConfig* p) {
  v.Number("latency_s", &p->latency_s, Range::Closed(0, 1));
  v.Number("jitter_s", &p->jitter_s, Range::Closed(0, 1));
  v.Number("drop_rate", &p->drop_rate, Range::Closed(0, 1));
  v.Number("noise_m", &p->noise_m, Range::Closed(0, 0.01));
}

template <class V>
void VisitFields(V& v, RenderConfig* p) {
  v.Bool("enabled", &p->enabled);
  v.Number("fps", &p->fps, {0, 240, true, false});
  v.Integer("width", &p->width, 16, 4096);
  v.Integer("height", &p->height, 16, 4096);
  // a camera's name, or "free": the one string choice whose values the scene defines
  std::string camera = p->camera_mode == CameraMode::kFree ? "free" : p->camera_name;
  v.String("camera", &camera);
  if (camera == "free") {
    p->camera_mode = CameraMode::kFree;
  } else {
    p->camera_mode = CameraMode::kNamed;
    p->camera_name = camera;
  }
  v.Number("azimuth_deg", &p->azimuth_deg, Range::Closed(-360, 360));
  v.Number("elevation_deg", &p->elevation_deg, Range::Closed(-90, 90));
  v.Number("distance_m", &p->distance_m, {0, 100, true, false});
  v.Vector3("lookat_m", &p->lookat_m, Range::Closed(-10, 10));
  v.Bool("shadows", &p->shadows);
  v.Integer("multisamples", &p->multisamples, 0, 16);
}

// ---- world: the scene (app/sim/world_config.h, applied by app/sim/scene_model.h) ----

const EnumNames<BoxContact> kBoxContactNames = {{BoxContact::kMjcf, "mjcf"},
                                                {BoxContact::kSpring, "spring"}};

template <class V>
void VisitFields(V& v, BoxConfig* p) {
  const Range length = Range::Closed(-2, 2);
  v.Vector3("center_m", &p->center_m, length);
  v.Vector3("size_m", &p->size_m, {0, 2, true, false});
  // giving a stiffness or a damping asks for the spring; the MJCF's contact is written as such
  constexpr bool kReading = std::is_same_v<V, YamlReader>;
  if constexpr (kReading) {
    if (v.Has("stiffness_n_per_m") || v.Has("damping_ns_per_m")) p->contact = BoxContact::kSpring;
  }
  v.Enum("contact", &p->contact, kBoxContactNames);
  if (p->contact == BoxContact::kSpring) {
    v.Number("stiffness_n_per_m", &p->stiffness_n_per_m, {0, 1e6, true, false});
    v.Number("damping_ns_per_m", &p->damping_ns_per_m, Range::Closed(0, 1e4));
  } else if constexpr (kReading) {
    for (const char* key : {"stiffness_n_per_m", "damping_ns_per_m"}) {
      if (v.Has(key)) v.Fail(key, "applies with contact: spring, and contact is mjcf");
    }
  }
  v.Number("friction", &p->friction, Range::Closed(0, 10));
}

template <class V>
void VisitFields(V& v, WorldConfig* p) {
  v.Section("box", [&](V& s) { VisitFields(s, &p->box); });
}

template <class V>
void VisitFields(V& v, Scenario* s) {
  v.String("name", &s->name);
  // .inf: a live run, until Ctrl-C or the viewer's window closes
  v.NumberOrInfinity("duration_s", &s->duration_s, {0, 3600, true, false});
  v.Unsigned("seed", &s->seed);
  v.Section("rates", [&](V& x) { VisitFields(x, &s->rates); });
  v.Section("robot", [&](V& x) { VisitFields(x, &s->robot); });
  v.Section("master", [&](V& x) { VisitFields(x, &s->master); });
  v.Section("mapping", [&](V& x) { VisitFields(x, &s->mapping); });
  v.Section("filter", [&](V& x) { VisitFields(x, &s->filter); });
  v.Section("ik", [&](V& x) { VisitFields(x, &s->ik); });
  v.Section("command", [&](V& x) { VisitFields(x, &s->command); });
  v.Section("haptics", [&](V& x) { VisitFields(x, &s->haptics); });
  v.Section("faults", [&](V& x) { VisitFields(x, &s->faults); });
  v.Section("render", [&](V& x) { VisitFields(x, &s->render); });
  v.Section("world", [&](V& x) { VisitFields(x, &s->world); });
}

// ---- checks across fields, after reading ----

// The start of a message about `key`: where its value was set, else where its nearest enclosing
// section was, else the scenario file (the key has its default).
std::string PrefixOf(const Scenario& s, const std::string& key) {
  for (std::string k = key;;) {
    if (const auto it = s.origins.find(k); it != s.origins.end()) return it->second.prefix;
    const std::size_t dot = k.rfind('.');
    if (dot == std::string::npos) return s.source_path + ": ";
    k.resize(dot);
  }
}

[[noreturn]] void Fail(const Scenario& s, const std::string& key, const std::string& message) {
  throw KeyError(s, key, message);
}

bool Overridden(const Scenario& s, const std::string& key) {
  const auto it = s.origins.find(key);
  return it != s.origins.end() && it->second.overridden;
}

// A config's Validate() message about `section`: "port: expected ..." names the field, "scale must
// be ..." starts with it; either way the message points at that field's line when it has one.
void Check(const Scenario& s, const std::string& section, const std::string& error) {
  if (error.empty()) return;
  const std::size_t end = error.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_");
  const std::string field = error.substr(0, end);
  if (!field.empty() && end != std::string::npos && error.compare(end, 2, ": ") == 0) {
    Fail(s, section + "." + field, error.substr(end + 2));
  }
  const std::string key = section + "." + field;
  const bool has_field = !field.empty() && s.origins.count(key) > 0;
  throw ScenarioError((has_field ? PrefixOf(s, key) : PrefixOf(s, section)) + section + ": " +
                      error);
}

void CheckScenario(Scenario* s) {
  const RatesConfig& r = s->rates;
  const double ratio = 1.0 / (r.haptic_hz * r.physics_dt_s);
  if (std::abs(ratio - std::round(ratio)) > 1e-9 || std::round(ratio) < 1) {
    // name the key the user changed last: an override, else the one the file sets
    const bool haptic =
        Overridden(*s, "rates.haptic_hz") ||
        (!Overridden(*s, "rates.physics_dt_s") && s->origins.count("rates.haptic_hz") > 0 &&
         s->origins.count("rates.physics_dt_s") == 0);
    Fail(*s, haptic ? "rates.haptic_hz" : "rates.physics_dt_s",
         "the haptic period 1/haptic_hz (" + FormatNumber(1.0 / r.haptic_hz) +
             " s) must be a whole multiple of physics_dt_s (" + FormatNumber(r.physics_dt_s) +
             " s)");
  }
  if (r.command_hz > r.haptic_hz) {
    Fail(*s, "rates.command_hz", "expected at most haptic_hz (" + FormatNumber(r.haptic_hz) + ")");
  }
  if (s->name.empty()) s->name = std::filesystem::path(s->source_path).stem().string();
  if (s->name.find_first_of("/\\ ") != std::string::npos || s->name == "." || s->name == "..") {
    const bool from_file = s->origins.count("name") == 0;
    Fail(*s, "name",
         "expected a plain name (no spaces or slashes), got '" + s->name + "'" +
             (from_file ? " (from the file name; set name: to choose one)" : ""));
  }
  // files: defaults from the source tree, the rest relative to the scenario
  if (s->robot.model.empty()) s->robot.model = DefaultSceneModelPath();
  if (s->robot.urdf.empty()) s->robot.urdf = DefaultUrdfPath();
  if (s->robot.backend == RobotBackendKind::kHardware && s->robot.port.empty()) {
    Fail(*s, "robot.port", "expected the serial device of the Dynamixel bus");
  }
  if (s->robot.backend == RobotBackendKind::kHardware && s->render.enabled) {
    Fail(*s, "render.enabled", "rendering needs the simulation, and robot.backend is hardware");
  }
  if (!SerialPort::IsSupportedBaud(s->robot.baud)) {
    Fail(*s, "robot.baud",
         std::string("expected one of ") + SerialPort::SupportedBauds() + ", got " +
             std::to_string(s->robot.baud));
  }
  if (s->master.source == MasterSource::kRecorded && s->master.recorded_file.empty()) {
    Fail(*s, "master.recorded.file", "expected the trace file for source: recorded");
  }
  if (s->mapping.rotation != MappingRotation::kMatrix) {
    s->mapping.params.R_BD = RotationPreset(s->mapping.rotation == MappingRotation::kIdentity
                                                ? RotationPresetKind::kIdentity
                                                : RotationPresetKind::kTouchToRobot);
  }
  Check(*s, "mapping", s->mapping.params.Validate());
  Check(*s, "filter", s->filter.params.Validate());
  Check(*s, "master.synthetic", s->master.synthetic.Validate());
  Check(*s, "master.operator", s->master.operator_hand.Validate());
  Check(*s, "master.udp", s->master.udp.Validate());
  Check(*s, "command", s->command.profile.Validate());
  if (s->ik.solver == IkSolverKind::kSeiko) {
    SeikoParams seiko = s->ik.seiko;  // the runner gives SEIKO the haptic period
    seiko.dt_s = 1.0 / r.haptic_hz;
    Check(*s, "ik.seiko", seiko.Validate());
    Check(*s, "ik.seiko", s->ik.seiko_contact.Validate());
  }
  // the coupling renders through the mapping's rotation and force scale
  s->haptics.coupling.R_BD = s->mapping.params.R_BD;
  s->haptics.coupling.force_scale = s->mapping.params.force_scale;
  Check(*s, "haptics", s->haptics.coupling.Validate());
  // the simulated stylus, the mouse and a UDP peer render at most HapticDeviceSpec's force and
  // clamp the rest (app/sources/simulated_stylus.cc), so a higher cap would log and report forces
  // no device renders (core/haptics/virtual_coupling.h: keep max_force_n at or below it); the
  // Touch reports its own limit when it opens (app/hardware/touch_device.cc) and clamps to it
  const double device_max_n = HapticDeviceSpec{}.max_force_n;
  if (s->master.source != MasterSource::kTouch && s->haptics.coupling.max_force_n > device_max_n) {
    Fail(*s, "haptics.max_force_n",
         "expected at most the device's peak force, " + FormatNumber(device_max_n) + " N, got " +
             FormatNumber(s->haptics.coupling.max_force_n));
  }
  s->haptics.passivity.max_force_n = s->haptics.coupling.max_force_n;
  Check(*s, "haptics.passivity", s->haptics.passivity.Validate());
  if (s->render.width % 2 != 0 || s->render.height % 2 != 0) {
    Fail(*s, s->render.width % 2 != 0 ? "render.width" : "render.height",
         "expected an even number (the video is yuv420p)");
  }
  Check(*s, "world", s->world.Validate());
  if (std::isfinite(s->duration_s) && s->duration_s * r.haptic_hz > 1e8) {
    Fail(*s, "duration_s", "too many ticks (duration_s × haptic_hz > 1e8)");
  }
}

// expect: {metric: {min: x, max: y}, ...}. A metric's dotted name may also be written as nested
// groups ({feedback: {max_force_n: {max: 3.3}}}), which is what --set expect.a.b.max=… makes.
void ReadExpectationEntries(const YAML::Node& node, const std::string& prefix,
                            const std::string& file, const std::vector<Override>& overridden,
                            Scenario* s) {
  YamlReader outer(node, file, prefix, overridden);  // checks it is a map
  for (const auto& item : node) {
    const std::string key = item.first.as<std::string>();
    const std::string metric = prefix == "expect" ? key : prefix.substr(7) + "." + key;
    const YAML::Node& bounds_node = item.second;
    const auto& known = KnownMetrics();
    const bool is_metric = std::find(known.begin(), known.end(), metric) != known.end();
    // a known figure's map holds its bounds (so a misspelt bound is named as one)
    const bool leaf =
        bounds_node.IsMap() && (is_metric || bounds_node["min"] || bounds_node["max"]);
    if (!leaf && bounds_node.IsMap()) {
      ReadExpectationEntries(bounds_node, prefix + "." + key, file, overridden, s);
      continue;
    }
    if (!is_metric) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      outer.Fail(key.c_str(), "unknown summary figure (expected one of: " + list + ")");
    }
    YamlReader bounds(bounds_node, file, prefix + "." + key, overridden);
    // the same figure written twice, dotted and as groups: a --set of a bound (expect.a.b.max=1
    // makes groups) changes the file's entry; the file itself must name each figure once
    const auto same = std::find_if(s->expect.begin(), s->expect.end(),
                                   [&](const Expectation& x) { return x.metric == metric; });
    if (same != s->expect.end() && !bounds.Origin("min").overridden &&
        !bounds.Origin("max").overridden) {
      outer.Fail(key.c_str(), "the figure " + metric +
                                  " is given twice (once as a dotted name, once as groups); "
                                  "expected each figure once");
    }
    Expectation e = same != s->expect.end() ? *same : Expectation{metric};
    bounds.Number("min", &e.min);
    bounds.Number("max", &e.max);
    bounds.RejectUnknownKeys();
    if (e.min > e.max) outer.Fail(key.c_str(), "min is above max");
    if (same != s->expect.end()) {
      *same = e;
    } else {
      s->expect.push_back(e);
    }
  }
}

void ReadExpectations(const YAML::Node& root, const std::string& file,
                      const std::vector<Override>& overridden, Scenario* s) {
  const YAML::Node& map = root;
  if (!map.IsMap() || !map["expect"]) return;
  ReadExpectationEntries(map["expect"], "expect", file, overridden, s);
}

// variants: [{name: n, set: ["key=value", ...]}, ...]. `where` receives, per variant and entry,
// what a message about that entry starts with ("file:9:12: variant 'slow': ").
void ReadVariants(const YAML::Node& root, const std::string& file, Scenario* s,
                  std::vector<std::vector<std::string>>* where) {
  const YAML::Node& map = root;
  if (!map.IsMap() || !map["variants"]) return;
  const YAML::Node list = map["variants"];
  YamlReader top(map, file, "");
  if (!list.IsSequence()) top.Fail("variants", "expected a list of {name, set}");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string prefix = "variants[" + std::to_string(i) + "]";
    YamlReader entry(list[i], file, prefix);
    Variant v;
    entry.String("name", &v.name);
    if (v.name.empty() || v.name.find_first_of("./ ") != std::string::npos) {
      entry.Fail("name", "expected a plain name (no dots, slashes or spaces)");
    }
    for (std::size_t k = 0; k < s->variants.size(); ++k) {
      if (s->variants[k].name == v.name) {
        entry.Fail("name", "expected a name of its own, variants[" + std::to_string(k) +
                               "] is already called '" + v.name + "'");
      }
    }
    const YAML::Node& e = list[i];
    if (!e["set"] || !e["set"].IsSequence()) entry.Fail("set", "expected a list of key=value");
    std::vector<std::string> entry_where;
    for (const auto& item : e["set"]) {
      if (!item.IsScalar()) entry.Fail("set", "expected a list of key=value strings");
      v.set.push_back(item.Scalar());
      const YAML::Mark mark = item.Mark();
      entry_where.push_back(file + ":" + std::to_string(mark.line + 1) + ":" +
                            std::to_string(mark.column + 1) + ": variant '" + v.name + "': ");
    }
    entry.Skip("set");
    entry.RejectUnknownKeys();
    s->variants.push_back(v);
    where->push_back(entry_where);
  }
}

// The top-level keys a variant may not set: they describe the whole file, not one run.
bool VariantMayNotSet(const std::string& key) {
  for (const char* k : {"name", "expect", "variants"}) {
    if (key == k || key.rfind(std::string(k) + ".", 0) == 0) return true;
  }
  return false;
}

// Reads `text` (the contents of `path`) with `overrides` applied, into a checked Scenario; the
// expectations and variants are left to the caller.
Scenario ReadScenario(const std::string& path, const std::string& text,
                      const std::vector<std::pair<std::string, std::string>>& overrides,
                      YAML::Node* root_out) {
  YAML::Node root = ParseYaml(text, path);
  if (!root.IsDefined() || root.IsNull()) {
    throw ScenarioError(path +
                        ": the file is empty; expected a map of scenario keys ({} for "
                        "all defaults)");
  }
  std::vector<Override> overridden;
  for (const auto& [assignment, prefix] : overrides) {
    overridden.push_back(ApplyOverride(assignment, &root, prefix));
  }
  Scenario scenario;
  scenario.source_path = path;
  YamlReader reader(root, path, "", overridden, &scenario.origins);
  VisitFields(reader, &scenario);
  reader.Skip("expect");    // read by the caller: its keys are metric names
  reader.Skip("variants");  // read by the caller: a list
  reader.RejectUnknownKeys();
  ReadExpectations(root, path, overridden, &scenario);
  *root_out = root;
  return scenario;
}

}  // namespace

const std::vector<std::string>& KnownMetrics() { return FigureCatalog(); }

namespace {

// Walks the fields like YamlReader, but only collects each file key's dotted name and value.
class FilePathCollector {
 public:
  FilePathCollector(std::map<std::string, std::string>* paths, std::string prefix)
      : paths_(paths), prefix_(std::move(prefix)) {}
  void Number(const char*, double*, Range = Range::Any()) {}
  void NumberOrInfinity(const char*, double*, Range) {}
  void Integer(const char*, int*, int, int) {}
  void Unsigned(const char*, unsigned*) {}
  void Bool(const char*, bool*) {}
  void String(const char*, std::string*) {}
  template <class E>
  void Enum(const char*, E*, const EnumNames<E>&) {}
  void Vector3(const char*, Eigen::Vector3d*, Range = Range::Any()) {}
  void Vector6(const char*, Eigen::Matrix<double, 6, 1>*, Range = Range::Any()) {}
  void Matrix3(const char*, Eigen::Matrix3d*) {}
  void File(const char* key, std::string* value) { (*paths_)[Dotted(key)] = *value; }
  template <class F>
  void Section(const char* key, F visit) {
    FilePathCollector child(paths_, Dotted(key));
    visit(child);
  }

 private:
  std::string Dotted(const char* key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  std::map<std::string, std::string>* paths_;
  std::string prefix_;
};

// A variant's entry "robot.model=other.xml" with the path as the variant resolved it (absolute),
// so that the resolved file means the same from any directory.
std::string AbsolutePaths(const Variant& v, const std::string& assignment) {
  if (!v.scenario) return assignment;
  Scenario copy = *v.scenario;
  std::map<std::string, std::string> paths;
  FilePathCollector collector(&paths, "");
  VisitFields(collector, &copy);
  const std::size_t eq = assignment.find('=');
  const auto it = paths.find(assignment.substr(0, eq));
  if (it == paths.end() || it->second.empty()) return assignment;
  YAML::Emitter quoted;
  quoted << YAML::DoubleQuoted << it->second;
  return it->first + "=" + quoted.c_str();
}

}  // namespace

ScenarioError KeyError(const Scenario& scenario, const std::string& key,
                       const std::string& message) {
  return ScenarioError(PrefixOf(scenario, key) + key + ": " + message);
}

std::string ReadScenarioFile(const std::string& path) {
  std::ifstream in(path);
  std::error_code ec;  // a name too long for the file system cannot be opened either
  if (!in || std::filesystem::is_directory(path, ec)) {
    throw ScenarioError(path + ": cannot open the scenario file");
  }
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  std::vector<SourcedOverride> command_line;
  for (const std::string& o : overrides) command_line.push_back({o, "--set "});
  return LoadScenarioText(path, ReadScenarioFile(path), command_line);
}

Scenario LoadScenarioText(const std::string& path, const std::string& text,
                          const std::vector<SourcedOverride>& sourced) {
  std::vector<std::pair<std::string, std::string>> command_line;
  std::vector<std::string> overrides;
  for (const SourcedOverride& o : sourced) {
    command_line.emplace_back(o.assignment, o.prefix);
    overrides.push_back(o.assignment);
  }

  YAML::Node root;
  Scenario scenario = ReadScenario(path, text, command_line, &root);
  scenario.overrides = overrides;
  std::vector<std::vector<std::string>> where;
  ReadVariants(root, path, &scenario, &where);
  CheckScenario(&scenario);

  // each variant is the main run with its entries on top, checked in full before anything runs
  for (std::size_t i = 0; i < scenario.variants.size(); ++i) {
    Variant& v = scenario.variants[i];
    std::vector<std::pair<std::string, std::string>> all = command_line;
    for (std::size_t k = 0; k < v.set.size(); ++k) {
      const std::string key = v.set[k].substr(0, v.set[k].find('='));
      if (VariantMayNotSet(key)) {
        throw ScenarioError(where[i][k] + key +
                            ": a variant may not set this (it belongs to the whole file)");
      }
      all.emplace_back(v.set[k], where[i][k]);
    }
    YAML::Node variant_root;
    Scenario changed;
    try {
      changed = ReadScenario(path, text, all, &variant_root);
      CheckScenario(&changed);
    } catch (const ScenarioError& e) {
      // a message about a key the variant did not set still says which variant failed
      const std::string what = e.what();
      if (what.find("variant '" + v.name + "'") != std::string::npos) throw;
      throw ScenarioError(what + " (in variant '" + v.name + "')");
    }
    changed.overrides = overrides;
    changed.overrides.insert(changed.overrides.end(), v.set.begin(), v.set.end());
    // a simulated scenario must never re-run itself on the real arm (nor swap its stylus)
    if (changed.robot.backend != scenario.robot.backend) {
      Fail(changed, "robot.backend",
           std::string("a variant may not change the backend (the main run's is ") +
               EnumName(scenario.robot.backend, kBackendNames) + ")");
    }
    if (changed.master.source != scenario.master.source) {
      Fail(changed, "master.source",
           std::string("a variant may not change the stylus source (the main run's is ") +
               EnumName(scenario.master.source, kSourceNames) + ")");
    }
    changed.expect.clear();
    v.scenario = std::make_shared<const Scenario>(std::move(changed));
  }
  return scenario;
}

std::string ResolvedYaml(const Scenario& scenario) {
  Scenario s = scenario;  // the visitors take non-const pointers
  YAML::Emitter out;
  out << YAML::BeginMap;
  YamlWriter writer(&out);
  VisitFields(writer, &s);
  out << YAML::Key << "expect" << YAML::Value << YAML::BeginMap;
  for (Expectation& e : s.expect) {
    writer.Section(e.metric.c_str(), [&](YamlWriter& w) {
      w.Number("min", &e.min);
      w.Number("max", &e.max);
    });
  }
  out << YAML::EndMap;
  out << YAML::Key << "variants" << YAML::Value << YAML::BeginSeq;
  for (const Variant& v : s.variants) {
    out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << v.name << YAML::Key << "set"
        << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const std::string& o : v.set) out << YAML::DoubleQuoted << AbsolutePaths(v, o);
    out << YAML::EndSeq << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace teleop::app
