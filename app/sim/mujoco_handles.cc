#include "app/sim/mujoco_handles.h"

#include <fstream>
#include <new>

namespace teleop::app {

MjModelPtr LoadMjcf(const std::string& path) {
  if (!std::ifstream(path)) throw MujocoLoadError(path + ": cannot open the MJCF file");
  char error[1000] = "";
  MjModelPtr model(mj_loadXML(path.c_str(), nullptr, error, sizeof(error)));
  if (!model) throw MujocoLoadError(path + ": " + error);
  return model;
}

MjDataPtr MakeData(const mjModel& model) {
  MjDataPtr data(mj_makeData(&model));
  if (!data) throw std::bad_alloc();
  return data;
}

int RequireId(const mjModel& model, mjtObj type, const std::string& name, const char* what) {
  const int id = mj_name2id(&model, type, name.c_str());
  if (id < 0) throw MujocoLoadError(std::string("model has no ") + what + " named '" + name + "'");
  return id;
}

}  // namespace teleop::app
