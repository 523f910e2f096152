// Problem files under hostile input (issue 14): wrong types, wrapping
// integers, requirements out of range and degenerate problems are errors
// naming the file, the line and the key.
#include "problems/problem_spec.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>

#include <gtest/gtest.h>

namespace stepsynth::problems {
namespace {

const std::string kBase = std::string(STEPSYNTH_SOURCE_DIR) + "/examples/climbing.toml";
const std::string kVariables = "[variables]\n\"slider.height\" = [\"5 in\", \"12 in\"]\n";

std::string ErrorOf(const std::string& body, const std::string& base = kBase) {
  // One directory per test: ctest runs the tests of this binary in parallel processes.
  const std::string dir = ::testing::TempDir() + "/problem_spec_test_" +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/hostile_problem.toml";
  std::ofstream(path) << "base = \"" << base << "\"\n" << body;
  try {
    LoadProblemToml(path, Question::kShortestSlider);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "expected \"" << (needle) << "\" in: " << (haystack)

ProblemSpec Load(const std::string& body) {
  const std::string dir = ::testing::TempDir() + "/problem_spec_test_" +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/problem.toml";
  std::ofstream(path) << "base = \"" << kBase << "\"\n" << body;
  return LoadProblemToml(path, Question::kShortestSlider);
}

TEST(ProblemSpec, TheDefaultBudgetIsCountedAndTheWallClockOnlyACap) {
  // Robust (the default question): no cap in all, the stages' own counts.
  const ProblemSpec robust = Load(kVariables);
  ASSERT_TRUE(robust.robust.enabled());
  EXPECT_EQ(robust.solver.max_evaluations, kUnboundedEvaluations);
  EXPECT_GT(robust.robust_synthesis.nominal_evaluations, 0);
  EXPECT_GT(robust.robust_synthesis.robust_evaluations, 0);
  EXPECT_DOUBLE_EQ(robust.solver.max_time_s, 7200.0) << "a cap far above the counts' 450 s";
  // Nominal: a count of evaluations in all, under the same cap.
  const ProblemSpec nominal = Load("[requirements]\nsuccess_probability = 0\n" + kVariables);
  EXPECT_EQ(nominal.solver.max_evaluations, 250000);
  EXPECT_DOUBLE_EQ(nominal.solver.max_time_s, 7200.0);
  // What a file says is kept, as before.
  const ProblemSpec given = Load(kVariables + "[solver]\nmax_evaluations = 500\nmax_time = 60\n");
  EXPECT_EQ(given.solver.max_evaluations, 500);
  EXPECT_DOUBLE_EQ(given.solver.max_time_s, 60.0);
}

TEST(ProblemSpec, WrongTypesInTheSolverTableAreErrors) {
  EXPECT_CONTAINS(ErrorOf(kVariables + "[solver]\nmax_evaluations = \"10\"\n"),
                  "hostile_problem.toml:5:19: solver.max_evaluations: expected an integer");
  EXPECT_CONTAINS(ErrorOf(kVariables + "[solver]\nseed = \"abc\"\n"), "solver.seed: expected an integer");
  EXPECT_CONTAINS(ErrorOf(kVariables + "[solver]\npolish = \"no\"\n"), "solver.polish = \"no\": must be \"gradient\"");
  EXPECT_CONTAINS(ErrorOf(kVariables + "[solver]\npolish = 3\n"), "solver.polish = a non-string value: must be");
  EXPECT_CONTAINS(ErrorOf(kVariables + "[solver]\npolish = \"slsqp\"\n"),
                  "solver.polish = \"slsqp\": must be \"gradient\", \"ipopt\", \"mma\" or \"cobyla\"");
  EXPECT_CONTAINS(ErrorOf(kVariables + "[solver]\nmax_time = \"5 s\"\n"), "solver.max_time: expected a number");
  EXPECT_CONTAINS(ErrorOf(kVariables + "[solver]\nbackend = 3\n"), "solver.backend");
}

TEST(ProblemSpec, EveryPolishNameSelectsItsMethod) {
  const std::string dir = ::testing::TempDir() + "/problem_spec_test_polish";
  std::filesystem::create_directories(dir);
  for (const auto& [name, method] : {std::pair{"gradient", PolishMethod::kGradient}, std::pair{"ipopt", PolishMethod::kIpopt},
                                     std::pair{"mma", PolishMethod::kMma}, std::pair{"cobyla", PolishMethod::kCobyla}}) {
    const std::string path = dir + "/" + name + ".toml";
    std::ofstream(path) << "base = \"" << kBase << "\"\n" << kVariables << "[solver]\npolish = \"" << name << "\"\n";
    EXPECT_EQ(LoadProblemToml(path, Question::kShortestSlider).synthesis.polish, method) << name;
  }
}

TEST(ProblemSpec, UnknownKeysSayWhatTheyMayMean) {
  EXPECT_CONTAINS(ErrorOf(kVariables + "[solver]\nmax_evaluation = 10\n"),
                  "solver.max_evaluation: unknown key (did you mean `solver.max_evaluations`?)");
  EXPECT_CONTAINS(ErrorOf("[requirements]\ntractoin = true\n" + kVariables),
                  "requirements.tractoin: unknown key (did you mean `requirements.traction`?)");
  EXPECT_CONTAINS(ErrorOf("[variables]\n\"slider.hieght\" = [\"5 in\", \"12 in\"]\n"),
                  "variables.slider.hieght: unknown design parameter (did you mean `slider.height`?)");
}

TEST(ProblemSpec, IntegersDoNotWrap) {
  EXPECT_CONTAINS(ErrorOf(kVariables + "[solver]\nstarts = 4294967297\n"), "solver.starts = 4294967297: out of range");
  EXPECT_CONTAINS(ErrorOf(kVariables + "[solver]\nseed = -1\n"), "solver.seed = -1: out of range");
  EXPECT_CONTAINS(ErrorOf(kVariables + "[solver]\nthreads = 100000\n"), "solver.threads");
}

TEST(ProblemSpec, RequirementsAndBudgetsOutOfRangeAreErrors) {
  EXPECT_CONTAINS(ErrorOf("[requirements]\nclimb_margin = 1e308\n" + kVariables), "requirements.climb_margin = 1e+308");
  EXPECT_CONTAINS(ErrorOf("[requirements]\naccel_limit = 1e308\n" + kVariables), "requirements.accel_limit");
  EXPECT_CONTAINS(ErrorOf(kVariables + "[solver]\nmax_time = 1e-300\n"), "solver.max_time = 1e-300 s: must be in");
}

TEST(ProblemSpec, AProblemWithEveryVariableFixedIsBadInput) {
  EXPECT_CONTAINS(ErrorOf("[variables]\n\"slider.height\" = \"5 in\"\n"), "every design parameter is fixed");
}

TEST(ProblemSpec, TheBaseMustBeARegularFile) {
  EXPECT_CONTAINS(ErrorOf(kVariables, "/dev/zero"), "not a regular file");
}

TEST(ProblemSpec, ANegativeBrakeInAProblemNamesTheConvention) {
  EXPECT_CONTAINS(ErrorOf("[variables]\n\"slider.height\" = [\"5 in\", \"12 in\"]\n\"profile.accel\" = 3\n"
                          "\"profile.accel_time\" = 0.3\n\"profile.brake\" = [\"-0.5 g\", 0, -1]\n"
                          "\"profile.brake_time\" = 0.2\n\"profile.after\" = 0\n\"profile.after_time\" = 0.1\n"),
                  "brake is a magnitude");
}

// The four-level profile's keys are the scenario template's (but ramp_time):
// the former spellings are errors that name the key to write.
TEST(ProblemSpec, TheFormerProfileSpellingsNameTheScenarioKeys) {
  EXPECT_CONTAINS(ErrorOf(kVariables + "\"profile.reaccel\" = 0\n"),
                  "variables.profile.reaccel: renamed profile.after, the name scenario files use");
  EXPECT_CONTAINS(ErrorOf(kVariables + "\"profile.reaccel_time\" = 0.1\n"), "write \"profile.after_time\"");
  EXPECT_CONTAINS(ErrorOf(kVariables + "\"profile.accel\" = 3\n"),
                  "needs all six of profile.accel, profile.accel_time, profile.brake, profile.brake_time, "
                  "profile.after, profile.after_time");
}

TEST(ProblemSpec, AVariablesBoundsAreCheckedAgainstItsSchemaRange) {
  // The scenario schema says what a key may be (FieldSpec::range): a slider
  // mass > 0, a slider height anywhere finite (below the axles too).
  EXPECT_CONTAINS(ErrorOf(kVariables + "\"slider.mass\" = [0, 2, 1]\n"), "variables.slider.mass: bound 0 kg: must be > 0");
  EXPECT_CONTAINS(ErrorOf(kVariables + "\"slider.stiffness\" = [-1, 100, 25]\n"), "variables.slider.stiffness: bound -1");
  EXPECT_EQ(ErrorOf("[variables]\n\"slider.height\" = [\"-2 in\", \"12 in\", \"5 in\"]\n"), "no error");
}

TEST(ProblemSpec, TheRailsInclinationIsADesignVariableGivenInDegrees) {
  EXPECT_CONTAINS(ErrorOf(kVariables + "\"slider.inclination\" = [\"-90 deg\", \"30 deg\", \"0 deg\"]\n"),
                  "variables.slider.inclination: bound -1.5708 rad: must be in (-90, 90) deg");
  const std::string dir = ::testing::TempDir() + "/problem_spec_test_inclination";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/inclined.toml";
  std::ofstream(path) << "base = \"" << kBase << "\"\n" << kVariables
                      << "\"slider.inclination\" = [\"-30 deg\", \"30 deg\", \"10 deg\"]\n";
  const ProblemSpec spec = LoadProblemToml(path, Question::kShortestSlider);
  const DesignSpace space = spec.Space();
  std::vector<double> x = space.InitialPoint();
  ASSERT_EQ(x.size(), 2u);
  EXPECT_NEAR(space.Apply(x).slider.inclination_rad, 10.0 * M_PI / 180.0, 1e-15);
  const int slot = space.free()[0].key == "slider.inclination" ? 0 : 1;
  ASSERT_EQ(space.free()[slot].key, "slider.inclination");
  EXPECT_NEAR(space.free()[slot].lower, -M_PI / 6, 1e-15);
  x[slot] = -0.4;
  EXPECT_EQ(space.Apply(x).slider.inclination_rad, -0.4);
}

}  // namespace
}  // namespace stepsynth::problems
