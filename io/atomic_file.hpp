#pragma once

#include <filesystem>
#include <string>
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

/// One output, checked before a command's work and written after it, in two
/// phases so that several outputs are written all or (regular files) none:
///  - the constructor checks, writing nothing: the target is not a directory
///    (nor a socket or block device); its nearest existing ancestor directory
///    is a directory in which a file can be created (probed with an unnamed
///    O_TMPFILE file, which leaves nothing; else access(2)); a stream ("-",
///    /dev/stdout, /dev/fd/N), device or FIFO is opened now, without blocking
///    (a FIFO with no reader is an error, never a hang) and kept open, and a
///    zero-byte write probes it (/dev/full fails here);
///  - Stage(content) writes a regular file's content to its temporary
///    (directories created first), where no reader sees it;
///  - Commit() writes a stream, device or FIFO, or renames the temporary over
///    the target, as WriteFileAtomically does.
/// Destroying an uncommitted output removes its temporary. Every failure
/// throws std::runtime_error naming the path and the reason.
class PendingOutput {
 public:
  /// `create_directories`: a missing directory of the target is created at
  /// Stage (else it is an error here, as in WriteFileAtomically).
  explicit PendingOutput(const std::filesystem::path& path, bool sync = false, bool create_directories = true);
  ~PendingOutput();
  PendingOutput(PendingOutput&& other) noexcept;
  PendingOutput& operator=(PendingOutput&&) = delete;
  PendingOutput(const PendingOutput&) = delete;
  PendingOutput& operator=(const PendingOutput&) = delete;

  /// True for a stream, device or FIFO (written in place at Commit).
  bool in_place() const { return in_place_; }
  void Stage(std::string_view content);
  void Commit();

 private:
  std::filesystem::path path_;    ///< as given (messages)
  std::filesystem::path target_;  ///< the file replaced (a symlink's target)
  bool sync_ = false;
  bool create_directories_ = true;
  bool in_place_ = false;
  bool own_fd_ = false;           ///< fd_ was opened here (not a standard stream)
  int fd_ = -1;                   ///< in place: the open target; else the staged temporary
  std::filesystem::path temp_;    ///< a named temporary (empty: unnamed or none)
  std::string content_;           ///< what Stage was given
  bool staged_ = false, committed_ = false;
};

/// Removes the named temporaries of `path` (as above) whose process is no
/// longer running; returns how many. Best effort: errors are ignored.
int RemoveStaleTemporaries(const std::filesystem::path& path);

}  // namespace stepsynth
