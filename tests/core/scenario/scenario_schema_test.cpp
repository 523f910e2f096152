// The field table: it matches the README's scenario reference key for key,
// every key is written by ScenarioToToml and read back equal, and the ranges
// of issue 14 reject the inputs that made no physical sense.
#include "core/scenario/scenario_schema.hpp"

#include <fstream>
#include <functional>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "core/scenario/scenario_toml.hpp"

namespace stepsynth {
namespace {

const std::string kSource = STEPSYNTH_SOURCE_DIR;

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The keys of the README's "Scenario reference" table (rows "| `key` |").
std::set<std::string> ReadmeScenarioKeys() {
  const std::string readme = ReadText(kSource + "/README.md");
  const size_t begin = readme.find("## Scenario reference");
  const size_t end = readme.find("\n## ", begin + 1);
  EXPECT_NE(begin, std::string::npos);
  const std::string section = readme.substr(begin, end - begin);
  std::set<std::string> keys;
  const std::regex row(R"(\n\| `([a-z_]+(\.[a-z_]+)?)` \|)");
  for (auto it = std::sregex_iterator(section.begin(), section.end(), row); it != std::sregex_iterator(); ++it) {
    keys.insert((*it)[1].str());
  }
  return keys;
}

TEST(ScenarioSchema, EveryTableKeyIsInTheReadmeAndViceVersa) {
  const std::set<std::string> readme = ReadmeScenarioKeys();
  std::set<std::string> table;
  for (const FieldSpec& f : ScenarioFields()) table.insert(std::string(f.key));
  for (const std::string& k : table) EXPECT_TRUE(readme.count(k)) << k << " is not in README's scenario reference";
  for (const std::string& k : readme) EXPECT_TRUE(table.count(k)) << k << " is in README but not in the field table";
  EXPECT_GE(table.size(), 60u);
}

TEST(ScenarioSchema, TheReportUnitTableIsTheFieldTables) {
  const std::string units = ReadText(kSource + "/report/web/format.js");
  for (const FieldSpec& f : ScenarioFields()) {
    if (f.kind == FieldKind::kTemplate) continue;  // not in the result's scenario echo
    std::string entry = "\"";
    entry.append(f.key).append("\": \"").append(DisplayUnit(f)).append("\",");
    EXPECT_NE(units.find(entry), std::string::npos) << "report/web/format.js lacks " << entry;
  }
}

TEST(ScenarioSchema, EveryKeyIsUniqueAndResolves) {
  std::set<std::string_view> seen;
  for (const FieldSpec& f : ScenarioFields()) {
    EXPECT_TRUE(seen.insert(f.key).second) << f.key;
    EXPECT_EQ(FindField(f.key), &f);
    EXPECT_NE(std::string(f.doc), "") << f.key;
  }
  EXPECT_EQ(FindField("slider.colour"), nullptr);
}

TEST(ScenarioSchema, EveryMemberIsReadThroughAConstAccessorToTheSameMember) {
  Scenario s;
  const Scenario& c = s;
  for (const FieldSpec& f : ScenarioFields()) {
    switch (f.kind) {
      case FieldKind::kString: EXPECT_EQ(f.read_text(c), f.text(s)) << f.key; break;
      case FieldKind::kQuantity: EXPECT_EQ(f.read_number(c), f.number(s)) << f.key; break;
      case FieldKind::kOptionalQuantity: EXPECT_EQ(f.read_optional(c), f.optional(s)) << f.key; break;
      case FieldKind::kPair:
        EXPECT_EQ(f.read_number(c), f.number(s)) << f.key;
        EXPECT_EQ(f.read_second(c), f.second(s)) << f.key;
        break;
      case FieldKind::kBool: EXPECT_EQ(f.read_flag(c), f.flag(s)) << f.key; break;
      default: break;  // integers and enums have get/set functions; knots, template and phases none
    }
  }
}

TEST(ScenarioSchema, DefaultScenarioIsInsideEveryRange) {
  const Scenario s;
  for (const FieldSpec& f : ScenarioFields()) {
    if (f.kind == FieldKind::kQuantity) {
      EXPECT_TRUE(f.range.Contains(f.Number(s))) << f.key;
    }
  }
  EXPECT_TRUE(IsValid(s));
}

/// A scenario with every stored key away from its default.
Scenario EveryKeyChanged() {
  Scenario s;
  s.name = "every key";
  for (const FieldSpec& f : ScenarioFields()) {
    switch (f.kind) {
      case FieldKind::kQuantity: *f.number(s) = f.range.Contains(1.5 * f.Number(s)) ? 1.5 * f.Number(s) : 0.7 * f.Number(s); break;
      case FieldKind::kOptionalQuantity: *f.optional(s) = 0.3; break;
      case FieldKind::kBool: *f.flag(s) = !*f.flag(s); break;
      case FieldKind::kInteger: f.set_integer(s, f.get_integer(s) + 7); break;
      case FieldKind::kEnum: f.set_enum(s, static_cast<int>(f.enum_names.size()) - 1); break;
      default: break;
    }
  }
  s.robot.cog_x_m = 0.08;
  s.robot.cog_y_m = 0.07;
  s.slider.rail_min_m = -0.1;
  s.slider.rail_max_m = 0.3;
  s.simulation.sample_rate_hz = 100;
  s.profile = AccelerationProfile({{0.0, 2.0}, {0.5, -3.0}});
  return s;
}

TEST(ScenarioSchema, EveryKeyIsWrittenAndReadBackEqual) {
  Scenario s = EveryKeyChanged();
  // A drivetrain is refused with the thesis model and its limit with tyre
  // slip (both changed here): its keys' round trip is the next test's.
  s.drivetrain = Drivetrain{};
  // The compliant corner landing is refused with the thesis model, corner
  // restitution, held landings and tyre slip (all changed here): its keys'
  // round trip is ScenarioToml.TheCompliantCornerLandingIsChecked...'s.
  s.simulation.corner_landing = CornerLandingLaw::kImpact;
  const std::string text = ScenarioToToml(s);
  for (const FieldSpec& f : ScenarioFields()) {
    // Phases exclude knots: their round trip is tests/core/scenario/drive_phases_toml_test.cpp.
    if (f.kind == FieldKind::kTemplate || f.kind == FieldKind::kPhases || f.Section().empty()) continue;
    if (f.Section() == "drivetrain") continue;
    EXPECT_NE(text.find(std::string("\n") + std::string(f.Name()) + " = "), std::string::npos) << f.key;
  }
  Scenario back;
  try {
    back = ParseScenarioToml(text, "every_key.toml");
  } catch (const std::invalid_argument& e) {
    FAIL() << "the changed scenario is not valid: " << e.what();
  }
  EXPECT_EQ(back, s) << text;
}

TEST(ScenarioSchema, EveryDrivetrainKeyIsWrittenAndReadBackEqual) {
  Scenario s = EveryKeyChanged();
  s.simulation.model = ModelFamily::kRigid;
  s.robot.traction = Traction::kRolling;
  s.simulation.corner_landing = CornerLandingLaw::kImpact;  // refused beside spinning wheels (above)
  const std::string text = ScenarioToToml(s);
  for (const FieldSpec& f : ScenarioFields())
    if (f.Section() == "drivetrain")
      EXPECT_NE(text.find(std::string("\n") + std::string(f.Name()) + " = "), std::string::npos) << f.key;
  Scenario back;
  try {
    back = ParseScenarioToml(text, "every_drivetrain_key.toml");
  } catch (const std::invalid_argument& e) {
    FAIL() << "the changed scenario is not valid: " << e.what();
  }
  EXPECT_FALSE(back.drivetrain.IsIdeal(back.robot.wheel_radius_m));
  EXPECT_EQ(back, s) << text;
}

std::string ErrorOf(const std::function<void(Scenario&)>& change) {
  Scenario s;
  change(s);
  FieldError e;
  if (IsValid(s, &e)) return "no error";
  return e.key + " | " + e.message;
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "expected \"" << (needle) << "\" in: " << (haystack)

TEST(ScenarioSchema, ErrorsAreStructuredWithTheKey) {
  Scenario s;
  s.slider.mass_kg = -1;
  s.step.gap_m = -1;
  const std::vector<FieldError> errors = CheckScenario(s);
  ASSERT_GE(errors.size(), 2u);
  EXPECT_EQ(errors[0].key, "slider.mass");
  EXPECT_EQ(errors[0].message, "slider.mass = -1 kg: must be > 0");
  EXPECT_EQ(errors.back().key, "step.gap");
  try {
    Validate(s);
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.error().key, "slider.mass");
  }
}

TEST(ScenarioSchema, StepsAndTolerancesThatNeverFinishAreRejected) {
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.simulation.max_step_s = 1e-300; }), "simulation.max_step");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.simulation.dt_s = 1e-300; }), "simulation.dt");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.simulation.atol = 1e-300; }), ">= 1e-14");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.simulation.rtol = 1e-15; }), "simulation.rtol");
  EXPECT_EQ(ErrorOf([](Scenario& s) { s.simulation.atol = 1e-14; }), "no error");
}

