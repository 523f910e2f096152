// Sensor noise and delays of drive-phase triggers as uncertain inputs
// (robust/uncertainty.cpp: trigger.noise, trigger.delay).
#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/scenario/scenario_toml.hpp"
#include "robust/uncertainty.hpp"
#include "robust/uncertainty_toml.hpp"

namespace stepsynth::robust {
namespace {

Scenario Triggered() {
  return LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing_triggered.toml");
}

std::vector<std::string> Names(const SampleSpace& s) {
  std::vector<std::string> out;
  for (const Parameter& p : s.parameters()) out.push_back(p.name);
  return out;
}

TEST(UncertaintyTriggers, TheDefaultSetMovesEachNoisyTriggerByItsOwnNoise) {
  const Scenario sc = Triggered();  // approach: range_below 0.383 m, noise 2 mm; the others are clock-timed
  const SampleSpace space(sc, DefaultUncertainty());
  // The phases' durations, time-out and levels scatter like a knot profile's
  // (robust/phase_uncertainty.hpp); the range trigger by its noise.
  EXPECT_EQ(Names(space), (std::vector<std::string>{
                              "step.gap", "profile.knot_time[approach.timeout]", "profile.knot_time[accelerate]",
                              "profile.knot_time[brake]", "profile.knot_time[reaccelerate]",
                              "profile.knot_level[accelerate]", "profile.knot_level[brake]",
                              "profile.knot_level[reaccelerate]", "robot.tire_friction", "trigger.noise[approach]"}));
  const std::size_t noise = 9;
  const Parameter& p = space.parameters()[noise];
  EXPECT_DOUBLE_EQ(p.noise, 0.002);
  EXPECT_DOUBLE_EQ(p.nominal, 0.383);
  std::vector<double> draws, applied;
  double lo = 1.0, hi = 0.0;
  for (std::uint64_t i = 0; i < 500; ++i) {
    space.Draw(7, i, draws);
    space.AppliedValues(sc, draws, applied);
    EXPECT_DOUBLE_EQ(applied[noise], 0.383 + 0.002 * draws[noise]);
    lo = std::min(lo, applied[noise]);
    hi = std::max(hi, applied[noise]);
    Scenario out;
    space.Apply(sc, applied, out);
    EXPECT_DOUBLE_EQ(out.drive_phases[0].until->threshold, applied[noise]);
  }
  EXPECT_GE(lo, 0.383 - 3 * 0.002);
  EXPECT_LE(hi, 0.383 + 3 * 0.002);
  EXPECT_LT(lo, 0.383 - 0.002) << "500 draws of a normal reach beyond one sd";
  EXPECT_GT(hi, 0.383 + 0.002);
  std::vector<double> again;
  space.Draw(7, 3, draws);
  space.Draw(7, 3, again);
  EXPECT_EQ(draws, again) << "deterministic: (seed, index, name) only";
}

TEST(UncertaintyTriggers, AClockTimedScenarioGetsNoTriggerParameters) {
  Scenario sc = LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing.toml");
  const SampleSpace space(sc, DefaultUncertainty());
  for (const std::string& name : Names(space)) EXPECT_EQ(name.rfind("trigger.", 0), std::string::npos) << name;
}

TEST(UncertaintyTriggers, DelaysOfSensedTriggersAndContactJitter) {
  Scenario sc = Triggered();
  sc.drive_phases[1].until = Trigger{TriggerKind::kFrontTouchdown, 0.0, 0.004, 0.003};  // contact: noise in s
  const auto model = ParseUncertaintyToml(
      "[uncertainty]\n\"trigger.delay\" = { uniform = [\"-4 ms\", \"10 ms\"] }\n"
      "\"trigger.noise\" = { normal = [0, 1], truncate = [-3, 3] }\n");
  ASSERT_TRUE(model.has_value());
  const SampleSpace space(sc, *model);
  // The [uncertainty] table's keys come in sorted order: noise, then delay.
  EXPECT_EQ(Names(space), (std::vector<std::string>{"trigger.noise[approach]", "trigger.noise[accelerate]",
                                                    "trigger.delay[approach]", "trigger.delay[accelerate]"}));
  std::vector<double> applied;
  space.AppliedValues(sc, std::vector<double>{0.5, -2.0, 0.002, 0.001}, applied);
  EXPECT_DOUBLE_EQ(applied[0], 0.383 + 0.001);
  EXPECT_DOUBLE_EQ(applied[1], 0.0) << "a contact's jitter never acts before the contact";
  EXPECT_DOUBLE_EQ(applied[2], 0.005 + 0.002);
  EXPECT_DOUBLE_EQ(applied[3], 0.004 + 0.001);
  Scenario out;
  space.Apply(sc, applied, out);
  EXPECT_DOUBLE_EQ(out.drive_phases[0].until->delay_s, 0.007);
  EXPECT_DOUBLE_EQ(out.drive_phases[0].until->threshold, 0.384);
  EXPECT_DOUBLE_EQ(out.drive_phases[1].until->delay_s, 0.005 - 0.004) << "the jitter adds to the drawn delay";
  space.AppliedValues(sc, std::vector<double>{0.0, -3.0, 0.0, -0.004}, applied);
  space.Apply(sc, applied, out);
  EXPECT_DOUBLE_EQ(out.drive_phases[1].until->delay_s, 0.0) << "never below 0";
}

TEST(UncertaintyTriggers, ImpossibleDelaysAndModesAreErrorsNamingTheKey) {
  const Scenario sc = Triggered();
  const auto negative = ParseUncertaintyToml("[uncertainty]\n\"trigger.delay\" = { uniform = [\"-6 ms\", \"0 ms\"] }\n");
  try {
    SampleSpace space(sc, *negative);
    ADD_FAILURE() << "a delay below 0 must be an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("trigger.delay[approach]"), std::string::npos) << e.what();
  }
  const auto fraction =
      ParseUncertaintyToml("[uncertainty]\n\"trigger.noise\" = { uniform = [-1, 1], mode = \"fraction\" }\n");
  EXPECT_THROW(SampleSpace(sc, *fraction), std::invalid_argument);
  Scenario fewer = sc;
  const SampleSpace space(sc, DefaultUncertainty());
  fewer.drive_phases.pop_back();
  Scenario out;
  EXPECT_THROW(space.Apply(fewer, std::vector<double>{0.0, 0.8, 0.383}, out), std::invalid_argument);
}

}  // namespace
}  // namespace stepsynth::robust
