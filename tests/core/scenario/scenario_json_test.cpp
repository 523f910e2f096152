// The JSON echo of a scenario (core/scenario/scenario_json.cpp): the TOML file's keys,
// SI numbers, every key of the field table, the profile always as knots.
#include "core/scenario/scenario_json.hpp"

#include <filesystem>
#include <string>
#include <string_view>

#include <gtest/gtest.h>

#include "core/scenario/scenario_schema.hpp"
#include "core/scenario/scenario_toml.hpp"

namespace stepsynth {
namespace {

const std::filesystem::path kExamples = std::filesystem::path(STEPSYNTH_SOURCE_DIR) / "examples";
constexpr double kIn = 0.0254;
constexpr double kLb = 0.45359237;

TEST(ScenarioJson, UsesTheTomlKeysInSi) {
  const Scenario s = LoadScenarioToml(kExamples / "thesis_final.toml");
  const nlohmann::json j = ScenarioToJson(s);
  EXPECT_EQ(j["name"], "thesis_final");
  EXPECT_DOUBLE_EQ(j["robot"]["mass"].get<double>(), 4 * kLb);
  EXPECT_DOUBLE_EQ(j["robot"]["cog"][1].get<double>(), 3 * kIn);
  EXPECT_TRUE(j["robot"]["inertia"].is_null());
  EXPECT_DOUBLE_EQ(j["robot"]["inertia_used"].get<double>(), s.robot.InertiaAboutCog());
  EXPECT_EQ(j["robot"]["drive"], "rear");
  EXPECT_DOUBLE_EQ(j["slider"]["rail"][0].get<double>(), -3 * kIn);
  EXPECT_DOUBLE_EQ(j["step"]["height"].get<double>(), 1.625 * kIn);
  EXPECT_EQ(j["profile"]["knots"].size(), 5u);
  EXPECT_DOUBLE_EQ(j["profile"]["knots"][2][1].get<double>(), -4.8);
  EXPECT_DOUBLE_EQ(j["profile"]["start_speed"].get<double>(), 0.2);
  EXPECT_EQ(j["simulation"]["impact"], "frictional");
  EXPECT_EQ(j["simulation"]["max_events"], 1000);
}

TEST(ScenarioJson, HasEveryKeyOfTheFieldTable) {
  const nlohmann::json j = ScenarioToJson(Scenario{});
  for (const FieldSpec& f : ScenarioFields()) {
    if (f.kind == FieldKind::kTemplate) {
      EXPECT_FALSE(j["profile"].contains(std::string(f.Name()))) << f.key << ": the profile is written as knots";
      continue;
    }
    // Written only for a phased profile (a default scenario is clock-timed);
    // its JSON echo is tested in tests/core/scenario/drive_phases_toml_test.cpp.
    if (f.key == std::string_view("profile.phases")) continue;
    const bool found = f.Section().empty() ? j.contains(std::string(f.key))
                                           : j.contains(std::string(f.Section())) &&
                                                 j[std::string(f.Section())].contains(std::string(f.Name()));
    EXPECT_TRUE(found) << f.key;
  }
}

TEST(ScenarioJson, ATemplateProfileIsWrittenAsItsKnots) {
  Scenario s;
  s.profile = AccelerationProfile::FromTemplate(3.0, 0.5, 4.0, 0.3, 0.5);
  const nlohmann::json j = ScenarioToJson(s);
  ASSERT_EQ(j["profile"]["knots"].size(), s.profile.knots().size());
  for (std::size_t i = 0; i < s.profile.knots().size(); ++i) {
    EXPECT_DOUBLE_EQ(j["profile"]["knots"][i][0].get<double>(), s.profile.knots()[i].time_s);
    EXPECT_DOUBLE_EQ(j["profile"]["knots"][i][1].get<double>(), s.profile.knots()[i].accel_mps2);
  }
}

}  // namespace
}  // namespace stepsynth
