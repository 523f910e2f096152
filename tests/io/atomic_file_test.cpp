// Atomic file writes: readers see the old file or the whole new one.
#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <thread>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

namespace stepsynth {
namespace {

namespace fs = std::filesystem;

class AtomicFile : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           (std::string("stepsynth_atomic_") + info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(dir_, ec);
  }
  static std::string Read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  /// Number of entries in the directory (to see leftover temporary files).
  size_t Entries() const {
    return static_cast<size_t>(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()));
  }
  fs::path dir_;
};

TEST_F(AtomicFile, WritesTheContent) {
  const fs::path p = dir_ / "result.json";
  WriteFileAtomically(p, "{\"ok\": true}\n");
  EXPECT_EQ(Read(p), "{\"ok\": true}\n");
  EXPECT_EQ(Entries(), 1u);
}

TEST_F(AtomicFile, WritesEmptyAndBinaryContent) {
  WriteFileAtomically(dir_ / "empty", "");
  EXPECT_EQ(Read(dir_ / "empty"), "");
  const std::string binary("a\0b\xff", 4);
  WriteFileAtomically(dir_ / "bin", binary);
  EXPECT_EQ(Read(dir_ / "bin"), binary);
}

TEST_F(AtomicFile, ReplacesAnExistingFile) {
  const fs::path p = dir_ / "out.csv";
  WriteFileAtomically(p, std::string(100000, 'x'));
  WriteFileAtomically(p, "short", /*sync=*/true);
  EXPECT_EQ(Read(p), "short");
  EXPECT_EQ(Entries(), 1u);
}

