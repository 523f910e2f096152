// The robustness and merge commands through the real binary (STEPSYNTH_CLI):
// bad input exits 2 naming the problem; Ctrl-C stops cleanly with the
// samples done written. The sharded run is tested by shard_merge_parallel.sh.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

extern char** environ;

namespace {

namespace fs = std::filesystem;

const std::string kCli = STEPSYNTH_CLI;
const std::string kClimbing = std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing.toml";

fs::path Scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("stepsynth_robustness_cli_" + std::to_string(getpid()));
  fs::create_directories(dir);
  return dir / name;
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs the CLI with `args`; returns the exit code, stderr in `err`.
int RunCli(const std::string& args, std::string* err = nullptr) {
  const fs::path e = Scratch("stderr.txt");
  const int status = std::system((kCli + " " + args + " >/dev/null 2>" + e.string()).c_str());
  if (err != nullptr) *err = Slurp(e);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(RobustnessCli, BadInputExitsTwoNamingTheProblem) {
  std::string err;
  EXPECT_EQ(RunCli("robustness " + kClimbing + " --shard 3/2 --json x.jsonl", &err), 2);
  EXPECT_NE(err.find("--shard 3/2"), std::string::npos) << err;
  EXPECT_EQ(RunCli("robustness " + kClimbing + " --shard 1/2", &err), 2);
  EXPECT_NE(err.find("--shard needs --json"), std::string::npos) << err;
  EXPECT_EQ(RunCli("robustness " + kClimbing + " --map step.gap,nothing", &err), 2);
  EXPECT_NE(err.find("profile.knot_time[1]"), std::string::npos) << err;  // lists the names

  const fs::path bad = Scratch("bad.toml");
  std::ofstream(bad) << Slurp(kClimbing) << "\n[uncertainty]\n\"slider.mass\" = { uniform = [\"1 m\", \"2 m\"] }\n";
  EXPECT_EQ(RunCli("robustness " + bad.string(), &err), 2);
  EXPECT_NE(err.find("bad.toml:"), std::string::npos) << err;
  EXPECT_NE(err.find("uncertainty.\"slider.mass\".uniform[0]"), std::string::npos) << err;

  const fs::path junk = Scratch("junk.jsonl");
  std::ofstream(junk) << "{\"x\": 1}\n";
  EXPECT_EQ(RunCli("merge " + junk.string() + " --json m.json", &err), 2);
  EXPECT_NE(err.find("not a robustness shard"), std::string::npos) << err;
}

// --form: first-order reliability, its JSON, and its options checked by name.
TEST(RobustnessCli, FormWritesTheReliabilityJsonAndChecksItsOptions) {
  const fs::path json = Scratch("form.json");
  std::string err;
  ASSERT_EQ(RunCli("robustness " + kClimbing + " --form --samples 16 --seed 2 --threads 1 --json " + json.string(), &err),
            0)
      << err;
  const nlohmann::json j = nlohmann::json::parse(Slurp(json));
  EXPECT_EQ(j.at("kind"), "reliability");
  EXPECT_NEAR(j.at("failure_probability").get<double>(),
              0.5 * std::erfc(j.at("beta").get<double>() / std::sqrt(2.0)), 1e-12);
  EXPECT_EQ(j.at("monte_carlo").at("samples"), 16);
  EXPECT_EQ(j.at("inputs").size(), 8u);  // the default set on climbing.toml
  EXPECT_EQ(j.at("counting").at("min_climb_margin"), 0.0);
  EXPECT_EQ(RunCli("robustness " + kClimbing + " --form --form-rule nope", &err), 2);
  EXPECT_NE(err.find("--form-rule nope"), std::string::npos) << err;
  EXPECT_EQ(RunCli("robustness " + kClimbing + " --form --shard 1/2 --json x.jsonl", &err), 2);
  EXPECT_NE(err.find("--shard belongs to the sampled run"), std::string::npos) << err;
  EXPECT_EQ(RunCli("robustness " + kClimbing + " --form-max-iterations 5", &err), 2);
  EXPECT_NE(err.find("--form-max-iterations needs --form"), std::string::npos) << err;
  EXPECT_EQ(RunCli("robustness " + kClimbing + " --importance-samples 5", &err), 2);
  EXPECT_NE(err.find("--importance-samples needs --form"), std::string::npos) << err;
  EXPECT_EQ(RunCli("robustness " + kClimbing + " --form --importance-samples 0", &err), 2);
  EXPECT_NE(err.find("--importance-samples"), std::string::npos) << err;
}

TEST(RobustnessCli, FormWithImportanceSamplingWritesItsEstimate) {
  const fs::path json = Scratch("form_is.json");
  std::string err;
  ASSERT_EQ(RunCli("robustness " + kClimbing + " --form --form-max-iterations 4 --importance-samples 24 --seed 2 " +
                       "--threads 1 --json " + json.string(), &err),
            0)
      << err;
  const nlohmann::json im = nlohmann::json::parse(Slurp(json)).at("importance_sampling");
  EXPECT_EQ(im.at("samples"), 24);
  EXPECT_EQ(im.at("seed"), 2);
  EXPECT_LE(im.at("failing_draws").get<long>(), 24);
  const double p = im.at("probability").get<double>();
  EXPECT_GE(p, 0.0);
  EXPECT_LE(p, 1.0);
  EXPECT_LE(im.at("interval95").at(0).get<double>(), p);
  EXPECT_GE(im.at("interval95").at(1).get<double>(), p);
}

TEST(RobustnessCli, MujocoChecksTheFirstSamplesAndCountsEveryOneOnce) {
  const fs::path json = Scratch("mujoco_check.json");
  std::string err;
  ASSERT_EQ(RunCli("robustness " + kClimbing + " --samples 4 --seed 3 --threads 1 --mujoco 3 --quiet --json " +
                       json.string(), &err), 0) << err;
  const nlohmann::json s = nlohmann::json::parse(Slurp(json));
  const nlohmann::json& m = s.at("mujoco_check");
  EXPECT_EQ(m.at("engine").get<std::string>().rfind("MuJoCo ", 0), 0u);
  EXPECT_EQ(m.at("samples"), 3);
  EXPECT_EQ(m.at("first_sample"), 0);
  EXPECT_EQ(m.at("last_sample"), 2);
  EXPECT_EQ(m.at("both_climbed").get<long>() + m.at("rigid_only").get<long>() + m.at("engine_only").get<long>() +
                m.at("neither").get<long>(), 3);
  EXPECT_EQ(m.at("agree").get<long>(), m.at("both_climbed").get<long>() + m.at("neither").get<long>());
  // Bad counts and a sharded run are refused with the option named.
  EXPECT_EQ(RunCli("robustness " + kClimbing + " --samples 4 --mujoco 5", &err), 2);
  EXPECT_NE(err.find("--mujoco 5"), std::string::npos) << err;
  EXPECT_EQ(RunCli("robustness " + kClimbing + " --samples 4 --mujoco 1 --shard 1/2 --json " +
                       Scratch("shard.jsonl").string(), &err), 2);
  EXPECT_NE(err.find("--mujoco"), std::string::npos) << err;
}

TEST(RobustnessCli, CtrlCStopsCleanlyAndWritesTheSamplesDone) {
  const fs::path json = Scratch("interrupted.json"), err = Scratch("progress.txt");
  fs::remove(json);
  const std::vector<std::string> args = {kCli, "robustness", kClimbing, "--samples", "1000000", "--threads", "1",
                                         "--json", json.string()};
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, kCli.c_str(), &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  // Wait for the first progress line: the handler is installed by then.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (Slurp(err).find("samples/s") == std::string::npos && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by a signal, not a clean stop";
  EXPECT_EQ(WEXITSTATUS(status), 130);  // 128 + SIGINT (cli/command.hpp)
  EXPECT_NE(Slurp(err).find("interrupted after"), std::string::npos) << Slurp(err);
  const nlohmann::json s = nlohmann::json::parse(Slurp(json));
  EXPECT_TRUE(s["interrupted"].get<bool>());
  EXPECT_GT(s["samples"].get<long>(), 0);
  EXPECT_LT(s["samples"].get<long>(), 1000000);
}

}  // namespace
