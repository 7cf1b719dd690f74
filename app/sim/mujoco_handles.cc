#include "app/sim/mujoco_handles.h"

#include <cstring>
#include <fstream>
#include <new>

namespace teleop::app {

namespace {

// A model in MuJoCo's virtual file system that includes `path` with discardvisual set, named as
// if it stood beside it (an <include> is found relative to the including file's folder, and
// compiler attributes of several <compiler> elements merge: MuJoCo's XML reference).
class PhysicsWrapper {
 public:
  explicit PhysicsWrapper(const std::string& path) {
    const std::size_t slash = path.rfind('/');
    const std::string folder = slash == std::string::npos ? "" : path.substr(0, slash + 1);
    const std::string file = path.substr(folder.size());
    const std::string text =
        "<mujoco><compiler discardvisual=\"true\"/><include file=\"" + file + "\"/></mujoco>";
    mj_defaultVFS(&vfs_);
    if (mj_makeEmptyFileVFS(&vfs_, kName, static_cast<int>(text.size())) != 0) {
      throw std::bad_alloc();
    }
    std::memcpy(vfs_.filedata[mj_findFileVFS(&vfs_, kName)], text.data(), text.size());
    path_ = folder + kName;
  }
  ~PhysicsWrapper() { mj_deleteVFS(&vfs_); }
  PhysicsWrapper(const PhysicsWrapper&) = delete;
  PhysicsWrapper& operator=(const PhysicsWrapper&) = delete;

  const mjVFS* vfs() const { return &vfs_; }
  const std::string& path() const { return path_; }

 private:
  static constexpr const char* kName = "teleop-physics-parts.xml";
  mjVFS vfs_;
  std::string path_;
};

}  // namespace

MjModelPtr LoadMjcf(const std::string& path, MjcfParts parts) {
  if (!std::ifstream(path)) throw MujocoLoadError(path + ": cannot open the MJCF file");
  char error[1000] = "";
  MjModelPtr model;
  if (parts == MjcfParts::kPhysics) {
    const PhysicsWrapper wrapper(path);
    model.reset(mj_loadXML(wrapper.path().c_str(), wrapper.vfs(), error, sizeof(error)));
    if (model) return model;
    // through the wrapper MuJoCo's XML errors lose their line ("line 0"): the file's own load
    // says where
    const std::string wrapped = error;
    MjModelPtr plain(mj_loadXML(path.c_str(), nullptr, error, sizeof(error)));
    throw MujocoLoadError(path + ": " + (plain ? wrapped : std::string(error)));
  }
  model.reset(mj_loadXML(path.c_str(), nullptr, error, sizeof(error)));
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
