// Scenario files: every example parses, every kind of bad input is an error that
// names the file and the key, and writing a scenario back out reads back equal.
#include "core/scenario/scenario_toml.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "core/scenario/scenario_json.hpp"

namespace stepsynth {
namespace {

const std::filesystem::path kExamples = std::filesystem::path(STEPSYNTH_SOURCE_DIR) / "examples";
constexpr double kIn = 0.0254;
constexpr double kLb = 0.45359237;

/// A small valid file; tests change one thing in it.
const std::string kMinimal = R"(
name = "minimal"
[robot]
mass = "4 lb"
wheelbase = "6.75 in"
wheel_radius = "1.5 in"
cog = ["3.25 in", "3 in"]
[slider]
mass = "1.69 lb"
stiffness = 25
rest = "6 in"
height = "7 in"
[profile]
knots = [[0.0, 3.65], [0.63, 3.65], [0.631, -4.8], [0.94, -4.8], [0.941, 0.0]]
)";

/// kMinimal with `from` replaced by `to` (which must occur).
std::string With(std::string_view from, std::string_view to) {
  std::string text = kMinimal;
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}
/// kMinimal with `extra` lines added at the end (inside the last table unless it opens one).
std::string Plus(std::string_view extra) { return kMinimal + std::string(extra) + "\n"; }

/// The message of the std::invalid_argument the text gives.
std::string ErrorOf(const std::string& text) {
  try {
    ParseScenarioToml(text, "bad.toml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "parsed without error:\n" << text;
  return "";
}

#define EXPECT_CONTAINS(haystack, needle)                                        \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos)               \
      << "expected \"" << (needle) << "\" in: " << (haystack)

// ---------------------------------------------------------------- examples

TEST(ScenarioToml, EveryExampleFileParsesAndValidates) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kExamples)) {
    if (entry.path().extension() != ".toml") continue;
    ++count;
    SCOPED_TRACE(entry.path().string());
    Scenario s;
    ASSERT_NO_THROW(s = LoadScenarioToml(entry.path()));
    EXPECT_NO_THROW(Validate(s));
    EXPECT_EQ(s.name, entry.path().stem().string());
  }
  EXPECT_GE(count, 2);
}

TEST(ScenarioToml, ThesisFinalHasTheAppendixBNumbers) {
  const Scenario s = LoadScenarioToml(kExamples / "thesis_final.toml");
  EXPECT_DOUBLE_EQ(s.robot.mass_kg, 4 * kLb);
  EXPECT_DOUBLE_EQ(s.robot.wheelbase_m, 6.75 * kIn);
  EXPECT_DOUBLE_EQ(s.robot.wheel_radius_m, 1.5 * kIn);
  EXPECT_DOUBLE_EQ(s.robot.cog_x_m, 3.25 * kIn);
  EXPECT_DOUBLE_EQ(s.robot.cog_y_m, 3 * kIn);
  EXPECT_DOUBLE_EQ(s.robot.body_height_m, 5 * kIn);
  EXPECT_EQ(s.robot.drive, DriveLayout::kRear);
  EXPECT_DOUBLE_EQ(s.slider.mass_kg, 1.69 * kLb);
  EXPECT_DOUBLE_EQ(s.slider.stiffness_npm, 25);
  EXPECT_DOUBLE_EQ(s.slider.damping_nspm, 1);
  EXPECT_DOUBLE_EQ(s.slider.rail_friction, 0.005);
  EXPECT_DOUBLE_EQ(s.slider.rest_m, 6 * kIn);
  EXPECT_DOUBLE_EQ(s.slider.height_m, 7 * kIn);
  EXPECT_DOUBLE_EQ(s.step.height_m, 1.625 * kIn);
  EXPECT_DOUBLE_EQ(s.start_speed_mps, 0.2);
  EXPECT_EQ(s.profile, AccelerationProfile(
                           {{0.0, 3.65}, {0.63, 3.65}, {0.631, -4.8}, {0.94, -4.8}, {0.941, 0.0}}));
}

TEST(ScenarioToml, ThesisPrelimHasTheTable41Numbers) {
  const Scenario s = LoadScenarioToml(kExamples / "thesis_prelim.toml");
  EXPECT_DOUBLE_EQ(s.robot.mass_kg, 2.01);
  EXPECT_DOUBLE_EQ(s.robot.cog_x_m, 0.0825);
  EXPECT_DOUBLE_EQ(s.robot.cog_y_m, 0.191);
  EXPECT_DOUBLE_EQ(s.robot.wheelbase_m, 0.171);
  EXPECT_DOUBLE_EQ(s.robot.body_height_m, 0.483);
  EXPECT_DOUBLE_EQ(s.slider.mass_kg, 0.77);
  EXPECT_DOUBLE_EQ(s.slider.rest_m, 0.178);
  EXPECT_DOUBLE_EQ(s.slider.height_m, 0.533);
  EXPECT_DOUBLE_EQ(s.slider.stiffness_npm, 26);
  // The template: braking from 0.4 s for 0.31 s.
  EXPECT_DOUBLE_EQ(s.profile.Acceleration(0.2), 3.65);
  EXPECT_DOUBLE_EQ(s.profile.Acceleration(0.6), -4.8);
  EXPECT_DOUBLE_EQ(s.profile.Acceleration(1.0), 0.0);
}

