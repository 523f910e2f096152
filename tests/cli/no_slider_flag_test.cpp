// `stepsynth optimise ... --no-slider` end to end: the text, the JSON and the
// scenario written say the slider is locked, no slider variable is searched,
// it works with --sweep, and shortest-slider is refused with exit code 2.
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_runner.hpp"

namespace stepsynth::testing {
namespace {

class NoSliderFlag : public CliTest {
 protected:
  NoSliderFlag() : CliTest("stepsynth_no_slider") {}
  std::string Out(const std::string& name) const { return (dir_ / name).string(); }
  /// min_accel.toml: a local refinement of the climbing design, nominal, fast with a small budget.
  std::string MinAccel() const {
    return "optimise min-accel '" + Example("problems/min_accel.toml") + "' --max-evaluations 8 --threads 1 --no-mujoco --quiet";
  }
};

TEST_F(NoSliderFlag, TheAnswerSaysTheSliderIsLockedAndSearchesNoSliderVariable) {
  const CliRun r = Run(MinAccel() + " --no-slider --json '" + Out("a.json") + "' --scenario-out '" + Out("a.toml") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.out.rfind("--no-slider: the slider is locked", 0), 0u) << r.out;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir_ / "a.json"));
  EXPECT_EQ(j.at("no_slider"), true);
  EXPECT_NE(j.at("name").get<std::string>().find("[no slider]"), std::string::npos);
  ASSERT_FALSE(j.at("variables").empty());
  for (const auto& v : j.at("variables")) EXPECT_FALSE(v.at("name").get<std::string>().starts_with("slider.")) << v;
  EXPECT_EQ(j.at("scenario").at("slider").at("locked"), true);
  EXPECT_NE(ReadFile(dir_ / "a.toml").find("locked = true"), std::string::npos);
  // Without the flag the same run has a free slider and no such line.
  const CliRun free = Run(MinAccel() + " --json '" + Out("b.json") + "'");
  ASSERT_EQ(free.exit_code, 0) << free.err;
  EXPECT_EQ(free.out.find("--no-slider"), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(ReadFile(dir_ / "b.json")).at("scenario").at("slider").at("locked"), false);
}

TEST_F(NoSliderFlag, WorksWithASweep) {
  const CliRun r = Run(MinAccel() + " --no-slider --sweep step.height=1.6in:1.65in:0.05in --json '" + Out("s.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.out.rfind("--no-slider: the slider is locked", 0), 0u) << r.out;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir_ / "s.json"));
  EXPECT_EQ(j.at("no_slider"), true);
  ASSERT_EQ(j.at("frontier").size(), 2u);
  for (const auto& p : j.at("frontier"))
    if (!p.at("answer").is_null()) EXPECT_EQ(p.at("answer").at("scenario").at("slider").at("locked"), true);
}

// --quiet silences the sweep's own lines ("sweep i/n: step height ..."), not only the searches'.
TEST_F(NoSliderFlag, AQuietSweepWritesNothingOnStderr) {
  const CliRun r = Run(MinAccel() + " --no-slider --sweep step.height=1.6in:1.65in:0.05in");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("1.650"), std::string::npos) << r.out;
}

TEST_F(NoSliderFlag, ShortestSliderIsRefusedWithTheReason) {
  const CliRun r = Run("optimise shortest-slider '" + Example("problems/shortest_slider.toml") + "' --no-slider --quiet");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--no-slider: shortest-slider minimises slider.height"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace stepsynth::testing
