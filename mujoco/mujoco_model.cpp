#include "mujoco/mujoco_model.hpp"

#include <cstring>
#include <mutex>
#include <stdexcept>

#include <fmt/format.h>

namespace stepsynth::mujoco {

namespace {

constexpr const char* kVirtualName = "stepsynth_model.xml";

/// mjVFS is a large fixed-size struct (thousands of file slots): keep it on
/// the heap, and free its files however we leave.
struct VirtualFiles {
  VirtualFiles() : vfs(std::make_unique<mjVFS>()) { mj_defaultVFS(vfs.get()); }
  ~VirtualFiles() { mj_deleteVFS(vfs.get()); }
  VirtualFiles(const VirtualFiles&) = delete;
  VirtualFiles& operator=(const VirtualFiles&) = delete;
  std::unique_ptr<mjVFS> vfs;
};

}  // namespace

MujocoModel MujocoModel::FromXml(std::string_view mjcf) {
  VirtualFiles files;
  const int size = static_cast<int>(mjcf.size());
  if (mj_makeEmptyFileVFS(files.vfs.get(), kVirtualName, size) != 0) {
    throw std::runtime_error("MuJoCo: cannot create the model in its virtual file system");
  }
  const int index = mj_findFileVFS(files.vfs.get(), kVirtualName);
  std::memcpy(files.vfs->filedata[index], mjcf.data(), mjcf.size());

  char error[1000] = "";
  MujocoModel out;
  {
    // MuJoCo 2.2.2 does not document its XML parser and model compiler as
    // thread-safe: one load at a time. The model and data made here are this
    // run's own, so the simulations themselves run in parallel.
    static std::mutex load_mutex;
    std::lock_guard lock(load_mutex);
    out.model_.reset(mj_loadXML(kVirtualName, files.vfs.get(), error, sizeof error));
  }
  if (!out.model_) {
    throw std::runtime_error(fmt::format("MuJoCo rejected the model: {}", error[0] ? error : "unknown error"));
  }
  out.data_.reset(mj_makeData(out.model_.get()));
  if (!out.data_) throw std::runtime_error("MuJoCo: mj_makeData failed");
  return out;
}

void MujocoModel::ResetToKey(const char* name) const {
  mj_resetDataKeyframe(model(), data(), Id(mjOBJ_KEY, name));
  mj_forward(model(), data());
}

int MujocoModel::Id(mjtObj type, const char* name) const {
  const int id = mj_name2id(model(), type, name);
  if (id < 0) throw std::runtime_error(fmt::format("MuJoCo model has no object named '{}'", name));
  return id;
}

int MujocoModel::WarningCount() const {
  int total = 0;
  for (int i = 0; i < mjNWARNING; ++i) total += data()->warning[i].number;
  return total;
}

std::string MujocoModel::WarningSummary() const {
  static const char* const kNames[mjNWARNING] = {"inertia", "contactfull", "cnstrfull", "vgeomfull",
                                                 "badqpos", "badqvel",     "badqacc",   "badctrl"};
  std::string out;
  for (int i = 0; i < mjNWARNING; ++i) {
    const int n = data()->warning[i].number;
    if (n > 0) out += fmt::format("{}{} x{}", out.empty() ? "" : ", ", kNames[i], n);
  }
  return out;
}

}  // namespace stepsynth::mujoco
