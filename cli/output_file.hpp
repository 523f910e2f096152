// Writing one output file of a command (the one WriteOutput of cli/).
#pragma once

#include <filesystem>
#include <string>

#include "core/atomic_file.hpp"

namespace stepsynth::cli {

/// Writes `content` to `path` atomically, creating its directory first.
inline void WriteOutput(const std::string& path, const std::string& content) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  WriteFileAtomically(path, content);
}

}  // namespace stepsynth::cli
