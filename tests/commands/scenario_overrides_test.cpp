// commands/scenario_overrides.hpp: overrides by key are read as the file's own
// keys (units, ranges, unknown keys), the simulate options stand for their
// simulation.* keys, and a bad name or a key through a non-table is InputError.
#include "commands/scenario_overrides.hpp"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "commands/input_error.hpp"
#include "core/scenario/scenario_toml.hpp"

namespace stepsynth::commands {
namespace {

const std::string kClimbing = std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing.toml";

std::string ErrorOf(const toml::table& overrides) {
  try {
    LoadScenarioWithOverrides(kClimbing, overrides);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

TEST(ScenarioOverrides, NoOverridesReadsTheFileAsTheLoaderDoes) {
  EXPECT_EQ(LoadScenarioWithOverrides(kClimbing, {}), LoadScenarioToml(kClimbing));
}

TEST(ScenarioOverrides, KeysTakeUnitsAndOptionNamesStandForTheirKeys) {
  const toml::table overrides{{"slider.mass", "300 g"}, {"duration", 2.5}, {"integrator", "cvode"},
                              {"rate", 50}, {"step.height", "2 in"}, {"name", "changed"}};
  const Scenario s = LoadScenarioWithOverrides(kClimbing, overrides);
  Scenario expected = LoadScenarioToml(kClimbing);
  expected.slider.mass_kg = 0.3;
  expected.simulation.duration_s = 2.5;
  expected.simulation.integrator = IntegratorKind::kCvode;
  expected.simulation.sample_rate_hz = 50;
  expected.step.height_m = 2 * 0.0254;
  expected.name = "changed";
  EXPECT_EQ(s, expected);
  EXPECT_EQ(OverrideKey("dt"), "simulation.dt");
  EXPECT_EQ(OverrideKey("slider.mass"), "slider.mass");
}

TEST(ScenarioOverrides, AMissingTableIsCreated) {
  // climbing.toml has no [initial] table.
  const Scenario s = LoadScenarioWithOverrides(kClimbing, toml::table{{"initial.theta", "1 deg"}});
  EXPECT_NEAR(s.initial.theta_rad, 1.0 * 3.14159265358979323846 / 180.0, 1e-15);
}

TEST(ScenarioOverrides, BadOverridesAreErrorsNamingTheKey) {
  EXPECT_NE(ErrorOf(toml::table{{"slider.mass", -1}}).find("slider.mass = -1 kg: must be > 0"), std::string::npos);
  EXPECT_NE(ErrorOf(toml::table{{"slider.mas", 1}}).find("slider.mas: unknown key (did you mean `slider.mass`?)"),
            std::string::npos);
  EXPECT_NE(ErrorOf(toml::table{{"slider.mass", "3 m"}}).find("not a unit of mass"), std::string::npos)
      << ErrorOf(toml::table{{"slider.mass", "3 m"}});
  EXPECT_THROW(LoadScenarioWithOverrides(kClimbing, toml::table{{"speed", 1}}), InputError);
  EXPECT_THROW(LoadScenarioWithOverrides(kClimbing, toml::table{{"name.x", 1}}), InputError);
  // A message for an override names the file but no line: the value is not in it.
  const std::string msg = ErrorOf(toml::table{{"slider.mass", -1}});
  EXPECT_EQ(msg.rfind(kClimbing + ": slider.mass", 0), 0u) << msg;
}

TEST(ScenarioOverrides, ADocumentIsReadAsAFile) {
  toml::table doc = toml::parse_file(kClimbing);
  EXPECT_EQ(ScenarioFromDocument(doc, "<dict>", {}), LoadScenarioToml(kClimbing));
  doc.erase("robot");
  try {
    ScenarioFromDocument(doc, "<dict>", {});
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("<dict>: robot: missing required table [robot]", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace stepsynth::commands
