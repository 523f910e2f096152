#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <system_error>

#include <fmt/format.h>

namespace stepsynth {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void Fail(const fs::path& path, std::string_view what, int err) {
  throw std::runtime_error(
      fmt::format("{}: cannot write the file ({}: {})", path.string(), what, std::strerror(err)));
}

/// ".<name>." : the start of every temporary's name for `path`.
std::string TempPrefix(const fs::path& path) { return fmt::format(".{}.", path.filename().string()); }

/// ".<name>.<pid>.<counter>.<random>.tmp": unique within the process (counter)
/// and across processes (pid, random); the pid tells a stale one (see
/// RemoveStaleTemporaries).
fs::path TempPathFor(const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  thread_local std::mt19937_64 rng{std::random_device{}()};
  const std::string name =
      fmt::format("{}{}.{}.{:08x}.tmp", TempPrefix(path), static_cast<long>(::getpid()),
                  counter.fetch_add(1), static_cast<unsigned>(rng() & 0xffffffffu));
  return path.parent_path() / name;
}

/// The pid in a temporary's name for `path`, if `name` is one.
std::optional<long> TempOwnerPid(const fs::path& path, std::string_view name) {
  const std::string prefix = TempPrefix(path);
  if (!name.starts_with(prefix) || !name.ends_with(".tmp")) return std::nullopt;
  std::string_view rest = name.substr(prefix.size(), name.size() - prefix.size() - 4);
  // rest = "<pid>.<counter>.<random>"
  const std::size_t dot1 = rest.find('.');
  const std::size_t dot2 = dot1 == std::string_view::npos ? dot1 : rest.find('.', dot1 + 1);
  if (dot2 == std::string_view::npos || rest.find('.', dot2 + 1) != std::string_view::npos) {
    return std::nullopt;
  }
  long pid = 0;
  const auto [end, ec] = std::from_chars(rest.data(), rest.data() + dot1, pid);
  if (ec != std::errc() || end != rest.data() + dot1 || pid <= 0) return std::nullopt;
  return pid;
}

void WriteAll(int fd, std::string_view content, const fs::path& path) {
  const char* p = content.data();
  size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      Fail(path, "writing", errno);
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
}

/// The file descriptor a path names directly: "-" and /dev/stdout are 1,
/// /dev/stderr is 2, /dev/fd/N and /proc/self/fd/N are N. Writing to the
/// descriptor (rather than reopening the path) keeps the shell's redirection
/// and its file offset.
std::optional<int> StreamDescriptor(const fs::path& path) {
  const std::string s = path.string();
  if (s == "-" || s == "/dev/stdout") return 1;
  if (s == "/dev/stderr") return 2;
  for (std::string_view dir : {"/dev/fd/", "/proc/self/fd/"}) {
    if (!s.starts_with(dir)) continue;
    int fd = -1;
    const char* first = s.data() + dir.size();
    const auto [end, ec] = std::from_chars(first, s.data() + s.size(), fd);
    if (ec == std::errc() && end == s.data() + s.size() && fd >= 0) return fd;
  }
  return std::nullopt;
}

/// Opens an existing device or FIFO for writing without blocking: a FIFO
/// with no reader fails (ENXIO) instead of waiting for one. The descriptor is
/// then made blocking again, so that a slow reader is waited for.
int OpenInPlace(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    if (errno == ENXIO) {
      throw std::runtime_error(fmt::format(
          "{}: cannot write the file (it is a FIFO with no reader: start the reader first)", path.string()));
    }
    Fail(path, "opening", errno);
  }
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  return fd;
}

/// A zero-byte write: what the target says to a write (ENOSPC for
/// /dev/full, EBADF for a closed stream), without writing anything.
void ProbeWrite(int fd, const fs::path& path) {
  if (::write(fd, "", 0) < 0) Fail(path, "writing", errno);
}

/// Whether a file can be created in the existing directory `dir`: an unnamed
/// O_TMPFILE file is created and closed (nothing is left); where the file
/// system has no O_TMPFILE, a named temporary is created and removed.
void ProbeDirectory(const fs::path& dir, const fs::path& path) {
#ifdef O_TMPFILE
  const int fd = ::open(dir.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0600);
  if (fd >= 0) {
    ::close(fd);
    return;
  }
  if (errno != EOPNOTSUPP && errno != EISDIR && errno != EINVAL) Fail(path, "creating a file in its directory", errno);
#endif
  const fs::path probe = TempPathFor(dir / path.filename());
  const int named = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (named < 0) Fail(path, "creating a file in its directory", errno);
  ::close(named);
  ::unlink(probe.c_str());
}

