// An MJCF text compiled by MuJoCo (2.2.2, linked as a library): owns the
// immutable mjModel and one mjData made from it, as MuJoCo separates them.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include <mujoco/mujoco.h>

namespace stepsynth::mujoco {

class MujocoModel {
 public:
  /// Compiles `mjcf` (an MJCF document) through MuJoCo's virtual file system.
  /// Throws std::runtime_error with MuJoCo's error buffer if it is rejected.
  static MujocoModel FromXml(std::string_view mjcf);

  const mjModel* model() const { return model_.get(); }
  mjData* data() const { return data_.get(); }

  /// Resets the data to the keyframe `name` (throws if there is none) and
  /// runs mj_forward, so positions, contacts and efc_* are current.
  void ResetToKey(const char* name) const;
  /// Id of a named object (mjOBJ_*); throws std::runtime_error naming it if absent.
  int Id(mjtObj type, const char* name) const;
  /// Warnings MuJoCo counted in the data (mjWARN_*), summed; 0 for a clean run.
  int WarningCount() const;
  /// The warnings with their counts as one line ("" if none).
  std::string WarningSummary() const;

 private:
  struct ModelDeleter { void operator()(mjModel* m) const { mj_deleteModel(m); } };
  struct DataDeleter { void operator()(mjData* d) const { mj_deleteData(d); } };
  std::unique_ptr<mjModel, ModelDeleter> model_;
  std::unique_ptr<mjData, DataDeleter> data_;
};

}  // namespace stepsynth::mujoco
