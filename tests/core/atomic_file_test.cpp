// Atomic file writes: readers see the old file or the whole new one.
#include "core/atomic_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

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

}  // namespace
}  // namespace stepsynth
