#include "core/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace stepsynth {
namespace {

/// ".<name>.<pid>.<counter>.<random>.tmp": unique within the process (counter)
/// and across processes (pid, random).
std::filesystem::path TempPathFor(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  thread_local std::mt19937_64 rng{std::random_device{}()};
  const std::string name = fmt::format(".{}.{}.{}.{:08x}.tmp", path.filename().string(),
                                       static_cast<long>(::getpid()), counter.fetch_add(1),
                                       static_cast<unsigned>(rng() & 0xffffffffu));
  return path.parent_path() / name;
}

[[noreturn]] void Fail(const std::filesystem::path& path, std::string_view what, int err) {
  throw std::runtime_error(
      fmt::format("{}: cannot write the file ({}: {})", path.string(), what, std::strerror(err)));
}

}  // namespace

void WriteFileAtomically(const std::filesystem::path& path, std::string_view content,
                         bool sync) {
  if (path.filename().empty()) Fail(path, "no file name", EINVAL);
  std::filesystem::path temp;
  int fd = -1;
  for (int attempt = 0; attempt < 16 && fd < 0; ++attempt) {
    temp = TempPathFor(path);
    fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) Fail(path, "creating a temporary file", errno);
  }
  if (fd < 0) Fail(path, "creating a temporary file", EEXIST);

  auto abandon = [&](std::string_view what) {
    const int err = errno;
    if (fd >= 0) ::close(fd);
    ::unlink(temp.c_str());
    Fail(path, what, err);
  };
  const char* p = content.data();
  size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      abandon("writing");
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  if (sync && ::fsync(fd) != 0) abandon("fsync");
  const int closed = ::close(fd);
  fd = -1;
  if (closed != 0) abandon("closing");
  if (::rename(temp.c_str(), path.c_str()) != 0) abandon("renaming the temporary file");
  if (sync) {
    // Make the rename itself durable.
    const std::filesystem::path dir = path.parent_path().empty() ? "." : path.parent_path();
    const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
      ::fsync(dfd);
      ::close(dfd);
    }
  }
}

void WriteFileAtomically(const std::filesystem::path& path, std::string_view content) {
  WriteFileAtomically(path, content, /*sync=*/false);
}

}  // namespace stepsynth
