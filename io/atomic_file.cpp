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

/// A device or FIFO that exists: written in place through a new descriptor.
void WriteInPlace(const fs::path& path, std::string_view content, bool sync) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) Fail(path, "opening", errno);
  try {
    WriteAll(fd, content, path);
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (sync) ::fsync(fd);  // EINVAL on a pipe or device: nothing to make durable
  if (::close(fd) != 0) Fail(path, "closing", errno);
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

/// The temporary-and-rename write of a regular (or new) file. Returns false
/// (nothing left behind) if an unnamed temporary could not be linked in.
bool TryReplace(const fs::path& target, std::string_view content, bool sync, bool unnamed) {
  fs::path temp;
  int fd = OpenTemporary(target, unnamed, &temp);
  auto abandon = [&](std::string_view what, int err) {
    if (fd >= 0) ::close(fd);
    if (!temp.empty()) ::unlink(temp.c_str());
    Fail(target, what, err);
  };
  try {
    WriteAll(fd, content, target);
  } catch (...) {
    ::close(fd);
    if (!temp.empty()) ::unlink(temp.c_str());
    throw;
  }
  if (sync && ::fsync(fd) != 0) abandon("fsync", errno);
  if (temp.empty() && !LinkUnnamed(fd, target, &temp)) {
    temp.clear();
    ::close(fd);
    return false;
  }
  const int closed = ::close(fd);
  fd = -1;
  if (closed != 0) abandon("closing", errno);
  if (::rename(temp.c_str(), target.c_str()) != 0) abandon("renaming the temporary file", errno);
  if (sync) SyncDirectory(target);  // makes the rename itself durable
  return true;
}

void ReplaceAtomically(const fs::path& target, std::string_view content, bool sync) {
  RemoveStaleTemporaries(target);
  if (!TryReplace(target, content, sync, /*unnamed=*/true)) {
    TryReplace(target, content, sync, /*unnamed=*/false);
  }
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
  if (const std::optional<int> fd = StreamDescriptor(path)) {
    WriteAll(*fd, content, path);
    return;
  }
  if (path.filename().empty()) Fail(path, "no file name", EINVAL);
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (errno != ENOENT) Fail(path, "stat", errno);
    ReplaceAtomically(path, content, sync);  // new file (or a dangling link: replaced)
    return;
  }
  if (S_ISDIR(st.st_mode)) Fail(path, "it is a directory", EISDIR);
  if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) {
    WriteInPlace(path, content, sync);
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
  ReplaceAtomically(ec ? path : resolved, content, sync);
}

void WriteFileAtomically(const fs::path& path, std::string_view content) {
  WriteFileAtomically(path, content, /*sync=*/false);
}

}  // namespace stepsynth