TEST(ScenarioSchema, MassesAndMagnitudesOutsideTheirWindowsAreRejected) {
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.slider.mass_kg = 1e-6; }), "the ratio must be in [0.0001, 10000]");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.robot.mass_kg = 1e-9 * 0.45359237; }), "robot.mass = 4.53592e-10 kg: below the physical lower bound 1e-06 kg");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.robot.mass_kg = 1e-5; }), "slider.mass");  // the ratio
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.slider.mass_kg = 1e9 * 0.45359237; }), "slider.mass");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.slider.damping_nspm = 2147483647; }), "slider.damping");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.slider.height_m = 2147483648 * 0.0254; }), "must be <= 100 m");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.profile = AccelerationProfile({{0.0, 1e308}}); }), "profile.knots[0]");
}

TEST(ScenarioSchema, SamplesBeyondTheBudgetAreRejectedBeforeAnyAllocation) {
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.simulation.sample_rate_hz = 1e9; }), "simulation.sample_rate");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.simulation.duration_s = 1e5; }), "more than simulation.max_samples");
  EXPECT_EQ(ErrorOf([](Scenario& s) { s.simulation.duration_s = 1e5; s.simulation.sample_rate_hz = 0; }), "no error");
}

TEST(ScenarioSchema, AnInitialStateBeyondTheFlipLimitsIsRejected) {
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.initial.theta_rad = 180 * kDeg; }), "initial.theta");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.initial.theta_rad = 81 * kDeg; }), "strictly inside the flip limits");
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.initial.theta_rad = -80 * kDeg; }), "initial.theta");
  EXPECT_EQ(ErrorOf([](Scenario& s) { s.initial.theta_rad = 79 * kDeg; }), "no error");
}

