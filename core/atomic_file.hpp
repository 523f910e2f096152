#pragma once

#include <filesystem>
#include <string_view>

namespace stepsynth {

/// Writes `content` to `path` through a temporary file in the same directory
/// and a rename, so readers see the old file or the whole new one, never a
/// half-written one. Throws std::runtime_error naming the path on failure.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view content);

}  // namespace stepsynth