// ---------------------------------------------------------------- defaults

TEST(ScenarioToml, AbsentKeysTakeTheDocumentedDefaults) {
  const Scenario s = ParseScenarioToml(kMinimal);
  const Scenario d;
  EXPECT_EQ(s.name, "minimal");
  EXPECT_DOUBLE_EQ(s.robot.body_height_m, 2 * 3 * kIn);  // 2 a_y
  EXPECT_FALSE(s.robot.inertia_kgm2.has_value());
  EXPECT_DOUBLE_EQ(s.robot.InertiaAboutCog(),
                   4 * kLb * (std::pow(6.75 * kIn, 2) + std::pow(6 * kIn, 2)) / 12);
  EXPECT_EQ(s.robot.drive, d.robot.drive);
  EXPECT_EQ(s.robot.tire_friction, d.robot.tire_friction);
  EXPECT_EQ(s.slider.damping_nspm, d.slider.damping_nspm);
  EXPECT_EQ(s.slider.rail_friction, d.slider.rail_friction);
  EXPECT_DOUBLE_EQ(s.slider.rail_min_m, -6.75 * kIn);  // [-L, 2L]
  EXPECT_DOUBLE_EQ(s.slider.rail_max_m, 2 * 6.75 * kIn);
  EXPECT_EQ(s.slider.locked, false);
  EXPECT_EQ(s.step, d.step);
  EXPECT_EQ(s.start_speed_mps, d.start_speed_mps);
  EXPECT_EQ(s.initial, d.initial);
  EXPECT_EQ(s.simulation, d.simulation);
}