TEST(ScenarioSchema, AStartInAContactTheRobotCannotHaveIsRejected) {
  // gap = 0: the front wheel would start touching the riser (a guard exactly
  // zero at t = 0, which no integrator reports: the wheel passed through it).
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.step.gap_m = 0.0; }), "step.gap | step.gap = 0 m: the front wheel would start touching the riser");
  EXPECT_EQ(ErrorOf([](Scenario& s) { s.step.gap_m = 0.0; s.step.height_m = 0.0; }), "no error");  // flat ground
  EXPECT_EQ(ErrorOf([](Scenario& s) { s.step.gap_m = 1e-6; }), "no error");
  // A welded slider does not move on its rail.
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.slider.locked = true; s.initial.delta_dot_mps = 0.1; }),
                  "initial.delta_dot | initial.delta_dot = 0.1 m/s: slider.locked = true welds");
  // A slider on an end stop cannot start moving into it (an impact at t = 0).
  auto at_rear_stop = [](Scenario& s) { s.initial.delta_m = s.slider.DeltaAtRearStop(); };
  auto at_front_stop = [](Scenario& s) { s.initial.delta_m = s.slider.DeltaAtFrontStop(); };
  EXPECT_CONTAINS(ErrorOf([&](Scenario& s) { at_rear_stop(s); s.initial.delta_dot_mps = 0.2; }),
                  "initial.delta_dot | initial.delta_dot = 0.2 m/s: the slider starts on its rear end stop");
  EXPECT_CONTAINS(ErrorOf([&](Scenario& s) { at_front_stop(s); s.initial.delta_dot_mps = -0.2; }),
                  "the slider starts on its front end stop");
  EXPECT_EQ(ErrorOf([&](Scenario& s) { at_rear_stop(s); s.initial.delta_dot_mps = -0.2; }), "no error");  // leaving it
  EXPECT_EQ(ErrorOf([&](Scenario& s) { at_front_stop(s); s.initial.delta_dot_mps = 0.0; }), "no error");
}

TEST(ScenarioSchema, TheThesisModelNeedsAForwardStartSpeed) {
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.simulation.model = ModelFamily::kThesis; s.start_speed_mps = -10; }),
                  "profile.start_speed");
  EXPECT_EQ(ErrorOf([](Scenario& s) { s.start_speed_mps = -10; }), "no error");  // rigid: drives away
  EXPECT_CONTAINS(ErrorOf([](Scenario& s) { s.start_speed_mps = -1000; }), "profile.start_speed");
}

TEST(ScenarioSchema, TheThesisModelRejectsTiresThatCannotCarryTheRobot) {
  auto heavy = [](Scenario& s) {
    s.simulation.model = ModelFamily::kThesis;
    s.slider.mass_kg = 100;
  };
  EXPECT_CONTAINS(ErrorOf(heavy), "thesis.tire_stiffness | thesis.tire_stiffness = 2500 N/m: the static tire deflection");
  EXPECT_EQ(ErrorOf([&](Scenario& s) { heavy(s); s.thesis.tire_stiffness_npm = 1e6; }), "no error");
  EXPECT_EQ(ErrorOf([](Scenario& s) { s.slider.mass_kg = 100; }), "no error");  // rigid wheels
}

TEST(ScenarioSchema, BudgetsAreFileKeys) {
  const Scenario s = ParseScenarioToml(ScenarioToToml(Scenario{}) + "", "x");
  EXPECT_EQ(s.simulation.max_steps, Scenario{}.simulation.max_steps);
  std::string text = ScenarioToToml(Scenario{});
  text.replace(text.find("max_steps = 1000000"), 19, "max_steps = 5000");
  text.replace(text.find("max_wall_time = 0.0"), 19, "max_wall_time = 2.5");
  EXPECT_EQ(ParseScenarioToml(text, "x").simulation.max_steps, 5000);
  EXPECT_EQ(ParseScenarioToml(text, "x").simulation.max_wall_time_s, 2.5);
  text.replace(text.find("max_steps = 5000"), 16, "max_steps = 0");
  EXPECT_THROW(ParseScenarioToml(text, "x"), std::invalid_argument);
}

}  // namespace
}  // namespace stepsynth