/// The directory checks of a regular (or new) target: the nearest existing
/// ancestor of its directory must be a directory one can create files in.
void CheckDirectoryOf(const fs::path& target, const fs::path& path, bool create_directories) {
  fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  for (;;) {
    struct stat st {};
    if (::stat(dir.c_str(), &st) == 0) {
      if (!S_ISDIR(st.st_mode)) {
        throw std::runtime_error(fmt::format("{}: cannot write the file ({} is not a directory)", path.string(),
                                             dir.string()));
      }
      ProbeDirectory(dir, path);
      return;
    }
    if (errno != ENOENT && errno != ENOTDIR) Fail(path, fmt::format("stat {}", dir.string()), errno);
    if (!create_directories) Fail(path, fmt::format("its directory {} does not exist", dir.string()), errno);
    if (!dir.has_parent_path() || dir.parent_path() == dir) {
      // A relative directory's last ancestor is the working directory ("new/"
      // of "new/frontier.svg" has no parent path of its own).
      if (dir.is_relative() && dir != ".") {
        dir = ".";
        continue;
      }
      Fail(path, "no existing directory above it", ENOENT);
    }
    dir = dir.parent_path();
  }
}

void SyncDirectory(const fs::path& target) {
  const fs::path dir = target.parent_path().empty() ? "." : target.parent_path();
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

/// Gives the open temporary `fd` a name in the target's directory: an
/// O_TMPFILE file through linkat; a named one already has `temp`.
/// Returns false if an unnamed file cannot be linked (no /proc, no privilege).
bool LinkUnnamed(int fd, const fs::path& target, fs::path* temp) {
  const std::string proc = fmt::format("/proc/self/fd/{}", fd);
  for (int attempt = 0; attempt < 16; ++attempt) {
    *temp = TempPathFor(target);
    if (::linkat(AT_FDCWD, proc.c_str(), AT_FDCWD, temp->c_str(), AT_SYMLINK_FOLLOW) == 0) {
      return true;
    }
    if (errno == EEXIST) continue;
    // Without /proc, AT_EMPTY_PATH links the descriptor itself (needs
    // CAP_DAC_READ_SEARCH).
    if (::linkat(fd, "", AT_FDCWD, temp->c_str(), AT_EMPTY_PATH) == 0) return true;
    return false;
  }
  return false;
}

/// Opens a temporary in the target's directory: unnamed (O_TMPFILE) if
/// `unnamed` and the kernel and file system allow it (`*temp` left empty),
/// else named (`*temp` set).
int OpenTemporary(const fs::path& target, bool unnamed, fs::path* temp) {
  temp->clear();
#ifdef O_TMPFILE
  if (unnamed) {
    const fs::path dir = target.parent_path().empty() ? "." : target.parent_path();
    const int fd = ::open(dir.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666);
    if (fd >= 0) return fd;
  }
#else
  (void)unnamed;
#endif
  for (int attempt = 0; attempt < 16; ++attempt) {
    *temp = TempPathFor(target);
    const int fd = ::open(temp->c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) return fd;
    if (errno != EEXIST) Fail(target, "creating a temporary file", errno);
  }
  Fail(target, "creating a temporary file", EEXIST);
}

}  // namespace

bool IsStandardOutputPath(const fs::path& path) { return path.string() == "-"; }

int RemoveStaleTemporaries(const fs::path& path) {
  if (path.filename().empty()) return 0;
  const fs::path dir = path.parent_path().empty() ? "." : path.parent_path();
  std::error_code ec;
  int removed = 0;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const std::optional<long> pid = TempOwnerPid(path, name);
    if (!pid || *pid == static_cast<long>(::getpid())) continue;
    // ESRCH: no such process, so nobody will rename it. EPERM means it runs.
    if (::kill(static_cast<pid_t>(*pid), 0) == 0 || errno != ESRCH) continue;
    if (::unlink(it->path().c_str()) == 0) ++removed;
  }
  return removed;
}

void WriteFileAtomically(const fs::path& path, std::string_view content, bool sync) {
  PendingOutput out(path, sync, /*create_directories=*/false);
  out.Stage(content);
  out.Commit();
}

