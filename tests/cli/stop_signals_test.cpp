// SIGINT and SIGTERM (what Ctrl-C, timeout, Slurm and systemd send) stop the
// long commands alike (optimize/stop.hpp, cli/command.hpp): optimise writes its
// best point so far (status INTERRUPTED), robustness the samples done
// ("interrupted": true) or an incomplete shard ("complete": false), and both
// exit 128 + the signal (130, 143) instead of dying with nothing written.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_runner.hpp"

extern char** environ;

namespace stepsynth {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;

class StopSignals : public testing::CliTest {
 protected:
  StopSignals() : CliTest("stepsynth_stop_signals") {}

  /// Runs `stepsynth ARGS`, sends `signo` once `ready` appears on its stderr,
  /// and returns its wait status.
  int RunAndSignal(std::vector<std::string> args, const std::string& ready, int signo) {
    args.insert(args.begin(), STEPSYNTH_CLI);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const fs::path err = dir_ / "stderr.txt";
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t pid = 0;
    EXPECT_EQ(posix_spawn(&pid, STEPSYNTH_CLI, &actions, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&actions);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (ReadFile(err).find(ready) == std::string::npos && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ::kill(pid, signo);
    int status = 0;
    EXPECT_EQ(::waitpid(pid, &status, 0), pid);
    stderr_ = ReadFile(err);
    return status;
  }
  std::string stderr_;
};

TEST_F(StopSignals, OptimiseWritesItsBestPointAndExits143OnSigterm) {
  const fs::path json = dir_ / "answer.json";
  const int status = RunAndSignal({"optimise", "shortest-slider",
                                   std::string(STEPSYNTH_SOURCE_DIR) + "/examples/problems/shortest_slider_0.5g.toml",
                                   "--no-mujoco", "--threads", "1", "--json", json.string()},
                                  "[optimize]", SIGTERM);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal, not stopped: " << stderr_;
  EXPECT_EQ(WEXITSTATUS(status), 143) << stderr_;
  const nlohmann::json answer = nlohmann::json::parse(ReadFile(json));
  EXPECT_EQ(answer["status"], "INTERRUPTED");
}

TEST_F(StopSignals, RobustnessExits130OnSigintAnd143OnSigtermWithTheSamplesDone) {
  const std::string climbing = std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing.toml";
  for (const int signo : {SIGINT, SIGTERM}) {
    const fs::path json = dir_ / "summary.json";
    fs::remove(json);
    const int status = RunAndSignal({"robustness", climbing, "--samples", "1000000", "--threads", "1", "--json",
                                     json.string()},
                                    "samples/s", signo);
    ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal, not stopped: " << stderr_;
    EXPECT_EQ(WEXITSTATUS(status), 128 + signo) << stderr_;
    const nlohmann::json s = nlohmann::json::parse(ReadFile(json));
    EXPECT_TRUE(s["interrupted"].get<bool>());
    EXPECT_LT(s["samples"].get<long>(), 1000000);
  }
}

TEST_F(StopSignals, ARobustnessShardStoppedBySigtermIsMarkedIncomplete) {
  const fs::path shard = dir_ / "shard.jsonl";
  const int status = RunAndSignal({"robustness", std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing.toml",
                                   "--samples", "1000000", "--threads", "1", "--shard", "1/2", "--json", shard.string()},
                                  "samples/s", SIGTERM);
  ASSERT_TRUE(WIFEXITED(status)) << stderr_;
  EXPECT_EQ(WEXITSTATUS(status), 143) << stderr_;
  std::ifstream in(shard);
  std::string first;
  std::getline(in, first);
  EXPECT_FALSE(nlohmann::json::parse(first)["complete"].get<bool>());
}

}  // namespace
}  // namespace stepsynth