TEST_F(AtomicFile, MissingDirectoryThrowsNamingThePath) {
  const fs::path p = dir_ / "no" / "such" / "file.txt";
  try {
    WriteFileAtomically(p, "x");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(Entries(), 0u);
}

// `stepsynth plot ... -o new/` from a working directory: the missing
// directories of a relative target are created below it (they were refused:
// "no existing directory above it").
TEST_F(AtomicFile, ARelativeTargetsMissingDirectoriesAreCreatedBelowTheWorkingDirectory) {
  const fs::path cwd = fs::current_path();
  fs::current_path(dir_);
  try {
    PendingOutput out(fs::path("new") / "dir" / "file.txt");
    out.Stage("x");
    out.Commit();
  } catch (...) {
    fs::current_path(cwd);
    throw;
  }
  fs::current_path(cwd);
  EXPECT_EQ(Read(dir_ / "new" / "dir" / "file.txt"), "x");
}

TEST_F(AtomicFile, UnwritableDirectoryThrowsAndLeavesNoTempFile) {
  fs::permissions(dir_, fs::perms::owner_read | fs::perms::owner_exec);
  if (::access(dir_.c_str(), W_OK) == 0) {
    GTEST_SKIP() << "running with privileges that ignore directory permissions";
  }
  const fs::path p = dir_ / "file.txt";
  EXPECT_THROW(WriteFileAtomically(p, "x"), std::runtime_error);
  fs::permissions(dir_, fs::perms::owner_all);
  EXPECT_EQ(Entries(), 0u);
}

TEST_F(AtomicFile, DirectoryNobodyCanWriteThrows) {
  // /proc refuses new files even to root (the test above skips under root).
  if (!fs::is_directory("/proc/self")) GTEST_SKIP() << "no /proc";
  try {
    WriteFileAtomically("/proc/stepsynth_atomic_test.txt", "x");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/proc/stepsynth_atomic_test.txt"), std::string::npos)
        << e.what();
  }
}

TEST_F(AtomicFile, FailedRenameRemovesTheTempFile) {
  // The target is a non-empty directory: the temporary file gets written, the
  // rename fails, and the temporary file must not stay behind.
  const fs::path p = dir_ / "target";
  fs::create_directories(p / "child");
  try {
    WriteFileAtomically(p, "content");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(Entries(), 1u);  // only `target` itself
  EXPECT_TRUE(fs::is_directory(p));
}

TEST_F(AtomicFile, ManyWritesToOneFileLeaveOneFile) {
  const fs::path p = dir_ / "f";
  for (int i = 0; i < 50; ++i) WriteFileAtomically(p, std::to_string(i));
  EXPECT_EQ(Read(p), "49");
  EXPECT_EQ(Entries(), 1u);
}

TEST_F(AtomicFile, FifoIsWrittenInPlace) {
  const fs::path p = dir_ / "pipe";
  ASSERT_EQ(::mkfifo(p.c_str(), 0600), 0);
  // The reader is there first (the writer never waits for one: below).
  const int rd = ::open(p.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(rd, 0);
  WriteFileAtomically(p, "through the pipe");
  char buffer[64] = {};
  const ssize_t n = ::read(rd, buffer, sizeof buffer);
  ::close(rd);
  EXPECT_EQ(std::string(buffer, n > 0 ? static_cast<size_t>(n) : 0), "through the pipe");
  EXPECT_TRUE(fs::is_fifo(p));
  EXPECT_EQ(Entries(), 1u);
}

TEST_F(AtomicFile, AFifoWithNoReaderIsAnErrorNotAWait) {
  const fs::path p = dir_ / "pipe";
  ASSERT_EQ(::mkfifo(p.c_str(), 0600), 0);
  try {
    WriteFileAtomically(p, "nobody listens");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("FIFO with no reader"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_fifo(p));
}

TEST_F(AtomicFile, CharacterDeviceIsWrittenInPlaceNotReplaced) {
  // A private copy of /dev/null (needs root: mknod), so that a broken writer
  // cannot replace the system's.
  const fs::path p = dir_ / "null";
  if (::mknod(p.c_str(), S_IFCHR | 0666, ::makedev(1, 3)) != 0) {
    GTEST_SKIP() << "cannot create a device node (not root)";
  }
  WriteFileAtomically(p, "discarded");
  WriteFileAtomically(p, "discarded", /*sync=*/true);
  EXPECT_TRUE(fs::is_character_file(p));
  EXPECT_EQ(Entries(), 1u);
}

TEST_F(AtomicFile, ExistingDirectoryTargetThrows) {
  fs::create_directories(dir_ / "d");
  EXPECT_THROW(WriteFileAtomically(dir_ / "d", "x"), std::runtime_error);
  EXPECT_TRUE(fs::is_directory(dir_ / "d"));
}

TEST_F(AtomicFile, SymlinkToARegularFileKeepsTheLink) {
  WriteFileAtomically(dir_ / "real.json", "old");
  fs::create_symlink("real.json", dir_ / "link.json");
  WriteFileAtomically(dir_ / "link.json", "new");
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.json"));
  EXPECT_EQ(Read(dir_ / "real.json"), "new");
  EXPECT_EQ(Entries(), 2u);
}

TEST_F(AtomicFile, DashIsStandardOutput) {
  EXPECT_TRUE(IsStandardOutputPath("-"));
  EXPECT_FALSE(IsStandardOutputPath("./-"));
  ::testing::internal::CaptureStdout();
  WriteFileAtomically("-", "to stdout\n");
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "to stdout\n");
  EXPECT_FALSE(fs::exists("-"));
}

TEST_F(AtomicFile, KilledDuringTheWriteLeavesNoTemporary) {
  // RLIMIT_FSIZE makes the kernel kill the writer with SIGXFSZ in the middle of
  // its write(), deterministically: as a SIGKILL would, it runs no clean-up.
  const fs::path p = dir_ / "big.json";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::signal(SIGXFSZ, SIG_DFL);
    const rlimit limit{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    try {
      WriteFileAtomically(p, std::string(1 << 20, 'x'));
    } catch (...) {
    }
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the writer was expected to be killed mid-write";
  EXPECT_EQ(WTERMSIG(status), SIGXFSZ);
  EXPECT_EQ(Entries(), 0u) << "a temporary or a torn target was left behind";
}

TEST_F(AtomicFile, StaleTemporariesOfTheTargetAreRemoved) {
  const fs::path p = dir_ / "f.csv";
  // pid 2147483000 exceeds any pid_max: its process is gone. The parent runs.
  const fs::path stale = dir_ / ".f.csv.2147483000.0.deadbeef.tmp";
  const fs::path live = dir_ / fmt::format(".f.csv.{}.0.deadbeef.tmp", ::getppid());
  const fs::path other = dir_ / ".g.csv.2147483000.0.deadbeef.tmp";
  for (const fs::path& q : {stale, live, other}) std::ofstream(q) << "partial";
  WriteFileAtomically(p, "whole");
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(other));  // another target's temporary is not ours to judge
  EXPECT_EQ(RemoveStaleTemporaries(dir_ / "g.csv"), 1);
  EXPECT_EQ(Read(p), "whole");
}

}  // namespace
}  // namespace stepsynth
