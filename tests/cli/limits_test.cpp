// Limits and messages through the binary: --seed and --samples are exact
// integers in their range (never wrapped, clamped or allocated whole), out of
// memory names what ran out and the limit to lower (never "std::bad_alloc"),
// and a huge unknown key is quoted, not echoed whole.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/cli/cli_runner.hpp"

namespace stepsynth {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;

class Limits : public testing::CliTest {
 protected:
  Limits() : CliTest("stepsynth_limits") {}
};

TEST_F(Limits, RobustnessSeedsAndSampleCountsAreExactIntegersInRange) {
  const std::string climbing = Example("climbing.toml");
  for (const std::string& bad : {"--seed -1", "--seed 18446744073709551616", "--seed 1e3", "--samples 1e12",
                                 "--samples 0", "--samples 1000000000001", "--samples -5"}) {
    const testing::CliRun r = Run("robustness '" + climbing + "' --quiet " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find(bad.substr(0, bad.find(' '))), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("bad_alloc"), std::string::npos) << r.err;
  }
  const testing::CliRun ok = Run("robustness '" + climbing + "' --quiet --samples 2 --seed 18446744073709551615");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("18446744073709551615"), std::string::npos) << ok.out;
}

#if defined(__SANITIZE_ADDRESS__)
#define STEPSYNTH_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define STEPSYNTH_UNDER_ASAN 1
#endif
#endif

TEST_F(Limits, OutOfMemorySaysWhatRanOutAndWhichLimitToLower) {
#ifdef STEPSYNTH_UNDER_ASAN
  GTEST_SKIP() << "AddressSanitizer reserves more address space than the limit";
#endif
  std::string text = ReadFile(Example("climbing.toml"));
  text.replace(text.find("duration = 6.0"), 14, "duration = 6.0\nsample_rate = 1e8\nmax_samples = 1000000000");
  std::ofstream(dir_ / "huge.toml") << text;
  const std::string cmd = "ulimit -v 400000; '" + std::string(STEPSYNTH_CLI) + "' simulate '" +
                          (dir_ / "huge.toml").string() + "' --no-mujoco 2>'" + (dir_ / "err").string() + "' >/dev/null";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  const std::string err = ReadFile(dir_ / "err");
  EXPECT_EQ(err.find("bad_alloc"), std::string::npos) << err;
  EXPECT_NE(err.find("out of memory in 'stepsynth simulate'"), std::string::npos) << err;
  EXPECT_NE(err.find("simulation.max_samples"), std::string::npos) << err;
}

TEST_F(Limits, AHugeUnknownKeyIsQuotedNotEchoedWhole) {
  std::string text = ReadFile(Example("climbing.toml"));
  text.replace(text.find("[step]"), 6, "[step]\n" + std::string(100000, 'k') + " = 1");
  std::ofstream(dir_ / "long_key.toml") << text;
  const testing::CliRun r = Run("simulate '" + (dir_ / "long_key.toml").string() + "' --no-mujoco");
  EXPECT_EQ(r.exit_code, 2) << r.err.substr(0, 300);
  EXPECT_NE(r.err.find("unknown key"), std::string::npos) << r.err.substr(0, 300);
  EXPECT_NE(r.err.find("(100000 characters)"), std::string::npos) << r.err.substr(0, 300);
  EXPECT_LT(r.err.size(), 1000u);
}

}  // namespace
}  // namespace stepsynth
