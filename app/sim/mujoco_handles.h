#pragma once
/// RAII ownership of MuJoCo's C handles, and the one place models are loaded from MJCF.

#include <mujoco/mujoco.h>

#include <memory>
#include <stdexcept>
#include <string>

#include "app/teleop_error.h"

namespace teleop::app {

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

/// An MJCF that MuJoCo refuses; the message names the file and carries MuJoCo's own text.
class MujocoLoadError : public BadInputError {
 public:
  using BadInputError::BadInputError;
};

/// What of an MJCF file to compile.
enum class MjcfParts {
  kAll,
  /// Without the purely visual geoms (MuJoCo's compiler option discardvisual: every geom with
  /// contype = conaffinity = 0). The bodies, joints, actuators, sites, cameras and lights, and so
  /// qpos, ctrl and every id but the geoms', are those of kAll. MuJoCo 2.2's collision pass
  /// visits every geom each step, whether it can collide or not: the arm's eleven visual meshes
  /// would make each mj_step about a quarter slower.
  kPhysics,
};

/// Loads and compiles an MJCF file (kPhysics: through a wrapper model in memory, beside the file,
/// that includes it with discardvisual set). Throws MujocoLoadError.
MjModelPtr LoadMjcf(const std::string& path, MjcfParts parts = MjcfParts::kAll);

/// A fresh mjData for `model`. Throws std::bad_alloc if MuJoCo cannot allocate it.
MjDataPtr MakeData(const mjModel& model);

/// Id of a named object of type `type` (mjOBJ_BODY, mjOBJ_SITE, ...); throws MujocoLoadError
/// naming `what` if the model has none.
int RequireId(const mjModel& model, mjtObj type, const std::string& name, const char* what);

}  // namespace teleop::app