TEST(ScenarioToml, ReadsEveryOptionalKey) {
  const Scenario s = ParseScenarioToml(Plus(R"(
start_speed = "20 cm/s"
[initial]
theta = "2 deg"
delta = "1 cm"
theta_dot = "0.5 rad/s"
delta_dot = 0.1
[step]
height = 0
gap = "1 ft"
[simulation]
model = "thesis"
integrator = "euler"
method = "bdf"
rtol = 1e-6
atol = 1e-9
max_step = "10 ms"
dt = "0.5 ms"
duration = 2
settle_time = 0.25
tip_limit = "60 deg"
nose_limit = 1.0
sample_rate = 0
impact = "simple"
traction_torque = "simple"
friction_smoothing = 1e-3
max_events = 50)"));
  EXPECT_DOUBLE_EQ(s.start_speed_mps, 0.2);
  EXPECT_DOUBLE_EQ(s.initial.theta_rad, 2 * M_PI / 180);
  EXPECT_DOUBLE_EQ(s.initial.delta_m, 0.01);
  EXPECT_DOUBLE_EQ(s.initial.theta_dot_radps, 0.5);
  EXPECT_DOUBLE_EQ(s.step.height_m, 0.0);
  EXPECT_DOUBLE_EQ(s.step.gap_m, 0.3048);
  EXPECT_EQ(s.simulation.model, ModelFamily::kThesis);
  EXPECT_EQ(s.simulation.integrator, IntegratorKind::kEuler);
  EXPECT_EQ(s.simulation.method, CvodeMethod::kBdf);
  EXPECT_DOUBLE_EQ(s.simulation.max_step_s, 0.01);
  EXPECT_DOUBLE_EQ(s.simulation.dt_s, 0.0005);
  EXPECT_DOUBLE_EQ(s.simulation.tip_limit_rad, M_PI / 3);
  EXPECT_EQ(s.simulation.impact, ImpactModel::kSimple);
  EXPECT_EQ(s.simulation.traction_torque, TractionTorque::kSimple);
  EXPECT_EQ(s.simulation.max_events, 50);
}

TEST(ScenarioToml, KnotsMayCarryUnits) {
  const Scenario s = ParseScenarioToml(
      With("knots = [[0.0, 3.65], [0.63, 3.65], [0.631, -4.8], [0.94, -4.8], [0.941, 0.0]]",
           R"(knots = [["0 ms", "0.5 g"], ["630 ms", 3.65]])"));
  ASSERT_EQ(s.profile.knots().size(), 2u);
  EXPECT_DOUBLE_EQ(s.profile.knots()[0].accel_mps2, 0.5 * 9.80665);
  EXPECT_DOUBLE_EQ(s.profile.knots()[1].time_s, 0.63);
}

// ---------------------------------------------------------------- errors

TEST(ScenarioToml, ErrorsStartWithTheSourceAndLine) {
  const std::string msg = ErrorOf(With("mass = \"4 lb\"", "mass = \"-1 kg\""));
  EXPECT_EQ(msg.rfind("bad.toml:4:", 0), 0u) << msg;
}

TEST(ScenarioToml, NegativeMass) {
  const std::string msg = ErrorOf(With("mass = \"1.69 lb\"", "mass = \"-1 kg\""));
  EXPECT_CONTAINS(msg, "slider.mass = -1 kg: must be > 0");
}

TEST(ScenarioToml, NaN) {
  EXPECT_CONTAINS(ErrorOf(With("stiffness = 25", "stiffness = nan")), "slider.stiffness");
  EXPECT_CONTAINS(ErrorOf(With("stiffness = 25", "stiffness = nan")), "finite");
  EXPECT_CONTAINS(ErrorOf(With("stiffness = 25", "stiffness = \"inf N/m\"")), "finite");
  EXPECT_CONTAINS(ErrorOf(With("[0.63, 3.65]", "[0.63, -nan]")), "profile.knots[1][1]");
}

TEST(ScenarioToml, TheCornerLandingOptionsAreCheckedNamingTheField) {
  EXPECT_CONTAINS(ErrorOf(Plus("[simulation]\ncorner_restitution = 1.5")),
                  "simulation.corner_restitution = 1.5: must be in [0, 1] (0 plastic, 1 elastic)");
  EXPECT_CONTAINS(ErrorOf(Plus("[simulation]\ncorner_landing_drive = \"sticky\"")), "simulation.corner_landing_drive");
  const Scenario s = ParseScenarioToml(Plus("[simulation]\ncorner_restitution = 0.2\ncorner_landing_drive = \"held\""));
  EXPECT_EQ(s.simulation.corner_restitution, 0.2);
  EXPECT_EQ(s.simulation.corner_landing_drive, CornerLandingDrive::kHeld);
  const Scenario d = ParseScenarioToml(kMinimal);
  EXPECT_EQ(d.simulation.corner_restitution, 0.0);
  EXPECT_EQ(d.simulation.corner_landing_drive, CornerLandingDrive::kFree);
}

// simulation.corner_landing = "compliant" and its tyre: each value against
// its range, the law's name against the allowed ones, and the combinations
// its tyre force is not modelled with, each naming the key.
TEST(ScenarioToml, TheCompliantCornerLandingIsCheckedNamingTheKeyAndTheAllowedRange) {
  EXPECT_CONTAINS(ErrorOf(Plus("[simulation]\ncorner_landing = \"soft\"")), "simulation.corner_landing");
  EXPECT_CONTAINS(ErrorOf(Plus("[simulation]\ncorner_landing = \"soft\"")), "compliant");
  EXPECT_CONTAINS(ErrorOf(Plus("[simulation]\ncorner_tyre_stiffness = -1")),
                  "simulation.corner_tyre_stiffness = -1 N/m: must be > 0");
  EXPECT_CONTAINS(ErrorOf(Plus("[simulation]\ncorner_tyre_damping_ratio = -0.5")),
                  "simulation.corner_tyre_damping_ratio = -0.5: must be >= 0");
  EXPECT_CONTAINS(ErrorOf(Plus("[simulation]\ncorner_tyre_slip_smoothing = \"0 m/s\"")),
                  "simulation.corner_tyre_slip_smoothing = 0 m/s: must be > 0");
  EXPECT_CONTAINS(ErrorOf(Plus("[simulation]\ncorner_landing = \"compliant\"\ncorner_restitution = 0.2")),
                  "simulation.corner_landing = \"compliant\": needs simulation.corner_restitution = 0");
  EXPECT_CONTAINS(ErrorOf(Plus("[simulation]\ncorner_landing = \"compliant\"\ncorner_landing_drive = \"held\"")),
                  "simulation.corner_landing = \"compliant\": needs simulation.corner_landing_drive = \"free\"");
  const Scenario s = ParseScenarioToml(
      Plus("[simulation]\ncorner_landing = \"compliant\"\ncorner_tyre_stiffness = \"2e5 N/m\"\n"
           "corner_tyre_damping_ratio = 0.3"));
  EXPECT_EQ(s.simulation.corner_landing, CornerLandingLaw::kCompliant);
  EXPECT_EQ(s.simulation.corner_tyre_stiffness_npm, 2e5);
  EXPECT_EQ(s.simulation.corner_tyre_damping_ratio, 0.3);
  const Scenario d = ParseScenarioToml(kMinimal);
  EXPECT_EQ(d.simulation.corner_landing, CornerLandingLaw::kImpact);
  EXPECT_EQ(d.simulation.corner_tyre_stiffness_npm, 1e5) << "MuJoCo's tyre (mujoco/mjcf_export.hpp)";
  EXPECT_EQ(d.simulation.corner_tyre_damping_ratio, 1.0) << "MuJoCo's tyre (mujoco/mjcf_export.hpp)";
}

TEST(ScenarioToml, UnknownKey) {
  const std::string msg = ErrorOf(With("stiffness = 25", "stiffness = 25\nstifness = 25"));
  EXPECT_CONTAINS(msg, "slider.stifness: unknown key (did you mean `slider.stiffness`?); allowed: mass, stiffness, damping");
  EXPECT_EQ(msg.rfind("bad.toml:", 0), 0u) << msg;
}

TEST(ScenarioToml, UnknownKeysSayWhatTheyMayMean) {
  // British spelling: tyre for tire.
  EXPECT_CONTAINS(ErrorOf(With("[robot]", "[robot]\ntyre_friction = 0.9")),
                  "robot.tyre_friction: unknown key (did you mean `robot.tire_friction`?)");
  EXPECT_CONTAINS(ErrorOf(With("stiffness = 25", "stiffness = 25\nMass_ = 1")), "(did you mean `slider.mass`?)");
  // A table misspelt, a table's key at the top level.
  EXPECT_CONTAINS(ErrorOf(Plus("[simulaton]\nduration = 1")), "[simulaton]: unknown table (did you mean `simulation`?)");
  EXPECT_CONTAINS(ErrorOf("tire_friction = 0.9\n" + kMinimal),
                  "tire_friction: unknown key (did you mean `robot.tire_friction`, in [robot]?)");
  // Nothing near: no guess.
  const std::string far = ErrorOf(With("stiffness = 25", "stiffness = 25\ncolour = 1"));
  EXPECT_CONTAINS(far, "slider.colour: unknown key; allowed:");
  EXPECT_EQ(far.find("did you mean"), std::string::npos) << far;
}

TEST(ScenarioToml, UnknownTopLevelKey) {
  EXPECT_CONTAINS(ErrorOf("title = \"x\"\n" + kMinimal), "title: unknown key");
}

TEST(ScenarioToml, UnknownTable) {
  EXPECT_CONTAINS(ErrorOf(Plus("[planar]\nK_tire = 2500")), "[planar]: unknown table");
  // [thesis] is known; its keys are checked like any other table's.
  EXPECT_CONTAINS(ErrorOf(Plus("[thesis]\nK_tire = 2500")), "thesis.K_tire: unknown key");
  EXPECT_CONTAINS(ErrorOf(Plus("[robto]\nmass = 1")), "allowed tables: robot, slider, step");
}

TEST(ScenarioToml, WrongUnit) {
  const std::string msg = ErrorOf(With("wheelbase = \"6.75 in\"", "wheelbase = \"5 kg\""));
  EXPECT_CONTAINS(msg, "robot.wheelbase");
  EXPECT_CONTAINS(msg, "not a unit of length");
  EXPECT_CONTAINS(msg, "m, cm, mm, in, ft");
  EXPECT_CONTAINS(ErrorOf(With("\"3 in\"]", "\"3 lb\"]")), "robot.cog[1]");
}

TEST(ScenarioToml, WrongType) {
  EXPECT_CONTAINS(ErrorOf(With("stiffness = 25", "stiffness = true")),
                  "slider.stiffness: expected a stiffness");
  EXPECT_CONTAINS(ErrorOf(Plus("[simulation]\nmax_events = 1.5")),
                  "simulation.max_events: expected an integer");
  EXPECT_CONTAINS(ErrorOf(With("rest = \"6 in\"", "rest = \"6 in\"\nlocked = \"yes\"")),
                  "slider.locked: expected a boolean");
  EXPECT_CONTAINS(ErrorOf(With("cog = [\"3.25 in\", \"3 in\"]", "cog = \"3 in\"")),
                  "robot.cog: expected an array of two lengths");
  EXPECT_CONTAINS(ErrorOf(With("name = \"minimal\"", "name = 3")), "name: expected a string");
  EXPECT_CONTAINS(ErrorOf("step = 3\n" + kMinimal), "step: expected a table");
}

TEST(ScenarioToml, UnknownEnumerationValueListsTheAllowedOnes) {
  const std::string msg = ErrorOf(With("cog = [", "drive = \"4wd\"\ncog = ["));
  EXPECT_CONTAINS(msg, "robot.drive = \"4wd\": unknown value; allowed: \"rear\", \"front\", \"all\"");
  EXPECT_CONTAINS(ErrorOf(Plus("[simulation]\nintegrator = \"rk4\"")), "\"cvode\", \"euler\"");
}

TEST(ScenarioToml, NonIncreasingKnotTimes) {
  const std::string msg = ErrorOf(With("[0.631, -4.8]", "[0.63, -4.8]"));
  EXPECT_CONTAINS(msg, "profile.knots[2]");
  EXPECT_CONTAINS(msg, "strictly increasing");
  EXPECT_EQ(msg.rfind("bad.toml:14:", 0), 0u) << msg;
}

TEST(ScenarioToml, BothKnotsAndTemplate) {
  EXPECT_CONTAINS(ErrorOf(Plus("accel = 3.0")), "not both");
}

TEST(ScenarioToml, NeitherKnotsNorTemplate) {
  const std::string msg = ErrorOf(With(
      "knots = [[0.0, 3.65], [0.63, 3.65], [0.631, -4.8], [0.94, -4.8], [0.941, 0.0]]",
      "start_speed = 0.2"));
  EXPECT_CONTAINS(msg, "profile: missing the drive profile");
}

TEST(ScenarioToml, TemplateNeedsItsRequiredKeys) {
  const std::string msg = ErrorOf(With(
      "knots = [[0.0, 3.65], [0.63, 3.65], [0.631, -4.8], [0.94, -4.8], [0.941, 0.0]]",
      "accel = 3.65\naccel_time = 0.63\nbrake = -4.8"));
  EXPECT_CONTAINS(msg, "profile.brake_time: missing required key");
}

TEST(ScenarioToml, SliderRestOutsideTheRail) {
  const std::string msg =
      ErrorOf(With("rest = \"6 in\"", "rest = \"6 in\"\nrail = [\"-3 in\", \"5 in\"]"));
  EXPECT_CONTAINS(msg, "slider.rest");
  EXPECT_CONTAINS(msg, "must be within slider.rail");
}

TEST(ScenarioToml, InitialDeltaOutsideTheRail) {
  EXPECT_CONTAINS(ErrorOf(Plus("[initial]\ndelta = \"20 in\"")), "initial.delta");
}

TEST(ScenarioToml, StepLowerThanTheWheelRadius) {
  const std::string msg = ErrorOf(Plus("[step]\nheight = \"1 in\""));
  EXPECT_CONTAINS(msg, "step.height");
  EXPECT_CONTAINS(msg, "rigid model does not cover");
  EXPECT_EQ(msg.rfind("bad.toml:16:", 0), 0u) << msg;  // the line of step.height
}

TEST(ScenarioToml, StepTallerThanTheWheelbase) {
  const std::string msg = ErrorOf(Plus("[step]\nheight = \"7 in\""));
  EXPECT_CONTAINS(msg, "step.height");
  EXPECT_CONTAINS(msg, "robot.wheelbase");
}

TEST(ScenarioToml, FlatGroundIsAllowed) {
  EXPECT_NO_THROW(ParseScenarioToml(Plus("[step]\nheight = 0")));
}

TEST(ScenarioToml, MissingRequiredKey) {
  EXPECT_CONTAINS(ErrorOf(With("wheel_radius = \"1.5 in\"\n", "")),
                  "robot.wheel_radius: missing required key");
  EXPECT_CONTAINS(ErrorOf(With("cog = [\"3.25 in\", \"3 in\"]\n", "")),
                  "robot.cog: missing required key");
  EXPECT_CONTAINS(ErrorOf(With("stiffness = 25\n", "")), "slider.stiffness: missing required key");
}

TEST(ScenarioToml, MissingRequiredTable) {
  const std::string no_slider = With(
      "[slider]\nmass = \"1.69 lb\"\nstiffness = 25\nrest = \"6 in\"\nheight = \"7 in\"\n", "");
  EXPECT_CONTAINS(ErrorOf(no_slider), "slider: missing required table [slider]");
}

TEST(ScenarioToml, OtherRangeChecks) {
  EXPECT_CONTAINS(ErrorOf(Plus("[simulation]\nrtol = 0")), "simulation.rtol = 0: must be in (0, 1)");
  EXPECT_CONTAINS(ErrorOf(Plus("[simulation]\ndt = 10")), "simulation.dt");  // > duration (6 s)
  EXPECT_CONTAINS(ErrorOf(Plus("[simulation]\ntip_limit = \"100 deg\"")), "simulation.tip_limit");
  EXPECT_CONTAINS(ErrorOf(With("rest = \"6 in\"", "rest = \"6 in\"\nstop_restitution = 1.5")),
                  "slider.stop_restitution");
  EXPECT_CONTAINS(ErrorOf(With("cog = [", "tire_friction = 0\ncog = [")), "robot.tire_friction");
  EXPECT_CONTAINS(ErrorOf(Plus("[step]\ngap = -1")), "step.gap = -1 m: must be >= 0");
}

TEST(ScenarioToml, SyntaxErrorIsARuntimeErrorWithTheLine) {
  try {
    ParseScenarioToml("[robot\nmass = 1", "broken.toml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("broken.toml:1:", 0), 0u) << e.what();
  }
}

TEST(ScenarioToml, MissingFileIsARuntimeErrorNamingThePath) {
  try {
    LoadScenarioToml("/nonexistent/dir/scenario.toml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_CONTAINS(e.what(), "/nonexistent/dir/scenario.toml");
  }
}

// ---------------------------------------------------------------- round trip

TEST(ScenarioToml, RoundTripOfEveryExampleIsExact) {
  for (const char* name : {"thesis_final.toml", "thesis_prelim.toml"}) {
    SCOPED_TRACE(name);
    const Scenario s = LoadScenarioToml(kExamples / name);
    const std::string text = ScenarioToToml(s);
    Scenario back;
    ASSERT_NO_THROW(back = ParseScenarioToml(text, "round_trip.toml")) << text;
    EXPECT_EQ(back, s) << text;
    EXPECT_EQ(ScenarioToToml(back), text);
  }
}

TEST(ScenarioToml, SliderInclinationIsAnAngleInDegreesOrRadiansAndDefaultsToAHorizontalRail) {
  EXPECT_EQ(ParseScenarioToml(kMinimal).slider.inclination_rad, 0.0);
  EXPECT_DOUBLE_EQ(ParseScenarioToml(With("rest = \"6 in\"", "rest = \"6 in\"\ninclination = \"10 deg\"")).slider.inclination_rad,
                   10.0 * M_PI / 180.0);
  EXPECT_EQ(ParseScenarioToml(With("rest = \"6 in\"", "rest = \"6 in\"\ninclination = \"-0.25 rad\"")).slider.inclination_rad,
            -0.25);
  Scenario s = ParseScenarioToml(kMinimal);
  s.slider.inclination_rad = 0.1 + 0.2;  // not a short decimal
  EXPECT_EQ(ParseScenarioToml(ScenarioToToml(s)).slider.inclination_rad, s.slider.inclination_rad);
}

TEST(ScenarioToml, SliderInclinationOfAVerticalRailOrBeyondOrNaNIsRejectedNamingTheFieldAndTheRange) {
  for (const char* bad : {"\"90 deg\"", "\"-90 deg\"", "\"120 deg\"", "2.0", "nan"}) {
    const std::string msg = ErrorOf(With("rest = \"6 in\"", std::string("rest = \"6 in\"\ninclination = ") + bad));
    EXPECT_CONTAINS(msg, "slider.inclination");
    EXPECT_CONTAINS(msg, "(-90, 90) deg");
  }
  EXPECT_NO_THROW(ParseScenarioToml(With("rest = \"6 in\"", "rest = \"6 in\"\ninclination = \"89 deg\"")));
}

TEST(ScenarioToml, RoundTripKeepsEveryNonDefaultField) {
  Scenario s = ParseScenarioToml(kMinimal);
  s.name = "quote \" and \\ backslash";
  s.robot.inertia_kgm2 = 0.0032;
  s.robot.drive = DriveLayout::kAll;
  s.robot.tire_friction = 1.1;
  s.slider.locked = true;
  s.slider.inertia_kgm2 = 1e-4;
  s.slider.stop_restitution = 0.3;
  s.step = {0.05, 0.25};
  s.start_speed_mps = 0.1 + 0.2;  // not a short decimal
  s.initial = {0.01, 0.02, -0.3, 0.0};  // a welded slider has no rail speed (CheckInitial)
  s.simulation.model = ModelFamily::kThesis;
  s.simulation.integrator = IntegratorKind::kEuler;
  s.simulation.method = CvodeMethod::kBdf;
  s.simulation.impact = ImpactModel::kSimple;
  s.simulation.traction_torque = TractionTorque::kSimple;
  s.simulation.rtol = 1e-7;
  s.simulation.duration_s = 4;
  s.simulation.max_events = 77;
  s.profile = AccelerationProfile::FromTemplate(3.0, 0.5, -4.0, 0.3, 0.5);
  const Scenario back = ParseScenarioToml(ScenarioToToml(s));
  EXPECT_EQ(back, s) << ScenarioToToml(s);
}

// ---------------------------------------------------------------- issue 14

TEST(ScenarioToml, ErrorsPointAtTheNodeOfTheKeyTheCheckNames) {
  // A cross check (initial.theta against the flip limits) points at [initial] theta.
  const std::string msg = ErrorOf(Plus("[initial]\ntheta = \"180 deg\""));
  EXPECT_EQ(msg.rfind("bad.toml:16:9: initial.theta", 0), 0u) << msg;
  EXPECT_CONTAINS(ErrorOf(Plus("[initial]\ntheta = \"81 deg\"")), "strictly inside the flip limits");
  EXPECT_CONTAINS(ErrorOf(Plus("[simulation]\nsample_rate = 1e9")), "simulation.max_samples");
  EXPECT_CONTAINS(ErrorOf(Plus("[simulation]\nmax_step = 1e-300")), "simulation.max_step");
  EXPECT_CONTAINS(ErrorOf(With("mass = \"1.69 lb\"", "mass = \"1e9 lb\"")), "slider.mass");
  EXPECT_CONTAINS(ErrorOf(With("height = \"7 in\"", "height = \"2147483648 in\"")), "slider.height");
  EXPECT_CONTAINS(ErrorOf(With("stiffness = 25", "stiffness = 25\ndamping = 2147483647")), "slider.damping");
  EXPECT_CONTAINS(ErrorOf(Plus("[simulation]\nmax_events = 4294967297")), "simulation.max_events = 4294967297");
  EXPECT_CONTAINS(ErrorOf(With("height = \"7 in\"", "height = \"7 i n\"")), "one token");
}

TEST(ScenarioToml, TheTemplateBrakeIsAMagnitude) {
  const std::string knots = "knots = [[0.0, 3.65], [0.63, 3.65], [0.631, -4.8], [0.94, -4.8], [0.941, 0.0]]";
  const std::string tmpl = "accel = 3.65\naccel_time = 0.63\nbrake = 4.8\nbrake_time = 0.31\n";
  const Scenario s = ParseScenarioToml(With(knots, tmpl));
  EXPECT_DOUBLE_EQ(s.profile.Acceleration(0.8), -4.8);
  const std::string msg = ErrorOf(With(knots, "accel = 3.65\naccel_time = 0.63\nbrake = -4.8\nbrake_time = 0.31\n"));
  EXPECT_CONTAINS(msg, "profile.brake = -4.8 m/s^2: is the braking deceleration, a magnitude >= 0");
  EXPECT_CONTAINS(msg, "write 4.8");
}

TEST(ScenarioToml, BudgetKeysAreRead) {
  const Scenario s = ParseScenarioToml(Plus("[simulation]\nduration = 3\nmax_steps = 20000\nmax_wall_time = \"500 ms\"\nmax_samples = 999"));
  EXPECT_EQ(s.simulation.max_steps, 20000);
  EXPECT_DOUBLE_EQ(s.simulation.max_wall_time_s, 0.5);
  EXPECT_EQ(s.simulation.max_samples, 999);
}

// The [drivetrain] table (docs/model.md section 10): its keys with units, and
// every bad value an error naming the key and what is allowed.
TEST(ScenarioToml, TheDrivetrainTableIsReadWithUnits) {
  const Scenario s = ParseScenarioToml(Plus(
      "[drivetrain]\nwheel_mass = \"60 g\"\ngear_ratio = 18\nrotor_inertia = \"8 g cm^2\"\n"
      "stall_torque = \"60 mN m\"\nfree_speed = \"16000 rpm\"\ncurrent_limit = 30\ntorque_constant = 0.002"));
  EXPECT_DOUBLE_EQ(s.drivetrain.wheel_mass_kg, 0.06);
  EXPECT_DOUBLE_EQ(s.drivetrain.WheelInertia(1.5 * kIn), 0.5 * 0.06 * 1.5 * kIn * 1.5 * kIn);
  EXPECT_DOUBLE_EQ(s.drivetrain.gear_ratio, 18.0);
  EXPECT_DOUBLE_EQ(s.drivetrain.rotor_inertia_kgm2, 8e-7);
  EXPECT_DOUBLE_EQ(*s.drivetrain.stall_torque_nm, 0.06);
  EXPECT_NEAR(*s.drivetrain.free_speed_radps, 16000.0 * 2.0 * M_PI / 60.0, 1e-9);
  EXPECT_DOUBLE_EQ(*s.drivetrain.current_limit_a, 30.0);
  EXPECT_DOUBLE_EQ(*s.drivetrain.torque_constant_nmpa, 0.002);
  EXPECT_DOUBLE_EQ(ParseScenarioToml(Plus("[drivetrain]\nstall_torque = \"10 oz in\"")).drivetrain.stall_torque_nm.value(),
                   10.0 * kLb / 16.0 * 9.80665 * kIn);
  // No table: the ideal drive.
  EXPECT_TRUE(ParseScenarioToml(kMinimal).drivetrain.IsIdeal(1.5 * kIn));
  EXPECT_TRUE(ParseScenarioToml(kMinimal).drivetrain == Drivetrain{});
}

TEST(ScenarioToml, BadDrivetrainInputNamesTheKeyAndTheRange) {
  EXPECT_CONTAINS(ErrorOf(Plus("[drivetrain]\nwheel_inertia = \"-1 g cm^2\"")),
                  "drivetrain.wheel_inertia = -1e-07 kg m^2: must be >= 0");
  EXPECT_CONTAINS(ErrorOf(Plus("[drivetrain]\nrotor_inertia = -1e-6")), "drivetrain.rotor_inertia = -1e-06 kg m^2: must be >= 0");
  EXPECT_CONTAINS(ErrorOf(Plus("[drivetrain]\ngear_ratio = 0")), "drivetrain.gear_ratio = 0: must be > 0");
  EXPECT_CONTAINS(ErrorOf(Plus("[drivetrain]\nstall_torque = nan")), "drivetrain.stall_torque");
  EXPECT_CONTAINS(ErrorOf(Plus("[drivetrain]\nstall_torque = nan")), "finite");
  EXPECT_CONTAINS(ErrorOf(Plus("[drivetrain]\nstall_torque = \"0.5 kg\"")), "N m, mN m, N cm, oz in");
  EXPECT_CONTAINS(ErrorOf(Plus("[drivetrain]\nstall_torqe = 0.1")),
                  "drivetrain.stall_torqe: unknown key (did you mean `drivetrain.stall_torque`?)");
  EXPECT_CONTAINS(ErrorOf(Plus("[drivetrain]\nfree_speed = \"1000 rpm\"")),
                  "drivetrain.free_speed: needs drivetrain.stall_torque");
  EXPECT_CONTAINS(ErrorOf(Plus("[drivetrain]\ncurrent_limit = 10")),
                  "drivetrain.current_limit: needs drivetrain.torque_constant");
  EXPECT_CONTAINS(ErrorOf(Plus("[drivetrain]\nwheel_mass = \"1 kg\"")), "drivetrain.wheel_mass = 1 kg");
  EXPECT_CONTAINS(ErrorOf(Plus("[drivetrain]\nstall_torque = 0.1\n[simulation]\nmodel = \"thesis\"")),
                  "supported by simulation.model = \"rigid\" only");
}

// drivetrain.servo_time_constant (docs/model.md section 10, "The speed servo"):
// a time in (0, 10] s with units; unset, the ideal drive; refused where it is
// not modelled (the slip drive, a phased profile, the thesis's equations).
TEST(ScenarioToml, TheServoTimeConstantIsReadValidatedAndRefusedWhereNotModelled) {
  EXPECT_DOUBLE_EQ(ParseScenarioToml(Plus("[drivetrain]\nservo_time_constant = \"5 ms\"")).drivetrain.servo_time_constant_s.value(),
                   0.005);
  EXPECT_DOUBLE_EQ(ParseScenarioToml(Plus("[drivetrain]\nservo_time_constant = 0.02")).drivetrain.servo_time_constant_s.value(),
                   0.02);
  EXPECT_FALSE(ParseScenarioToml(kMinimal).drivetrain.servo_time_constant_s.has_value());
  EXPECT_FALSE(ParseScenarioToml(Plus("[drivetrain]\nservo_time_constant = 0.005")).drivetrain.IsIdeal(1.5 * kIn));
  EXPECT_CONTAINS(ErrorOf(Plus("[drivetrain]\nservo_time_constant = 0")), "drivetrain.servo_time_constant = 0 s: must be > 0");
  EXPECT_CONTAINS(ErrorOf(Plus("[drivetrain]\nservo_time_constant = -0.005")), "drivetrain.servo_time_constant = -0.005 s");
  EXPECT_CONTAINS(ErrorOf(Plus("[drivetrain]\nservo_time_constant = nan")), "finite");
  EXPECT_CONTAINS(ErrorOf(Plus("[drivetrain]\nservo_time_constant = inf")), "drivetrain.servo_time_constant");
  EXPECT_CONTAINS(ErrorOf(Plus("[drivetrain]\nservo_time_constant = \"5 kg\"")), "drivetrain.servo_time_constant");
  Scenario slip = ParseScenarioToml(Plus("[drivetrain]\nservo_time_constant = 0.005"));
  slip.robot.traction = Traction::kSlip;
  FieldError error;
  EXPECT_FALSE(IsValid(slip, &error));
  EXPECT_EQ(error.key, "drivetrain.servo_time_constant");
  EXPECT_CONTAINS(error.message, "drivetrain.servo_time_constant: not modelled with robot.traction = \"slip\"");
  Scenario phased = ParseScenarioToml(Plus("[drivetrain]\nservo_time_constant = 0.005"));
  phased.drive_phases.resize(1);
  const std::vector<FieldError> errors = CheckScenario(phased);
  EXPECT_TRUE(std::any_of(errors.begin(), errors.end(), [](const FieldError& e) {
    return e.message.find("not modelled with a phased drive") != std::string::npos;
  }));
  EXPECT_CONTAINS(ErrorOf(Plus("[drivetrain]\nservo_time_constant = 0.005\n[simulation]\nmodel = \"thesis\"")),
                  "supported by simulation.model = \"rigid\" only");
}

// The scenario loader goes through the one input reader (io/toml_reader),
// so a device is refused before anything is read from it.
TEST(ScenarioToml, LoadingADeviceIsAnErrorNotAHang) {
  EXPECT_THROW(LoadScenarioToml("/dev/zero"), std::runtime_error);
}

}  // namespace
}  // namespace stepsynth
