// Replays every input the fuzz targets ever kept (fuzz/corpus/<target>/, new
// coverage and crashes alike, see fuzz/run.sh) and the examples they are
// seeded with, through the same entry points (fuzz/entry_points.hpp): each
// must be accepted or rejected with a clean exception. A crash, a sanitizer
// report (in the build-asan suite) or an escaping exception fails.
#include "fuzz/entry_points.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace stepsynth::fuzz {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = STEPSYNTH_SOURCE_DIR;

std::string ReadBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The corpus files of a target and its seeds, sorted for a stable order.
std::vector<fs::path> Inputs(const std::string& target, const std::vector<fs::path>& seeds) {
  std::vector<fs::path> files;
  const fs::path corpus = kSource / "fuzz" / "corpus" / target;
  if (fs::is_directory(corpus)) {
    for (const auto& e : fs::directory_iterator(corpus)) {
      if (e.is_regular_file()) files.push_back(e.path());
    }
  }
  for (const fs::path& seed : seeds) files.push_back(kSource / seed);
  std::sort(files.begin(), files.end());
  return files;
}

void Replay(const std::string& target, const std::vector<fs::path>& seeds) {
  const EntryPoint read = EntryPointNamed(target);
  ASSERT_NE(read, nullptr);
  const std::vector<fs::path> files = Inputs(target, seeds);
  EXPECT_FALSE(files.empty());
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    const std::string data = ReadBytes(file);
    try {
      read(data);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "escaped: " << e.what();
    } catch (...) {
      ADD_FAILURE() << "escaped: a non-std exception";
    }
  }
}

TEST(CorpusReplay, Scenario) {
  Replay("scenario",
         {"examples/climbing.toml", "examples/thesis_final.toml", "examples/thesis_prelim.toml"});
}

TEST(CorpusReplay, Problem) {
  Replay("problem", {"examples/problems/shortest_slider.toml", "examples/problems/min_accel.toml"});
}

TEST(CorpusReplay, Designs) { Replay("designs", {"examples/problems/compare.toml"}); }

TEST(CorpusReplay, Payload) { Replay("payload", {}); }

TEST(CorpusReplay, Merge) { Replay("merge", {}); }

TEST(CorpusReplay, Mjcf) { Replay("mjcf", {}); }

TEST(CorpusReplay, UnknownTargetHasNoEntryPoint) { EXPECT_EQ(EntryPointNamed("nope"), nullptr); }

}  // namespace
}  // namespace stepsynth::fuzz
