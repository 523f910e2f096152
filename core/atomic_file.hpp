#pragma once

#include <filesystem>
#include <string_view>

namespace stepsynth {

/// Writes `content` to `path` through a temporary file in the same directory
/// and a rename, so readers see the old file or the whole new one, never a
/// half-written one. Throws std::runtime_error naming the path on failure.
/// No fsync: atomic for readers, not necessarily durable across a power loss.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view content);
/// Same; with `sync`, fsyncs the file before the rename and the directory after.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view content, bool sync);

}  // namespace stepsynth
