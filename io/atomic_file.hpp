#pragma once

#include <filesystem>
#include <string_view>

namespace stepsynth {

/// The path that means standard output for every output option: "-".
bool IsStandardOutputPath(const std::filesystem::path& path);

/// Writes `content` to `path` so that readers see the old file or the whole new
/// one, never a half-written one. Throws std::runtime_error naming the path on
/// failure. No fsync: atomic for readers, not necessarily durable across a
/// power loss. What is written where:
///  - "-": standard output (fd 1), written in place;
///  - an existing target that is not a regular file (a device such as
///    /dev/null, a FIFO, /dev/stdout): opened and written in place, never
///    replaced; a directory is an error;
///  - a symlink to a regular file: its target is replaced (the link stays);
///  - otherwise an unnamed temporary file in the target's directory (Linux
///    O_TMPFILE), linked in and renamed over the target, so that a process
///    killed during the write leaves nothing behind. Where O_TMPFILE is not
///    supported, a named temporary ".<name>.<pid>.<n>.<random>.tmp" is used,
///    and stale ones of the same target (their process gone) are removed.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view content);
/// Same; with `sync`, fsyncs the file before the rename and the directory after.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view content, bool sync);

/// Removes the named temporaries of `path` (as above) whose process is no
/// longer running; returns how many. Best effort: errors are ignored.
int RemoveStaleTemporaries(const std::filesystem::path& path);

}  // namespace stepsynth
