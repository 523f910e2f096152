// The output plan end to end (cli/output_plan.hpp, io/atomic_file.hpp
// PendingOutput): every file a command reads, also through a designs file's
// methods, a problem's base or a robustness scenario in --worst-dir, is
// protected from every output; a bad output among several is refused before
// any work, exit 2 naming the option, and nothing is written; a FIFO with no
// reader is refused instead of blocking.
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/cli/cli_runner.hpp"

namespace stepsynth {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;

class OutputPlan : public testing::CliTest {
 protected:
  OutputPlan() : CliTest("stepsynth_output_plan") {}
  void SetUp() override {
    CliTest::SetUp();
    fs::copy(fs::path(STEPSYNTH_SOURCE_DIR) / "examples", dir_ / "ex", fs::copy_options::recursive);
  }
  std::string P(const std::string& rel) const { return std::string("'").append((dir_ / rel).string()).append("'"); }
};

TEST_F(OutputPlan, CompareProtectsTheProblemFilesAndBasesItsMethodsRead) {
  const std::string problem = ReadFile(dir_ / "ex/problems/shortest_slider_0.5g.toml");
  const std::string base = ReadFile(dir_ / "ex/climbing.toml");
  for (const char* target : {"ex/problems/shortest_slider_0.5g.toml", "ex/climbing.toml"}) {
    const testing::CliRun r = Run("compare " + P("ex/problems/compare_methods.toml") + " --no-mujoco --json " + P(target));
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("--json"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("would be overwritten"), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");  // refused before any design was run
  }
  EXPECT_EQ(ReadFile(dir_ / "ex/problems/shortest_slider_0.5g.toml"), problem);
  EXPECT_EQ(ReadFile(dir_ / "ex/climbing.toml"), base);
}

TEST_F(OutputPlan, OptimiseProtectsItsBaseScenario) {
  const std::string base = ReadFile(dir_ / "ex/climbing.toml");
  const testing::CliRun r =
      Run("optimise shortest-slider " + P("ex/problems/shortest_slider.toml") + " --report " + P("ex/problems/../climbing.toml"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--report"), std::string::npos) << r.err;
  EXPECT_EQ(ReadFile(dir_ / "ex/climbing.toml"), base);
}

TEST_F(OutputPlan, RobustnessWorstDirCannotReplaceItsOwnInput) {
  fs::copy_file(dir_ / "ex/climbing.toml", dir_ / "worst_1_sample_0_climbed.toml");
  const testing::CliRun r = Run("robustness " + P("worst_1_sample_0_climbed.toml") + " --samples 2 --quiet --worst-dir " +
                                P("."));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--worst-dir"), std::string::npos) << r.err;
}

TEST_F(OutputPlan, OneBadOutputAmongSeveralIsRefusedBeforeAnyWorkNamingTheOption) {
  fs::create_directories(dir_ / "a_directory");
  std::ofstream(dir_ / "a_file") << "x";
  struct Case {
    std::string option, path;
  };
  for (const Case& c : {Case{"--csv", P("a_directory")}, Case{"--csv", "/dev/full"}, Case{"--report", P("a_file/r.html")},
                        Case{"--report", "/proc/stepsynth_cannot_create.html"}}) {
    const testing::CliRun r =
        Run("simulate " + P("ex/climbing.toml") + " --no-mujoco --json " + P("out.json") + " " + c.option + " " + c.path);
    EXPECT_EQ(r.exit_code, 2) << c.path << ": " << r.err;
    EXPECT_EQ(r.err.rfind("stepsynth: error: " + c.option, 0), 0u) << r.err;
    EXPECT_EQ(r.err.find("filesystem error"), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "") << c.path;  // nothing simulated
    EXPECT_FALSE(fs::exists(dir_ / "out.json")) << c.path;
  }
}

TEST_F(OutputPlan, AFifoWithNoReaderIsRefusedNotWaitedFor) {
  const fs::path fifo = dir_ / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const testing::CliRun r = Run("simulate " + P("ex/climbing.toml") + " --no-mujoco --json " + P("fifo"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("FIFO with no reader"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace stepsynth
