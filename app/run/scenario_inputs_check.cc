#include "app/run/scenario_inputs_check.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <set>
#include <tuple>

#include "app/model/urdf_chain_loader.h"
#include "app/scenario/scenario_loader.h"
#include "app/sim/mujoco_handles.h"
#include "app/sim/mujoco_robot.h"
#include "app/sources/recorded_trace.h"

namespace teleop::app {
namespace {

// "  line\n  line" from a multi-line message, to follow "key: ...:\n"
std::string Indented(const std::string& text) {
  std::string out = "  ";
  for (const char c : text) {
    out += c;
    if (c == '\n') out += "  ";
  }
  return out;
}

std::string Names(const mjModel& m, mjtObj type, int count) {
  std::string names;
  for (int i = 0; i < count; ++i) {
    const char* name = mj_id2name(&m, type, i);
    if (name != nullptr) names += (names.empty() ? "" : ", ") + std::string(name);
  }
  return names.empty() ? "none" : names;
}

// The files of one call, each read once: the variants of a scenario mostly share them.
class InputsChecker {
 public:
  void Check(const Scenario& s, bool render) {
    const SerialChain& chain = Chain(s);
    if (s.robot.backend == RobotBackendKind::kSim) CheckInitialPose(s, chain);
    CheckModel(s, chain, render || s.render.enabled);
    if (s.master.source == MasterSource::kRecorded) CheckTrace(s);
  }

 private:
  const SerialChain& Chain(const Scenario& s) {
    auto it = chains_.find(s.robot.urdf);
    if (it == chains_.end()) {
      try {
        it = chains_.emplace(s.robot.urdf, LoadUrdfChain(s.robot.urdf)).first;
      } catch (const ModelError& e) {
        throw KeyError(s, "robot.urdf", std::string("expected the URDF of the arm: ") + e.what());
      }
    }
    return it->second;
  }

  // as `teleop fk` checks its angles (app/cli/fk_command.cc)
  static void CheckInitialPose(const Scenario& s, const SerialChain& chain) {
    for (int i = 0; i < kNumArmJoints; ++i) {
      const RevoluteJoint& j = chain.joint(i);
      const double q = s.robot.q_initial[i];
      if (q < j.lower_rad || q > j.upper_rad) {
        char message[300];
        std::snprintf(message, sizeof(message),
                      "Q%d (%s) = %g is outside the joint range [%.6f, %.6f] rad of %s", i + 1,
                      j.name.c_str(), q, j.lower_rad, j.upper_rad, s.robot.urdf.c_str());
        throw KeyError(s, "robot.q_initial", message);
      }
    }
  }

  void CheckModel(const Scenario& s, const SerialChain& chain, bool render) {
    auto it = models_.find(s.robot.model);
    if (it == models_.end()) {
      try {
        it = models_.emplace(s.robot.model, LoadMjcf(s.robot.model)).first;
      } catch (const MujocoLoadError& e) {
        throw KeyError(s, "robot.model",
                       std::string("expected an MJCF MuJoCo compiles: ") + e.what());
      }
    }
    const mjModel& m = *it->second;
    const std::string model = "robot.model (" + s.robot.model + ")";
    for (int i = 0; i < kNumArmJoints; ++i) {
      const std::string& name = chain.joint(i).name;
      const int joint = mj_name2id(&m, mjOBJ_JOINT, name.c_str());
      if (joint < 0) {
        throw KeyError(s, "robot.model",
                       "expected a joint named '" + name + "' (as in robot.urdf), found " +
                           Names(m, mjOBJ_JOINT, m.njnt));
      }
      bool actuated = false;
      for (int a = 0; a < m.nu; ++a) {
        actuated =
            actuated || (m.actuator_trntype[a] == mjTRN_JOINT && m.actuator_trnid[2 * a] == joint);
      }
      if (!actuated) {
        throw KeyError(s, "robot.model",
                       "expected an actuator on joint '" + name + "' (the servo model)");
      }
    }
    if (s.robot.backend == RobotBackendKind::kHardware) return;  // only the servo model is read
    const MujocoRobotConfig robot;
    for (const auto& [type, name, what] : {std::tuple{mjOBJ_SITE, robot.ee_site, "a site"},
                                           std::tuple{mjOBJ_BODY, robot.base_body, "a body"},
                                           std::tuple{mjOBJ_BODY, robot.contact_body, "a body"}}) {
      if (mj_name2id(&m, type, name.c_str()) < 0) {
        throw KeyError(s, "robot.model", std::string("expected ") + what + " named '" + name + "'");
      }
    }
    if (!render) return;
    if (s.render.camera_mode == CameraMode::kNamed &&
        mj_name2id(&m, mjOBJ_CAMERA, s.render.camera_name.c_str()) < 0) {
      throw KeyError(s, "render.camera",
                     "expected a camera of " + model + " or free, got '" + s.render.camera_name +
                         "' (cameras: " + Names(m, mjOBJ_CAMERA, m.ncam) + ")");
    }
    const int max_width = m.vis.global.offwidth, max_height = m.vis.global.offheight;
    if (s.render.width > max_width || s.render.height > max_height) {
      throw KeyError(s, s.render.width > max_width ? "render.width" : "render.height",
                     "expected a frame within the off-screen size of " + model + ", " +
                         std::to_string(max_width) + "x" + std::to_string(max_height) +
                         " (<visual><global offwidth offheight>)");
    }
  }

  void CheckTrace(const Scenario& s) {
    if (!traces_.emplace(s.master.recorded_file).second) return;
    try {
      RecordedTrace trace(s.master.recorded_file);
    } catch (const TraceError& e) {
      throw KeyError(s, "master.recorded.file",
                     std::string("expected a stylus trace (app/sources/recorded_trace.h):\n") +
                         Indented(e.what()));
    }
  }

  std::map<std::string, SerialChain> chains_;
  std::map<std::string, MjModelPtr> models_;
  std::set<std::string> traces_;
};

}  // namespace

class ScenarioInputsChecker::Files : public InputsChecker {};

ScenarioInputsChecker::ScenarioInputsChecker() : files_(std::make_unique<Files>()) {}
ScenarioInputsChecker::~ScenarioInputsChecker() = default;

void CheckScenarioInputs(const Scenario& scenario, bool render) {
  ScenarioInputsChecker checker;
  checker.Check(scenario, render);
}

void ScenarioInputsChecker::Check(const Scenario& scenario, bool render) {
  InputsChecker& checker = *files_;
  checker.Check(scenario, render);
  for (const Variant& v : scenario.variants) {
    if (!v.scenario) continue;
    try {
      checker.Check(*v.scenario, render);
    } catch (const ScenarioError& e) {
      const std::string what = e.what();
      if (what.find("variant '" + v.name + "'") != std::string::npos) throw;
      throw ScenarioError(what + " (in variant '" + v.name + "')");
    }
  }
}

}  // namespace teleop::app
