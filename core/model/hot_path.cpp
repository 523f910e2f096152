#include "core/model/hot_path.hpp"

namespace stepsynth {

HotPathOptions& HotPath() {
  static HotPathOptions options;
  return options;
}

}  // namespace stepsynth
