// `stepsynth sensitivities` through the binary (commands/sensitivity_run.hpp):
// the JSON's layout, the template profile's keys, the ranked table, the
// check against whole runs, and bad input (an unknown --wrt key, an output
// path that cannot be written) as exit 2 with nothing written.
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using stepsynth::testing::CliRun;
using stepsynth::testing::ReadFile;

class SensitivitiesTest : public stepsynth::testing::CliTest {
 protected:
  SensitivitiesTest() : CliTest("stepsynth_sensitivities") {}
  std::string Example(const std::string& name) const { return std::string(STEPSYNTH_SOURCE_DIR) + "/examples/" + name; }
};

TEST_F(SensitivitiesTest, TheJsonHoldsEveryMarginEventTimeAndTheEndStateWithAGradientPerKey) {
  const fs::path json = dir_ / "s.json";
  const CliRun r = Run("sensitivities '" + Example("climbing.toml") + "' --json '" + json.string() +
                       "' --wrt slider.mass,profile.accel,step.gap");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(json));
  EXPECT_EQ(j["kind"], "sensitivities");
  EXPECT_TRUE(j.contains("scenario"));
  for (const char* m : {"climb_margin", "front_clearance", "rear_clearance", "tip_margin", "nose_margin",
                        "travel_margin", "traction_margin", "end_time", "end.theta"}) {
    ASSERT_TRUE(j["outputs"].contains(m)) << m;
    EXPECT_EQ(j["outputs"][m]["gradient"].size(), 3u) << m;
  }
  ASSERT_FALSE(j["event_sequence"].empty());
  for (const auto& e : j["event_sequence"]) {
    ASSERT_TRUE(j["outputs"].contains(e["output"].get<std::string>())) << e;
    EXPECT_EQ(j["outputs"][e["output"].get<std::string>()]["value"], e["t"]);
  }
  // The first event, the front lift-off under the first level, comes earlier with more of it.
  const std::string first = j["event_sequence"][0]["output"];
  EXPECT_EQ(j["event_sequence"][0]["name"], "front_liftoff");
  EXPECT_LT(j["outputs"][first]["gradient"]["profile.accel"].get<double>(), 0.0);
  // The ranked table names the margins.
  EXPECT_NE(r.out.find("climb_margin"), std::string::npos) << r.out;
}

TEST_F(SensitivitiesTest, TheCheckAgainstWholeRunsAgreesOnTheClimbingExample) {
  const fs::path json = dir_ / "s.json";
  const CliRun r = Run("sensitivities '" + Example("climbing.toml") + "' --check --json '" + json.string() +
                       "' --wrt slider.height,profile.start_speed");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(json));
  int stable = 0;
  for (const auto& c : j["check"]) {
    if (!c["stable"].get<bool>() || c["relative_error"].is_null()) continue;
    ++stable;
    EXPECT_LT(c["relative_error"].get<double>(), 1e-3) << c;
  }
  EXPECT_GT(stable, 3);
}

TEST_F(SensitivitiesTest, FastIsTheStepJacobianRouteWithForwardDifferencesAndRk4AndTheJsonSaysSo) {
  const std::string wrt = "' --wrt slider.mass,profile.accel,step.gap";
  const fs::path fast = dir_ / "fast.json", spelled = dir_ / "spelled.json", plain = dir_ / "plain.json";
  ASSERT_EQ(Run("sensitivities '" + Example("climbing.toml") + "' --fast --json '" + fast.string() + wrt).exit_code, 0);
  ASSERT_EQ(Run("sensitivities '" + Example("climbing.toml") +
                "' --variational step-jacobians --differences forward --segment-scheme rk4 --json '" +
                spelled.string() + wrt)
                .exit_code,
            0);
  ASSERT_EQ(Run("sensitivities '" + Example("climbing.toml") + "' --json '" + plain.string() + wrt).exit_code, 0);
  const nlohmann::json f = nlohmann::json::parse(ReadFile(fast)), s = nlohmann::json::parse(ReadFile(spelled)),
                       p = nlohmann::json::parse(ReadFile(plain));
  EXPECT_EQ(f["outputs"], s["outputs"]);  // the same route, so the same bits
  EXPECT_EQ(f["options"], s["options"]);
  EXPECT_EQ(f["options"]["route"], "step-jacobians");
  EXPECT_EQ(f["options"]["central"], false);
  EXPECT_EQ(f["options"]["segment_scheme"], "rk4");
  EXPECT_EQ(p["options"]["route"], "stages");
  EXPECT_EQ(p["options"]["central"], true);
  EXPECT_NE(f["outputs"], p["outputs"]);  // another route: other rounding
  // An explicit option refines the preset.
  const fs::path central = dir_ / "central.json";
  ASSERT_EQ(Run("sensitivities '" + Example("climbing.toml") + "' --fast --differences central --json '" +
                central.string() + wrt)
                .exit_code,
            0);
  EXPECT_EQ(nlohmann::json::parse(ReadFile(central))["options"]["central"], true);
}

TEST_F(SensitivitiesTest, FastAndTheExactGridReferenceTogetherAreBadInput) {
  const fs::path json = dir_ / "s.json";
  const CliRun r =
      Run("sensitivities '" + Example("climbing.toml") + "' --fast --exact-grid-central --json '" + json.string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--fast"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(json));
}

TEST_F(SensitivitiesTest, AnUnknownKeyIsBadInputWithTheNearestKeyAndNothingIsWritten) {
  const fs::path json = dir_ / "s.json";
  const CliRun r = Run("sensitivities '" + Example("climbing.toml") + "' --json '" + json.string() +
                       "' --wrt slider.mas");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("did you mean `slider.mass`"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(json));
}

TEST_F(SensitivitiesTest, AnOutputOverTheScenarioFileIsRefusedBeforeAnyWork) {
  const fs::path scenario = dir_ / "climbing.toml";
  fs::copy_file(Example("climbing.toml"), scenario);
  const std::string before = ReadFile(scenario);
  const CliRun r = Run("sensitivities '" + scenario.string() + "' --json '" + scenario.string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(ReadFile(scenario), before);
}

}  // namespace
