// profile.phases in scenario files: read, validated with the key named, and
// written back by ScenarioToToml to exactly the same Scenario.
#include "core/scenario/drive_phases_toml.hpp"

#include <numbers>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "core/scenario/scenario_toml.hpp"

namespace stepsynth {
namespace {

const std::string kBase = R"(
[robot]
mass = "4 lb"
wheelbase = "6.75 in"
wheel_radius = "1.5 in"
cog = ["3.25 in", "3 in"]
[slider]
mass = "2.68 lb"
stiffness = 149.12
damping = 1.763
rest = "9.01 in"
height = "9.743 in"
[step]
height = "1.625 in"
gap = "0.5 m"
[profile]
start_speed = 0.098
)";

const std::string kPhases = R"(
[[profile.phases]]
name = "approach"
accel = 0.0
until = { range_below = "0.386 m", delay = "5 ms", noise = "2 mm" }
[[profile.phases]]
name = "accelerate"
accel = "0.7 g"
until = { pitch_above = "10 deg", delay = "5 ms" }
timeout = "0.6 s"
[[profile.phases]]
name = "brake"
knots = [[0.0, 6.86], ["1 ms", -6.86]]
until = { contact = "front_touchdown" }
[[profile.phases]]
name = "coast"
accel = 0
)";

TEST(DrivePhasesToml, ReadsPhasesWithTriggersDelaysNoiseAndTimeouts) {
  const Scenario s = ParseScenarioToml(kBase + kPhases, "phases.toml");
  ASSERT_EQ(s.drive_phases.size(), 4u);
  EXPECT_TRUE(s.profile.knots().empty());
  const DrivePhase& approach = s.drive_phases[0];
  EXPECT_EQ(approach.name, "approach");
  ASSERT_TRUE(approach.until);
  EXPECT_EQ(approach.until->kind, TriggerKind::kRangeBelow);
  EXPECT_DOUBLE_EQ(approach.until->threshold, 0.386);
  EXPECT_DOUBLE_EQ(approach.until->delay_s, 0.005);
  EXPECT_DOUBLE_EQ(approach.until->noise, 0.002);
  EXPECT_FALSE(approach.Ends() && std::isfinite(approach.timeout_s));
  const DrivePhase& accelerate = s.drive_phases[1];
  EXPECT_EQ(accelerate.until->kind, TriggerKind::kPitchAbove);
  EXPECT_NEAR(accelerate.until->threshold, 10.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_DOUBLE_EQ(accelerate.timeout_s, 0.6);
  EXPECT_DOUBLE_EQ(accelerate.level.Acceleration(0.3), 0.7 * 9.80665);
  EXPECT_EQ(s.drive_phases[2].until->kind, TriggerKind::kFrontTouchdown);
  EXPECT_EQ(s.drive_phases[2].level.knots().size(), 2u);
  EXPECT_FALSE(s.drive_phases[3].until);
}

TEST(DrivePhasesToml, RoundTripsExactly) {
  const Scenario s = ParseScenarioToml(kBase + kPhases, "phases.toml");
  const std::string text = ScenarioToToml(s);
  EXPECT_NE(text.find("phases = ["), std::string::npos) << text;
  EXPECT_EQ(text.find("knots = [\n"), std::string::npos) << "no profile knots beside the phases";
  EXPECT_EQ(ParseScenarioToml(text, "written.toml"), s) << text;
}

void ExpectError(const std::string& text, const std::string& fragment) {
  try {
    ParseScenarioToml(text, "bad.toml");
    ADD_FAILURE() << "accepted: " << text;
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(DrivePhasesToml, BadPhasesNameTheKey) {
  ExpectError(kBase + "knots = [[0, 1]]\n" + kPhases, "not two of them");
  ExpectError(kBase + "[[profile.phases]]\nname = \"a\"\naccel = 1\nuntil = { pitch_above = 0.1 }\n",
              "profile.phases[0].until");  // the last phase must be open-ended
  ExpectError(kBase + "[[profile.phases]]\nname = \"a\"\naccel = 1\nuntil = { pitch_above = 0.1, elapsed = 1 }\n"
                      "[[profile.phases]]\nname = \"b\"\naccel = 0\n",
              "exactly one trigger");
  ExpectError(kBase + "[[profile.phases]]\nname = \"a\"\naccel = 1\nuntil = { elapsed = 1, delay = -1 }\n"
                      "[[profile.phases]]\nname = \"b\"\naccel = 0\n",
              "profile.phases[0].until.delay");
  ExpectError(kBase + "[[profile.phases]]\nname = \"a\"\naccel = 1\nuntil = { contact = \"nose\" }\n"
                      "[[profile.phases]]\nname = \"a\"\naccel = 0\n",
              "contact");
  ExpectError(kBase + "[[profile.phases]]\nname = \"a\"\naccel = 1\ntimeout = 1\n"
                      "[[profile.phases]]\nname = \"a\"\naccel = 0\n",
              "profile.phases[1].name");
}

}  // namespace
}  // namespace stepsynth
