#include "robust/uncertainty_toml.hpp"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/scenario/scenario_toml.hpp"

namespace stepsynth::robust {
namespace {

std::string Message(const std::string& text) {
  try {
    ParseUncertaintyToml(text, "u.toml");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(UncertaintyToml, ReadsEveryKindWithUnits) {
  const auto m = ParseUncertaintyToml(R"(
[uncertainty]
samples = 500
seed = 9
knot_group = "2 ms"
"step.gap" = { uniform = ["-10 mm", "1 cm"] }
"robot.tire_friction" = { uniform = [0.7, 1.0], mode = "absolute" }
"profile.knot_level" = { uniform = [-0.05, 0.05], mode = "fraction" }
"slider.mass" = { normal = ["0 g", "10 g"], truncate = ["-20 g", "20 g"] }
"simulation.impact" = { values = ["simple", "complementarity"] }
[uncertainty.profile]
knot_time = { values = ["-5 ms", "0 ms", "5 ms"] }
)");
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->samples, 500);
  EXPECT_EQ(m->seed, 9u);
  EXPECT_DOUBLE_EQ(m->knot_group_s, 0.002);
  ASSERT_EQ(m->inputs.size(), 6u);
  // In the order of enum Target, not the file's.
  EXPECT_EQ(m->inputs[0].target, Target::kStepGap);
  EXPECT_DOUBLE_EQ(m->inputs[0].distribution.lower, -0.01);
  EXPECT_DOUBLE_EQ(m->inputs[0].distribution.upper, 0.01);
  EXPECT_EQ(m->inputs[0].mode, Mode::kOffset);
  EXPECT_EQ(m->inputs[1].target, Target::kKnotTime);
  EXPECT_DOUBLE_EQ(m->inputs[1].distribution.values[2], 0.005);
  EXPECT_EQ(m->inputs[2].target, Target::kKnotLevel);
  EXPECT_EQ(m->inputs[2].mode, Mode::kFraction);
  EXPECT_EQ(m->inputs[3].distribution.kind, Distribution::Kind::kNormal);
  EXPECT_DOUBLE_EQ(m->inputs[3].distribution.sd, 0.01);
  EXPECT_DOUBLE_EQ(m->inputs[3].distribution.upper, 0.02);
  EXPECT_EQ(m->inputs[4].target, Target::kTireFriction);
  EXPECT_EQ(m->inputs[4].mode, Mode::kAbsolute);
  EXPECT_EQ(m->inputs[5].target, Target::kImpactLaw);
  EXPECT_EQ(m->inputs[5].distribution.values, (std::vector<double>{1.0, 0.0}));
}

TEST(UncertaintyToml, AbsentTableAndEmptyTable) {
  EXPECT_FALSE(ParseUncertaintyToml("name = 'x'\n").has_value());
  const auto m = ParseUncertaintyToml("[uncertainty]\nsamples = 20\n");
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->inputs.size(), DefaultUncertainty().inputs.size());
  EXPECT_EQ(m->samples, 20);
}

TEST(UncertaintyToml, ErrorsNameFileLineColumnAndKey) {
  EXPECT_EQ(Message("[uncertainty]\n\"step.gap\" = { uniform = [\"1 kg\", \"2 kg\"] }\n").rfind("u.toml:2:", 0), 0u);
  EXPECT_NE(Message("[uncertainty]\n\"step.gap\" = { uniform = [\"1 kg\", \"2 kg\"] }\n").find("uncertainty.\"step.gap\".uniform[0]"), std::string::npos);
  EXPECT_NE(Message("[uncertainty]\n\"step.gapp\" = { uniform = [0, 1] }\n").find("unknown uncertain input"), std::string::npos);
  EXPECT_NE(Message("[uncertainty]\n\"step.gap\" = { uniform = [1, 0] }\n").find("lower 1 > upper 0"), std::string::npos);
  EXPECT_NE(Message("[uncertainty]\n\"step.gap\" = { normal = [0, -1] }\n").find("sd = -1: must be > 0"), std::string::npos);
  EXPECT_NE(Message("[uncertainty]\n\"step.gap\" = { uniform = [0, 1], normal = [0, 1] }\n").find("exactly one"), std::string::npos);
  EXPECT_NE(Message("[uncertainty]\n\"simulation.impact\" = { values = [\"elastic\"] }\n").find("unknown impact law"), std::string::npos);
  EXPECT_NE(Message("[uncertainty]\n\"step.gap\" = { uniform = [0, 1], width = 2 }\n").find("uncertainty.\"step.gap\".width: unknown key"), std::string::npos);
  EXPECT_NE(Message("[uncertainty]\nsamples = 0\n").find("uncertainty.samples: expected an integer >= 1"), std::string::npos);
  EXPECT_NE(Message("[uncertainty]\n\"step.gap\" = { uniform = [0, nan] }\n").find("must be a finite number"), std::string::npos);
}

TEST(UncertaintyToml, TheScenarioReaderLetsTheTableThrough) {
  const std::string path = std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing.toml";
  Scenario plain = LoadScenarioToml(path);
  std::string text = ScenarioToToml(plain) + "\n[uncertainty]\n\"step.gap\" = { uniform = [\"-1 mm\", \"1 mm\"] }\n";
  EXPECT_EQ(ParseScenarioToml(text), plain);
  EXPECT_TRUE(ParseUncertaintyToml(text).has_value());
}

}  // namespace
}  // namespace stepsynth::robust
