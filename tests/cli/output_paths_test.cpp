// End-to-end checks of the output rules (cli/output_paths.cpp, io/atomic_file.cpp)
// and the input limits through the binary (STEPSYNTH_CLI): outputs that are the
// same file or an input, "-" as standard output, non-regular targets, the JSON
// depth limit and the --threads bound. Every refusal is exit 2, one line, and
// nothing written.
#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace stepsynth {
namespace {

namespace fs = std::filesystem;

std::string Quote(const fs::path& p) {
  std::string out = "'";
  for (char ch : p.string()) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct CliRun {
  int exit_code = -1;
  std::string out, err;
};

class OutputPaths : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("stepsynth_output_paths_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "io");
    fs::copy(fs::path(STEPSYNTH_SOURCE_DIR) / "examples", dir_ / "examples",
             fs::copy_options::recursive);
    scenario_ = dir_ / "examples" / "climbing.toml";
    fs::create_directories(dir_ / "out");
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  /// Runs the CLI in dir_ with `args` (already quoted where needed).
  CliRun Run(const std::string& args) {
    const fs::path out = dir_ / "io" / "stdout", err = dir_ / "io" / "stderr";
    const std::string cmd = "cd " + Quote(dir_) + " && " + Quote(STEPSYNTH_CLI) + " " + args +
                            " >" + Quote(out) + " 2>" + Quote(err);
    const int status = std::system(cmd.c_str());
    CliRun r;
    r.exit_code = (status != -1 && WIFEXITED(status)) ? WEXITSTATUS(status) : -1;
    r.out = ReadFile(out);
    r.err = ReadFile(err);
    return r;
  }

  std::size_t Entries(const fs::path& dir) const {
    return static_cast<std::size_t>(
        std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
  }

  /// Exit 2 with one "stepsynth: error:" line holding every needle, and
  /// nothing written to out/.
  void ExpectBadInput(const CliRun& r, const std::vector<std::string>& needles) {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err.rfind("stepsynth: error: ", 0), 0u) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
    for (const std::string& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << n << " in " << r.err;
    EXPECT_EQ(Entries(dir_ / "out"), 0u) << "nothing written";
  }

  fs::path dir_, scenario_;
};

TEST_F(OutputPaths, AbsoluteAndRelativeSpellingsOfOneFileAreCaught) {
  const CliRun r = Run("simulate " + Quote(scenario_) + " --json out/r.json --csv " + Quote(dir_ / "out/./r.json"));
  ExpectBadInput(r, {"--json", "--csv", "same file"});
}

TEST_F(OutputPaths, SymlinkThatMakesTheCsvTheJsonIsCaught) {
  fs::create_symlink("r.json", dir_ / "out" / "link.csv");  // dangling until the JSON exists
  CliRun r = Run("simulate " + Quote(scenario_) + " --json out/r.json --csv out/link.csv");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("same file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "r.json"));
  std::ofstream(dir_ / "out" / "r.json") << "old";  // and once the link resolves
  r = Run("simulate " + Quote(scenario_) + " --json out/r.json --csv out/link.csv");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(ReadFile(dir_ / "out" / "r.json"), "old");
}

TEST_F(OutputPaths, OutputOverTheInputIsCaught) {
  const std::string before = ReadFile(scenario_);
  const CliRun r = Run("simulate " + Quote(scenario_) + " --json examples/../examples/climbing.toml");
  ExpectBadInput(r, {"--json", "the scenario file", "overwritten"});
  EXPECT_EQ(ReadFile(scenario_), before);
}

TEST_F(OutputPaths, OptimiseOutputsOverTheProblemOrItsBaseAreCaught) {
  const std::string problem = "examples/problems/shortest_slider.toml";
  ExpectBadInput(Run("optimise shortest-slider " + problem + " --quiet --json " + problem),
                 {"--json", "the problem file"});
  ExpectBadInput(Run("optimise shortest-slider " + problem + " --quiet --scenario-out examples/climbing.toml"),
                 {"--scenario-out", "the base scenario"});
  ExpectBadInput(Run("optimise shortest-slider " + problem + " --quiet --json out/a.json --report out/a.json"),
                 {"--json", "--report"});
}

TEST_F(OutputPaths, CompareOutputOverADesignsScenarioIsCaught) {
  const std::string before = ReadFile(scenario_);
  ExpectBadInput(Run("compare examples/problems/compare.toml --json examples/climbing.toml"),
                 {"--json", "climbing.toml"});
  EXPECT_EQ(ReadFile(scenario_), before);
}

TEST_F(OutputPaths, ReportOverItsPayloadIsCaught) {
  std::ofstream(dir_ / "p.json") << "{}";
  const CliRun r = Run("report p.json -o ./p.json");
  ExpectBadInput(r, {"-o/--output", "the payload"});
  EXPECT_EQ(ReadFile(dir_ / "p.json"), "{}");
}

TEST_F(OutputPaths, DashIsStandardOutputAndTheReportGoesToStderr) {
  const CliRun r = Run("simulate " + Quote(scenario_) + " --json -");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);  // stdout is the JSON alone
  EXPECT_EQ(j["outcome"], "climbed");
  EXPECT_NE(r.err.find("scenario:"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "-"));
}

TEST_F(OutputPaths, OnlyOneOutputMayBeStandardOutput) {
  ExpectBadInput(Run("simulate " + Quote(scenario_) + " --json - --csv /dev/stdout"),
                 {"--json", "--csv", "standard output"});
  ExpectBadInput(Run("plot whatever.json --svg -"), {"--svg"});
}

TEST_F(OutputPaths, FifoTargetIsWrittenInPlace) {
  const fs::path fifo = dir_ / "out" / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // The reader is there before the writer (which refuses a FIFO with no
  // reader rather than wait): opened without blocking, read until the writer
  // has come and gone.
  std::string got;
  const int rd = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(rd, 0);
  std::thread reader([&] {
    char buffer[65536];
    for (;;) {
      pollfd p{rd, POLLIN, 0};
      if (::poll(&p, 1, 60000) <= 0) break;
      const ssize_t n = ::read(rd, buffer, sizeof buffer);
      if (n > 0) got.append(buffer, static_cast<size_t>(n));
      else if (n == 0 && (p.revents & POLLHUP)) break;
      else if (n < 0 && errno != EAGAIN) break;
    }
    ::close(rd);
  });
  const CliRun r = Run("simulate " + Quote(scenario_) + " --csv out/pipe");
  reader.join();
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(got.rfind("t,x,z,", 0), 0u) << got.substr(0, 80);
  EXPECT_TRUE(fs::is_fifo(fifo));
}

TEST_F(OutputPaths, DeviceTargetIsWrittenInPlaceAndMayBeNamedTwice) {
  // A private /dev/null (root only), so that a regression cannot replace the system's.
  const fs::path null = dir_ / "out" / "null";
  if (::mknod(null.c_str(), S_IFCHR | 0666, ::makedev(1, 3)) != 0) GTEST_SKIP() << "not root";
  const CliRun r = Run("simulate " + Quote(scenario_) + " --json out/null --csv out/null");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_character_file(null));
  EXPECT_EQ(Entries(dir_ / "out"), 1u);
}

TEST_F(OutputPaths, DeeplyNestedPayloadIsBadInputNotACrash) {
  std::ofstream(dir_ / "deep.json") << std::string(100000, '[') << std::string(100000, ']');
  ExpectBadInput(Run("report deep.json -o out/r.html"), {"deep.json", "deeper than 256"});
  ExpectBadInput(Run("plot deep.json --svg out/figs"), {"deep.json", "deeper than 256"});
}

TEST_F(OutputPaths, ThreadCountIsBounded) {
  ExpectBadInput(Run("optimise shortest-slider examples/problems/shortest_slider.toml --quiet "
                     "--threads 100000 --json out/a.json"),
                 {"--threads", "256"});
}

}  // namespace
}  // namespace stepsynth
