// Trigger thresholds, delays and phase levels as design parameters
// (problems/phase_parameters.cpp, DesignSpace, the problem-file reader), for
// both questions.
#include "problems/phase_parameters.hpp"

#include <fstream>
#include <numbers>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "core/sim/hybrid_simulator.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "problems/climb_problem.hpp"
#include "problems/design_space.hpp"
#include "problems/problem_spec.hpp"

namespace stepsynth::problems {
namespace {

const std::string kTriggered = std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing_triggered.toml";
constexpr double kA = 6.864655;  // climbing_triggered.toml's levels, m/s^2

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "expected \"" << (needle) << "\" in: " << (haystack)

TEST(PhaseParameters, TheKeysLastPartNamesTheQuantityAndItsDimension) {
  ASSERT_NE(FindParameter("phases.approach.range_below"), nullptr);
  EXPECT_EQ(FindParameter("phases.approach.range_below")->dimension, Dimension::kLength);
  EXPECT_EQ(FindParameter("phases.x.pitch_above")->dimension, Dimension::kAngle);
  EXPECT_EQ(FindParameter("phases.x.pitch_rate_below")->dimension, Dimension::kAngularSpeed);
  EXPECT_EQ(FindParameter("phases.x.elapsed")->dimension, Dimension::kTime);
  EXPECT_EQ(FindParameter("phases.x.delay")->phase, PhaseMember::kDelay);
  EXPECT_EQ(FindParameter("phases.x.accel")->phase, PhaseMember::kLevel);
  EXPECT_EQ(FindParameter("phases.x.front_touchdown"), nullptr) << "a contact trigger has no threshold";
  EXPECT_EQ(FindParameter("phases..accel"), nullptr);
  EXPECT_EQ(FindParameter("slider.height")->phase, PhaseMember::kNone);
}

TEST(PhaseParameters, ApplyWritesThresholdsDelaysAndLevelsKeepingTheRampsContinuous) {
  const Scenario base = LoadScenarioToml(kTriggered);
  const DesignSpace space(base,
                          {{"phases.approach.range_below", 0.30, 0.40, 0.383},
                           {"phases.accelerate.delay", 0.0, 0.02, 0.0},
                           {"phases.accelerate.accel", 0.0, 7.0, kA},
                           {"phases.brake.elapsed", 0.1, 0.3, 0.2085}},
                          RailRule{});
  const Scenario sc = space.Apply({0.35, 0.004, 5.0, 0.25});
  EXPECT_DOUBLE_EQ(sc.drive_phases[0].until->threshold, 0.35);
  EXPECT_DOUBLE_EQ(sc.drive_phases[1].until->delay_s, 0.004);
  EXPECT_DOUBLE_EQ(sc.drive_phases[1].level.Acceleration(0.1), 5.0);
  EXPECT_DOUBLE_EQ(sc.drive_phases[2].level.Acceleration(0.0), 5.0) << "the brake's ramp starts from the new level";
  EXPECT_DOUBLE_EQ(sc.drive_phases[2].level.Acceleration(0.1), -kA);
  EXPECT_DOUBLE_EQ(sc.drive_phases[2].until->threshold, 0.25);
  EXPECT_NO_THROW(Validate(sc));
  EXPECT_TRUE(space.has_phases());
  EXPECT_DOUBLE_EQ(PhasesPeakAbs(sc.drive_phases), kA);
  EXPECT_DOUBLE_EQ(PeakDriveAccel(sc), kA) << "a phased scenario's peak is in its phases";
  Scenario clock = LoadScenarioToml(std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing.toml");
  EXPECT_DOUBLE_EQ(PeakDriveAccel(clock), kA);
}

TEST(PhaseParameters, WrongPhaseParametersAreErrorsNamingTheKey) {
  const Scenario base = LoadScenarioToml(kTriggered);
  auto error = [&](const std::string& key) -> std::string {
    try {
      DesignSpace(base, {{key, 0.0, 1.0, 0.5}}, RailRule{});
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_CONTAINS(error("phases.cruise.accel"), "no drive phase \"cruise\"");
  EXPECT_CONTAINS(error("phases.approach.pitch_above"), "ends on range_below, not pitch_above");
  EXPECT_CONTAINS(error("phases.coast.delay"), "phase \"coast\" has no trigger");
  Scenario clock = base;
  clock.drive_phases.clear();
  clock.profile = AccelerationProfile({{0.0, 1.0}});
  EXPECT_THROW(DesignSpace(clock, {{"phases.approach.range_below", 0.3, 0.4, 0.35}}, RailRule{}),
               std::invalid_argument);
}

TEST(PhaseParameters, TheSquaredObjectiveIntegratesTheTimedPhases) {
  Scenario sc = LoadScenarioToml(kTriggered);
  // accelerate 0.274 s at a, brake 0.2085 s (1 ms ramp a -> -a), re-accelerate 0.201 s (1 ms ramp -a -> 5).
  const double ramp = [](double a, double b) { return 1e-3 * (a * a + a * b + b * b) / 3.0; }(kA, -kA);
  const double ramp2 = 1e-3 * (kA * kA - kA * 5.0 + 25.0) / 3.0;
  const double expected = kA * kA * 0.274 + ramp + kA * kA * 0.2075 + ramp2 + 25.0 * 0.200 + 1e-3 * 25.0 / 3.0;
  EXPECT_NEAR(PhasesIntegralOfSquare(sc.drive_phases), expected, 1e-9);
  sc.drive_phases[1].until = Trigger{TriggerKind::kPitchAbove, 0.1, 0.0, 0.0};
  EXPECT_THROW(PhasesIntegralOfSquare(sc.drive_phases), std::invalid_argument) << "no duration known";
  sc.drive_phases[1].timeout_s = 0.3;
  EXPECT_NEAR(PhasesIntegralOfSquare(sc.drive_phases), expected + kA * kA * (0.3 - 0.274), 1e-9);
}

std::string WriteProblem(const std::string& body) {
  const std::string path = ::testing::TempDir() + "/phase_problem.toml";
  std::ofstream(path) << "base = \"" << kTriggered << "\"\n" << body;
  return path;
}

TEST(PhaseParameters, BothQuestionsReadPhaseVariablesFromProblemFiles) {
  const std::string vars =
      "[variables]\n\"slider.height\" = [\"6 in\", \"12 in\"]\n"
      "\"phases.approach.range_below\" = [\"0.3 m\", \"0.45 m\"]\n"
      "\"phases.accelerate.delay\" = [\"0 ms\", \"20 ms\"]\n"
      "\"phases.accelerate.accel\" = [\"0.3 g\", \"0.75 g\"]\n"
      "\"phases.brake.accel\" = [\"-0.75 g\", \"-0.3 g\"]\n";
  const std::string limits = "[requirements]\naccel_limit = \"0.75 g\"\nbrake_limit = \"0.75 g\"\n";
  for (Question q : {Question::kShortestSlider, Question::kMinAccel}) {
    const ProblemSpec spec = LoadProblemToml(WriteProblem(limits + vars), q);
    const DesignSpace space = spec.Space();
    ASSERT_EQ(space.free().size(), 5u);
    auto initial = [&](const std::string& key) {
      for (const DesignParameter& p : space.free())
        if (p.key == key) return p.initial;
      return -1e9;
    };
    EXPECT_DOUBLE_EQ(initial("phases.approach.range_below"), 0.383) << "the base scenario's threshold";
    EXPECT_DOUBLE_EQ(initial("phases.accelerate.accel"), kA);
    EXPECT_DOUBLE_EQ(initial("phases.brake.accel"), -kA);
    const ClimbProblem problem(space, spec.objective, spec.requirements);
    const std::vector<double> x = space.InitialPoint();
    const optimize::Evaluation e = problem.Evaluate(x);
    EXPECT_TRUE(e.ok) << e.message;
    if (q == Question::kMinAccel) { EXPECT_DOUBLE_EQ(problem.ObjectiveAt(x), kA); }
    if (q == Question::kShortestSlider) { EXPECT_DOUBLE_EQ(problem.ObjectiveAt(x), 9.743 * 0.0254); }
    EXPECT_EQ(e.constraints.at(0), 0.0) << "the base design climbs: the `climbed` constraint is met";
  }
}

TEST(PhaseParameters, ProblemFileErrorsNameTheKey) {
  auto error = [](const std::string& body, Question q = Question::kShortestSlider) -> std::string {
    try {
      LoadProblemToml(WriteProblem(body), q);
    } catch (const std::exception& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_CONTAINS(error("[variables]\n\"phases.nope.accel\" = [0, 1]\n"), "no drive phase \"nope\"");
  EXPECT_CONTAINS(error("[variables]\n\"phases.approach.elapsed\" = [0.1, 1]\n"), "ends on range_below");
  EXPECT_CONTAINS(error("[variables]\n\"phases.accelerate.accel\" = [\"0 g\", \"0.9 g\"]\n"),
                  "exceeds the requirements' limits");
  EXPECT_CONTAINS(error("[variables]\n\"profile.accel\" = [0, 1, 0.5]\n\"profile.accel_time\" = 0.2\n"
                        "\"profile.brake\" = 1\n\"profile.brake_time\" = 0.2\n\"profile.after\" = 0\n"
                        "\"profile.after_time\" = 0.2\n"),
                  "profile.phases would be lost");
  EXPECT_CONTAINS(error("[variables]\n\"phases.approach.range_below\" = [0.3, 0.4]\n", Question::kMinAccel),
                  "min-accel moves the profile");
}

}  // namespace
}  // namespace stepsynth::problems
