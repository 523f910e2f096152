// The one reader layer: only regular files of bounded size are read, and
// typed reads name file, line, column and key.
#include "core/toml_reader.hpp"

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "core/scenario_toml.hpp"

namespace stepsynth {
namespace {

namespace fs = std::filesystem;

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "expected \"" << (needle) << "\" in: " << (haystack)

std::string RuntimeErrorOf(const fs::path& path) {
  try {
    ReadInputFile(path, "scenario file");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no error";
}

TEST(TomlReader, RefusesDevicesFifosAndDirectories) {
  EXPECT_CONTAINS(RuntimeErrorOf("/dev/zero"), "not a regular file");
  EXPECT_CONTAINS(RuntimeErrorOf(fs::temp_directory_path()), "not a regular file");
  const fs::path fifo = fs::path(::testing::TempDir()) / "reader_fifo";
  fs::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_CONTAINS(RuntimeErrorOf(fifo), "not a regular file");  // and does not block
  fs::remove(fifo);
  EXPECT_THROW(LoadScenarioToml("/dev/zero"), std::runtime_error);
}

TEST(TomlReader, CapsTheFileSize) {
  const fs::path big = fs::path(::testing::TempDir()) / "reader_big.toml";
  { std::ofstream(big) << "# big\n"; }
  fs::resize_file(big, kMaxInputFileBytes + 1);  // sparse: costs no disk
  EXPECT_CONTAINS(RuntimeErrorOf(big), "larger than 16 MiB");
  fs::remove(big);
  EXPECT_CONTAINS(RuntimeErrorOf("/nonexistent/x.toml"), "cannot open");
}

TEST(TomlReader, TypedReadsNameTheLineAndKey) {
  const toml::table root = ParseTomlText("[solver]\nstarts = 4294967297\nseed = \"abc\"\npolish = \"no\"\n", "p.toml");
  const Locator loc("p.toml");
  const Section solver(loc, root.get_as<toml::table>("solver"), "solver", {"starts", "seed", "polish"});
  try {
    solver.Integer("starts", 1, 1, 10000);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_CONTAINS(e.what(), "p.toml:2:10: solver.starts = 4294967297: out of range");
  }
  EXPECT_THROW(solver.Integer("seed", 1, 0, 100), std::invalid_argument);
  EXPECT_THROW(solver.Bool("polish", true), std::invalid_argument);
  EXPECT_THROW(Section(loc, &root, "", {"other"}), std::invalid_argument);
  EXPECT_THROW(ParseTomlText("[x\n", "broken.toml"), std::runtime_error);
}

}  // namespace
}  // namespace stepsynth
