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

/// Loads and compiles an MJCF file. Throws MujocoLoadError.
MjModelPtr LoadMjcf(const std::string& path);

/// A fresh mjData for `model`. Throws std::bad_alloc if MuJoCo cannot allocate it.
MjDataPtr MakeData(const mjModel& model);

/// Id of a named object of type `type` (mjOBJ_BODY, mjOBJ_SITE, ...); throws MujocoLoadError
/// naming `what` if the model has none.
int RequireId(const mjModel& model, mjtObj type, const std::string& name, const char* what);

}  // namespace teleop::app