PendingOutput::PendingOutput(const fs::path& path, bool sync, bool create_directories)
    : path_(path), target_(path), sync_(sync), create_directories_(create_directories) {
  if (const std::optional<int> fd = StreamDescriptor(path)) {
    in_place_ = true;
    fd_ = *fd;
    ProbeWrite(fd_, path);
    return;
  }
  if (path.filename().empty()) Fail(path, "no file name", EINVAL);
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    // ENOTDIR: a parent is a file, which CheckDirectoryOf names.
    if (errno != ENOENT && errno != ENOTDIR) Fail(path, "stat", errno);
    CheckDirectoryOf(path, path, create_directories_);  // a new file (or a dangling link: replaced)
    return;
  }
  if (S_ISDIR(st.st_mode)) Fail(path, "it is a directory", EISDIR);
  if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) {
    in_place_ = true;
    own_fd_ = true;
    fd_ = OpenInPlace(path);
    try {
      ProbeWrite(fd_, path);
    } catch (...) {
      ::close(fd_);
      throw;
    }
    return;
  }
  if (!S_ISREG(st.st_mode)) {
    throw std::runtime_error(fmt::format(
        "{}: cannot write the file (it exists and is neither a regular file, a character "
        "device nor a FIFO)",
        path.string()));
  }
  // A symlink to a regular file: replace its target and keep the link.
  std::error_code ec;
  const fs::path resolved = fs::canonical(path, ec);
  if (!ec) target_ = resolved;
  CheckDirectoryOf(target_, path, create_directories_);
}

PendingOutput::PendingOutput(PendingOutput&& other) noexcept
    : path_(std::move(other.path_)),
      target_(std::move(other.target_)),
      sync_(other.sync_),
      create_directories_(other.create_directories_),
      in_place_(other.in_place_),
      own_fd_(other.own_fd_),
      fd_(other.fd_),
      temp_(std::move(other.temp_)),
      content_(std::move(other.content_)),
      staged_(other.staged_),
      committed_(other.committed_) {
  other.fd_ = -1;
  other.own_fd_ = false;
  other.in_place_ = false;
  other.temp_.clear();
}

PendingOutput::~PendingOutput() {
  if (in_place_) {
    if (own_fd_ && fd_ >= 0) ::close(fd_);
    return;
  }
  if (fd_ >= 0) ::close(fd_);
  if (!committed_ && !temp_.empty()) ::unlink(temp_.c_str());
}

void PendingOutput::Stage(std::string_view content) {
  if (staged_) throw std::logic_error("PendingOutput::Stage called twice");
  staged_ = true;
  content_.assign(content);
  if (in_place_) return;
  const fs::path parent = target_.parent_path();
  if (create_directories_ && !parent.empty()) {
    std::error_code ec;
    fs::create_directories(parent, ec);
    if (ec) Fail(path_, fmt::format("creating the directory {}", parent.string()), ec.value());
  }
  RemoveStaleTemporaries(target_);
  fd_ = OpenTemporary(target_, /*unnamed=*/true, &temp_);
  WriteAll(fd_, content_, path_);
  if (sync_ && ::fsync(fd_) != 0) Fail(path_, "fsync", errno);
}

void PendingOutput::Commit() {
  if (!staged_ || committed_) throw std::logic_error("PendingOutput::Commit: not staged, or committed twice");
  if (in_place_) {
    WriteAll(fd_, content_, path_);
    if (sync_) ::fsync(fd_);  // EINVAL on a pipe or device: nothing to make durable
    if (own_fd_) {
      const int closed = ::close(fd_);
      fd_ = -1;
      if (closed != 0) Fail(path_, "closing", errno);
    }
    committed_ = true;
    return;
  }
  if (temp_.empty() && !LinkUnnamed(fd_, target_, &temp_)) {
    // No way to name an unnamed file here: write a named temporary instead.
    temp_.clear();
    ::close(fd_);
    fd_ = OpenTemporary(target_, /*unnamed=*/false, &temp_);
    WriteAll(fd_, content_, path_);
    if (sync_ && ::fsync(fd_) != 0) Fail(path_, "fsync", errno);
  }
  const int closed = ::close(fd_);
  fd_ = -1;
  if (closed != 0) Fail(path_, "closing", errno);
  if (::rename(temp_.c_str(), target_.c_str()) != 0) Fail(path_, "renaming the temporary file", errno);
  committed_ = true;
  temp_.clear();
  if (sync_) SyncDirectory(target_);  // makes the rename itself durable
}

void WriteFileAtomically(const fs::path& path, std::string_view content) {
  WriteFileAtomically(path, content, /*sync=*/false);
}

}  // namespace stepsynth
