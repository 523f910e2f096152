// The tallest-step question on a slice whose answer a dense grid maps: the
// climber's design with the step height and the start gap free. Its answer is
// the tallest step of the grid within its spacing, it climbs, and the
// question refuses a problem that does not free the step height and a sweep
// over the height it maximises.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/sim/hybrid_simulator.hpp"
#include "problems/questions.hpp"
#include "tests/core/test_scenarios.hpp"
#include "tests/problems/climber_slice.hpp"

namespace stepsynth::problems {
namespace {

constexpr double kLowest = 0.0385, kHighest = 0.048;  // m, from just above the wheel radius (38.1 mm)
constexpr double kGapLow = 0.30, kGapHigh = 0.50;    // m

ProblemSpec Slice() {
  ProblemSpec spec;
  spec.name = "tallest step of the climber, step height and gap free";
  spec.question = Question::kTallestStep;
  spec.objective = Objective::kStepHeight;
  spec.base = stepsynth::testing::Climber();
  spec.parameters = {{"step.height", kLowest, kHighest, kLowest}, {"step.gap", kGapLow, kGapHigh, 0.40}};
  spec.requirements.accel_limit_mps2 = spec.requirements.brake_limit_mps2 = 0.7 * kStandardGravity;
  spec.strategy = Strategy::kSynthesis;
  spec.solver.progress = false;
  spec.solver.max_evaluations = 600;
  spec.solver.threads = 1;
  spec.confirm.required = false;          // the rigid search
  spec.robust.success_probability = 0.0;  // the nominal question
  return spec;
}

using testing::Feasible;

class TallestStepOnASlice : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const ProblemSpec spec = Slice();
    const ClimbProblem problem(spec.Space(), spec.objective, spec.requirements);
    grid_tallest_ = 0.0;
    for (int i = 0; i <= 40; ++i)
      for (int j = 0; j <= 40; ++j) {
        const std::vector<double> x = {kLowest + (kHighest - kLowest) * i / 40, kGapLow + (kGapHigh - kGapLow) * j / 40};
        if (x[0] > grid_tallest_ && Feasible(problem.Evaluate(x))) grid_tallest_ = x[0];
      }
  }
  static double grid_tallest_;
};
double TallestStepOnASlice::grid_tallest_ = 0.0;

TEST_F(TallestStepOnASlice, FindsTheGridsTallestClimbableStepWithinItsSpacing) {
  ASSERT_GT(grid_tallest_, kLowest + 0.1 * (kHighest - kLowest)) << "the grid must hold climbs above its lowest step";
  ASSERT_LT(grid_tallest_, kHighest) << "the bound must not be the answer";
  const double spacing = (kHighest - kLowest) / 40;
  for (unsigned seed : {1u, 2u}) {
    ProblemSpec spec = Slice();
    spec.solver.seed = seed;
    const Answer a = SolveProblem(spec);
    ASSERT_TRUE(a.summary.feasible) << "seed " << seed << ": " << a.Report();
    EXPECT_TRUE(a.verified) << a.verdict;
    const double H = ShownObjective(spec.objective, a.summary.objective);
    EXPECT_DOUBLE_EQ(H, a.best.step.height_m);  // the objective is the answer's step height, shown positive
    EXPECT_GT(H, grid_tallest_ - spacing) << "seed " << seed << ": " << a.Report();
    EXPECT_LT(H, grid_tallest_ + 2 * spacing) << "seed " << seed << ": above the grid's tallest by more than its spacing";
    EXPECT_TRUE(Simulate(a.best).Climbed());
    EXPECT_NE(a.verdict.find("step height"), std::string::npos) << a.verdict;
    const nlohmann::json j = AnswerToJson(a);
    EXPECT_EQ(j["objective"]["kind"], "step_height");
    EXPECT_EQ(j["objective"]["sense"], "maximise");
    EXPECT_DOUBLE_EQ(j["objective"]["value"].get<double>(), H);
  }
}

std::string ErrorOf(const std::string& body) {
  const std::string dir = ::testing::TempDir() + "/tallest_step_test_" +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/problem.toml";
  std::ofstream(path) << "base = \"" << STEPSYNTH_SOURCE_DIR << "/examples/climbing.toml\"\n" << body;
  try {
    LoadProblemToml(path, Question::kTallestStep);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

TEST(TallestStep, AProblemThatDoesNotFreeTheStepHeightIsBadInput) {
  const std::string e = ErrorOf("[variables]\n\"slider.height\" = [\"5 in\", \"12 in\"]\n");
  EXPECT_NE(e.find("tallest-step maximises the step height"), std::string::npos) << e;
  EXPECT_EQ(ErrorOf("[variables]\n\"step.height\" = [\"1.6 in\", \"3 in\"]\n"), "no error");
}

TEST(TallestStep, ASweepOverTheHeightItMaximisesIsRefused) {
  ProblemSpec spec = Slice();
  EXPECT_THROW(Sweep(spec, ParseSweep("step.height=1.5in:2in:0.25in")), std::invalid_argument);
}

}  // namespace
}  // namespace stepsynth::problems
