#pragma once
/// The deep check of a loaded scenario: every file `teleop run` reads besides the scenario itself,
/// read the way the run reads it, before anything is simulated or written. `teleop validate` runs
/// it; a run calls it first.
///
/// For the scenario and then for each of its variants (Variant::scenario):
///   robot.urdf            loads as the six-joint chain (LoadUrdfChain)
///   robot.q_initial       within that chain's joint limits (simulation only: the real arm starts
///                         where it is)
///   robot.model           compiles (LoadMjcf) and has what the run looks up: each arm joint of
///                         the URDF with its actuator (the servo model, on hardware too); in
///                         simulation the end-effector site, the base and the contact body; when
///                         rendering, the named camera and an off-screen buffer of render.width ×
///                         render.height
///   master.recorded.file  (source: recorded) reads as a stylus trace, every bad row named with its
///                         line (RecordedTrace)
/// Each file is read once per call, however many variants name it.

#include <memory>

#include "app/scenario/scenario.h"

namespace teleop::app {

/// Throws ScenarioError "<where the key was set>: <key>: what was expected" (KeyError), with the
/// file's own message (MuJoCo's, the URDF parser's, the trace's lines) after it. A problem that
/// only a variant has names the variant. `render` also checks the camera and frame size when
/// render.enabled is off (the command line's --render).
void CheckScenarioInputs(const Scenario& scenario, bool render = false);

/// CheckScenarioInputs over many scenarios (a study's runs): each file is read once over all
/// calls of one checker, not once per call. The files must not change while it lives.
class ScenarioInputsChecker {
 public:
  ScenarioInputsChecker();
  ~ScenarioInputsChecker();
  ScenarioInputsChecker(const ScenarioInputsChecker&) = delete;
  ScenarioInputsChecker& operator=(const ScenarioInputsChecker&) = delete;
  /// As CheckScenarioInputs(scenario, render).
  void Check(const Scenario& scenario, bool render = false);

 private:
  class Files;
  std::unique_ptr<Files> files_;
};

}  // namespace teleop::app
