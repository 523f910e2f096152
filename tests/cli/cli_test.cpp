// End-to-end tests of the stepsynth binary (STEPSYNTH_CLI): exit codes, the
// one-line error message naming the bad key, nothing written on bad input, and
// a good run whose JSON parses with the documented keys.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/scenario/scenario_toml.hpp"
#include "core/version.hpp"

namespace stepsynth {
namespace {

namespace fs = std::filesystem;

/// A complete, valid scenario (every required key); the bad inputs change one line.
constexpr const char* kBaseScenario = R"(name = "cli_test"
[robot]
mass = "4 lb"
wheelbase = "6.75 in"
wheel_radius = "1.5 in"
cog = ["3.25 in", "3 in"]

[slider]
mass = "1.69 lb"
stiffness = 25
rest = "6 in"
height = "7 in"

[profile]
start_speed = 0.2
knots = [[0.0, 3.65], [0.63, 3.65], [0.631, -4.8], [0.94, -4.8], [0.941, 0.0]]
)";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string Quote(const fs::path& p) {
  std::string out = "'";
  for (char ch : p.string()) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct CliRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("stepsynth_cli_test_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "io");
    json_ = dir_ / "out" / "result.json";
    csv_ = dir_ / "out" / "result.csv";
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  fs::path WriteScenario(const std::string& text, const std::string& name = "scenario.toml") {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }

  /// Runs the CLI with `args` (already quoted where needed).
  CliRun RunCli(const std::string& args) {
    const fs::path out = dir_ / "io" / "stdout", err = dir_ / "io" / "stderr";
    const std::string cmd = Quote(STEPSYNTH_CLI) + " " + args + " >" + Quote(out) + " 2>" +
                            Quote(err);
    const int status = std::system(cmd.c_str());
    CliRun r;
    r.exit_code = (status != -1 && WIFEXITED(status)) ? WEXITSTATUS(status) : -1;
    r.out = ReadFile(out);
    r.err = ReadFile(err);
    return r;
  }

  std::string OutputArgs() const { return " --json " + Quote(json_) + " --csv " + Quote(csv_); }

  /// Exit 2, a single "stepsynth: error: ..." line containing every `needle`,
  /// and neither output file (nor its directory, nor a temporary) written.
  void ExpectBadInput(const CliRun& r, const std::vector<std::string>& needles) {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err.rfind("stepsynth: error: ", 0), 0u) << r.err;
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
    for (const std::string& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << n << " in " << r.err;
    EXPECT_FALSE(fs::exists(json_));
    EXPECT_FALSE(fs::exists(csv_));
    EXPECT_FALSE(fs::exists(json_.parent_path())) << "nothing written, not even the directory";
  }

  fs::path dir_, json_, csv_;
};

TEST_F(CliTest, BaseScenarioIsValid) {
  // The bad inputs below differ from this by one line; this must load.
  EXPECT_NO_THROW(ParseScenarioToml(kBaseScenario, "base"));
}

TEST_F(CliTest, VersionPrintsTheProjectVersion) {
  const CliRun r = RunCli("--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find(std::string("stepsynth ") + kVersion), std::string::npos) << r.out;
}

TEST_F(CliTest, MissingFileExits2NamingIt) {
  const fs::path missing = dir_ / "no_such_scenario.toml";
  ExpectBadInput(RunCli("simulate " + Quote(missing) + OutputArgs()), {missing.string()});
}

TEST_F(CliTest, UnknownKeyExits2NamingIt) {
  const fs::path p = WriteScenario(
      Replace(kBaseScenario, "stiffness = 25\n", "stiffness = 25\nbogus_key = 3\n"));
  ExpectBadInput(RunCli("simulate " + Quote(p) + OutputArgs()), {"slider.bogus_key"});
}

TEST_F(CliTest, NanExits2NamingTheKey) {
  const fs::path p = WriteScenario(Replace(kBaseScenario, "stiffness = 25\n", "stiffness = nan\n"));
  ExpectBadInput(RunCli("simulate " + Quote(p) + OutputArgs()), {"slider.stiffness"});
}

TEST_F(CliTest, NegativeMassExits2NamingTheKey) {
  const fs::path p =
      WriteScenario(Replace(kBaseScenario, "mass = \"1.69 lb\"", "mass = \"-1.69 lb\""));
  ExpectBadInput(RunCli("simulate " + Quote(p) + OutputArgs()), {"slider.mass"});
}

TEST_F(CliTest, NotTomlExits2) {
  const fs::path p = WriteScenario("this is [not toml\n");
  ExpectBadInput(RunCli("simulate " + Quote(p) + OutputArgs()), {p.string()});
}

TEST_F(CliTest, BadOverrideExits2NamingTheField) {
  const fs::path p = WriteScenario(kBaseScenario);
  ExpectBadInput(RunCli("simulate " + Quote(p) + " --rtol -1" + OutputArgs()), {"rtol"});
}

TEST_F(CliTest, BadModelNameExits2) {
  const fs::path p = WriteScenario(kBaseScenario);
  ExpectBadInput(RunCli("simulate " + Quote(p) + " --model magic" + OutputArgs()), {"--model"});
}

TEST_F(CliTest, UnknownOptionExits2) {
  const fs::path p = WriteScenario(kBaseScenario);
  ExpectBadInput(RunCli("simulate " + Quote(p) + " --no-such-option" + OutputArgs()),
                 {"--no-such-option"});
}

TEST_F(CliTest, NoSubcommandExits2) {
  const CliRun r = RunCli("");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("stepsynth: error: ", 0), 0u) << r.err;
}

// Needs the simulator and examples/thesis_final.toml.
TEST_F(CliTest, ThesisFinalRunsAndWritesParsableResults) {
  const fs::path scenario = fs::path(STEPSYNTH_SOURCE_DIR) / "examples" / "thesis_final.toml";
  ASSERT_TRUE(fs::exists(scenario)) << scenario;
  const CliRun r = RunCli("simulate " + Quote(scenario) + " --full" + OutputArgs());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("outcome: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("events:"), std::string::npos) << "--full prints the event table";

  ASSERT_TRUE(fs::exists(json_));
  const nlohmann::json j = nlohmann::json::parse(ReadFile(json_));  // throws if invalid
  for (const char* key : {"outcome", "message", "end_time", "margins", "peaks", "events",
                          "solver", "scenario", "trajectory", "stepsynth_version"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_TRUE(j["outcome"].is_string());
  EXPECT_TRUE(j["message"].is_string());
  EXPECT_TRUE(j["end_time"].is_number());
  for (const char* key : {"climb_margin", "front_clearance", "rear_clearance", "tip_margin",
                          "nose_margin", "travel_margin", "traction_margin"}) {
    EXPECT_TRUE(j["margins"].contains(key)) << key;
  }
  for (const char* key : {"theta_max", "theta_max_time", "theta_min", "theta_min_time",
                          "delta_max", "delta_min", "friction_required_max"}) {
    EXPECT_TRUE(j["peaks"].contains(key)) << key;
  }
  for (const char* key : {"steps", "rhs_evals", "root_evals", "restarts", "error_test_failures",
                          "nonlinear_failures"}) {
    EXPECT_TRUE(j["solver"][key].is_number_integer()) << key;
  }
  ASSERT_TRUE(j["events"].is_array());
  for (const auto& e : j["events"]) {
    for (const char* key : {"t", "kind", "from", "to", "energy_loss"}) {
      EXPECT_TRUE(e.contains(key)) << key;
    }
  }
  EXPECT_TRUE(j["scenario"].is_object());
  ASSERT_TRUE(j["trajectory"].is_object());
  ASSERT_TRUE(j["trajectory"]["t"].is_array());
  const std::size_t n = j["trajectory"]["t"].size();
  EXPECT_GT(n, 1u);
  EXPECT_EQ(j["stepsynth_version"], kVersion);

  ASSERT_TRUE(fs::exists(csv_));
  std::istringstream csv(ReadFile(csv_));
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("t,x,z,theta,", 0), 0u) << header;
  std::size_t rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, n) << "one CSV row per JSON trajectory sample";
}

}  // namespace
// Issue 14: optimiser overrides are bounded (100000 threads aborted the program).
TEST_F(CliTest, OptionValuesThatDoNotParseSayParseErrorAndWhatIsExpected) {
  const std::string problem = std::string(STEPSYNTH_SOURCE_DIR) + "/examples/problems/shortest_slider.toml";
  const std::string climbing = std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing.toml";
  struct Case {
    std::string args, needle;
  };
  const std::vector<Case> cases = {
      {"optimise shortest-slider " + Quote(problem) + " --max-time 2min",
       "--max-time: parse error: '2min' is not a number; expected seconds, a plain number such as 120"},
      {"optimise shortest-slider " + Quote(problem) + " --starts 1.5", "--starts: parse error: '1.5' is not an integer"},
      {"optimise shortest-slider " + Quote(problem) + " --seed x", "--seed: parse error: 'x' is not an integer"},
      {"robustness " + Quote(climbing) + " --threads two", "--threads: parse error: 'two' is not an integer"},
      {"robustness " + Quote(climbing) + " --mujoco 1e3", "--mujoco: parse error: '1e3' is not an integer"},
      {"simulate " + Quote(climbing) + " --duration 3s", "--duration: parse error: '3s' is not a number"},
      {"simulate " + Quote(climbing) + " --rate fast", "--rate: parse error: 'fast' is not a number"},
      {"crosscheck " + Quote(climbing) + " --duration 3s", "--duration: parse error: '3s' is not a number"},
  };
  for (const Case& c : cases) {
    const CliRun r = RunCli(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << ": " << r.err;
    EXPECT_EQ(r.err.find("not in range"), std::string::npos) << r.err;
  }
  // A number that parses but is out of range says the range, not "parse error".
  const CliRun r = RunCli("optimise shortest-slider " + Quote(problem) + " --max-time 1e-300");
  EXPECT_NE(r.err.find("--max-time: 1e-300: must be in [0.001, 10000000]"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("parse error"), std::string::npos) << r.err;
}

TEST_F(CliTest, OptimiseOverridesOutOfRangeAreBadInput) {
  const std::string problem = std::string(STEPSYNTH_SOURCE_DIR) + "/examples/problems/shortest_slider.toml";
  for (const char* option : {"--threads 100000", "--starts 0", "--max-evaluations 0", "--max-time 1e-300"}) {
    const CliRun r = RunCli("optimise shortest-slider " + Quote(problem) + " " + option);
    EXPECT_EQ(r.exit_code, 2) << option << ": " << r.err;
  }
}

}  // namespace stepsynth
