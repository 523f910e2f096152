// The printed text is in the unit system of the input (io/unit_system.hpp),
// or the one --units names (issue 27): a metric input prints no imperial
// unit, an imperial input prints inches and pounds; the JSON is SI either way.
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "tests/cli/cli_runner.hpp"

namespace stepsynth::testing {
namespace {

/// A number with an imperial unit, or a column in one ("b_y[in]").
bool PrintsImperial(const std::string& text) {
  static const std::regex imperial(R"(([0-9] ?(in|lb|lbf/in|ft)\b)|\[(in|lb)\])");
  return std::regex_search(text, imperial);
}
bool PrintsMetricLength(const std::string& text) {
  static const std::regex metric(R"(([0-9] ?mm\b)|\[mm\])");
  return std::regex_search(text, metric);
}

class Units : public CliTest {
 protected:
  Units() : CliTest("stepsynth_units") {}
};

TEST_F(Units, SimulatePrintsInTheScenariosSystemOrTheOneAskedFor) {
  const CliRun metric = Run("simulate '" + Example("my_robot.toml") + "' --no-mujoco --full");
  ASSERT_EQ(metric.exit_code, 0) << metric.err;
  EXPECT_FALSE(PrintsImperial(metric.out)) << metric.out;
  EXPECT_TRUE(PrintsMetricLength(metric.out)) << metric.out;

  const CliRun imperial = Run("simulate '" + Example("thesis_final.toml") + "' --full");
  ASSERT_EQ(imperial.exit_code, 0) << imperial.err;
  EXPECT_TRUE(PrintsImperial(imperial.out)) << imperial.out;
  EXPECT_FALSE(PrintsMetricLength(imperial.out)) << imperial.out;

  const CliRun asked = Run("simulate '" + Example("my_robot.toml") + "' --no-mujoco --units imperial");
  EXPECT_TRUE(PrintsImperial(asked.out)) << asked.out;
  const CliRun bad = Run("simulate '" + Example("my_robot.toml") + "' --units furlongs");
  EXPECT_EQ(bad.exit_code, 2);
}

TEST_F(Units, AMetricProblemsAnswerPrintsNoInchOrPound) {
  const std::string json = (dir_ / "a.json").string();
  const CliRun r = Run("optimise shortest-slider '" + Example("problems/my_robot.toml") +
                       "' --max-evaluations 40 --threads 1 --no-mujoco --quiet --json '" + json + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(PrintsImperial(r.out)) << r.out;
  EXPECT_NE(r.out.find("slider_height "), std::string::npos) << r.out;
  EXPECT_TRUE(PrintsMetricLength(r.out)) << r.out;
  // The JSON stays SI: the objective is the slider height in metres.
  const std::string text = ReadFile(json);
  EXPECT_NE(text.find("\"unit\": \"m\""), std::string::npos);
}

TEST_F(Units, TheThesissImperialDesignsCompareInInchesAndPoundsUnlessAskedOtherwise) {
  const CliRun imperial = Run("compare '" + Example("problems/compare.toml") + "' --no-mujoco");
  ASSERT_EQ(imperial.exit_code, 0) << imperial.err;
  EXPECT_NE(imperial.out.find("b_y[in]"), std::string::npos) << imperial.out;
  EXPECT_NE(imperial.out.find("m[lb]"), std::string::npos) << imperial.out;
  const CliRun si = Run("compare '" + Example("problems/compare.toml") + "' --no-mujoco --units si");
  ASSERT_EQ(si.exit_code, 0) << si.err;
  EXPECT_FALSE(PrintsImperial(si.out)) << si.out;
  EXPECT_NE(si.out.find("b_y[mm]"), std::string::npos) << si.out;
}

TEST_F(Units, RobustnessPrintsItsClimbMarginsInTheScenariosLength) {
  const CliRun imperial = Run("robustness '" + Example("climbing.toml") + "' --samples 8 --threads 1 --quiet");
  ASSERT_EQ(imperial.exit_code, 0) << imperial.err;
  EXPECT_NE(imperial.out.find("climb_margin (in)"), std::string::npos) << imperial.out;
  const CliRun si = Run("robustness '" + Example("climbing.toml") + "' --samples 8 --threads 1 --quiet --units si");
  EXPECT_NE(si.out.find("climb_margin (mm)"), std::string::npos) << si.out;
  EXPECT_FALSE(PrintsImperial(si.out)) << si.out;
}

}  // namespace
}  // namespace stepsynth::testing
