// The synthesis strategy on a reduced real problem (slider height and start
// gap free, the rest the climbing design) whose feasible region a dense grid
// maps: from an infeasible start it finds a feasible design within 1 % of the
// grid's optimum for several seeds, gives the same answer with 1 and 2
// threads, and reports an impossible problem INFEASIBLE with the stage reached
// and the worst constraint named.
#include "problems/synthesis.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "problems/progress.hpp"
#include "problems/questions.hpp"
#include "tests/core/test_scenarios.hpp"
#include "tests/problems/climber_slice.hpp"

namespace stepsynth::problems {
namespace {

using testing::Feasible;
ProblemSpec Slice() { return testing::HeightGapSlice(500); }

class SynthesisOnASlice : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const ProblemSpec spec = Slice();
    const ClimbProblem problem(spec.Space(), spec.objective, spec.requirements);
    ASSERT_FALSE(Feasible(problem.Evaluate(problem.space().InitialPoint()))) << "the start must not climb";
    grid_best_ = INFINITY;
    for (int i = 0; i <= 40; ++i)
      for (int j = 0; j <= 40; ++j) {
        const std::vector<double> x = {0.20 + 0.08 * i / 40, 0.30 + 0.20 * j / 40};
        if (x[0] < grid_best_ && Feasible(problem.Evaluate(x))) grid_best_ = x[0];
      }
  }
  static double grid_best_;
};
double SynthesisOnASlice::grid_best_ = INFINITY;

TEST_F(SynthesisOnASlice, FindsAFeasibleDesignWithinOnePercentOfTheGridOptimumForSeveralSeeds) {
  ASSERT_TRUE(std::isfinite(grid_best_));
  for (unsigned seed : {1u, 2u, 3u}) {
    ProblemSpec spec = Slice();
    spec.solver.seed = seed;
    const Answer a = SolveProblem(spec);
    ASSERT_TRUE(a.summary.feasible) << "seed " << seed << ": " << a.summary.FullReport();
    EXPECT_TRUE(a.verified) << "seed " << seed << ": " << a.verdict;
    EXPECT_LT(a.summary.objective, grid_best_ * 1.01) << "seed " << seed << ": " << a.Report();
    EXPECT_GT(a.summary.objective, grid_best_ * 0.97) << "seed " << seed << ": below the grid optimum by more than its spacing";
    EXPECT_LE(a.summary.evaluations, spec.solver.max_evaluations + spec.synthesis.verify_candidates);
  }
}

TEST_F(SynthesisOnASlice, LaterRoundsOnlyEverImproveTheVerifiedAnswer) {
  ProblemSpec spec = Slice();
  spec.solver.seed = 2;
  spec.solver.max_evaluations = 800;
  spec.synthesis.sobol_points = 32;
  spec.synthesis.de.stall_generations = 3;  // a short first round, so that budget is left for more
  const ClimbProblem problem(spec.Space(), spec.objective, spec.requirements);
  spec.synthesis.max_rounds = 1;
  SynthesisTrace single_trace;
  const optimize::Summary single = Synthesise(problem, spec.solver, spec.synthesis, {}, &single_trace);
  spec.synthesis.max_rounds = 8;
  SynthesisTrace rounds_trace;
  const optimize::Summary rounds = Synthesise(problem, spec.solver, spec.synthesis, {}, &rounds_trace);
  ASSERT_TRUE(single.feasible && rounds.feasible) << single.FullReport() << rounds.FullReport();
  EXPECT_EQ(single_trace.rounds, 0);
  EXPECT_GE(rounds_trace.rounds, 1) << rounds_trace.phases;
  EXPECT_LE(rounds.objective, single.objective);
  EXPECT_LE(rounds.evaluations, spec.solver.max_evaluations + 8 * spec.synthesis.verify_candidates);
  // The answer is reported in the problem's own constraints (the rounds'
  // objective bound is not one of them), and it verifies.
  EXPECT_EQ(rounds.constraints.size(), problem.ConstraintNames().size());
  Result verification;
  std::string why;
  EXPECT_TRUE(Verify(problem.space().Apply(rounds.x), spec.requirements, &verification, &why)) << why;
}

TEST_F(SynthesisOnASlice, SameSeedSameAnswerWithOneAndTwoThreads) {
  ProblemSpec spec = Slice();
  spec.solver.seed = 4;
  spec.solver.max_evaluations = 300;
  const ClimbProblem problem(spec.Space(), spec.objective, spec.requirements);
  const optimize::Summary one = Synthesise(problem, spec.solver, spec.synthesis, {});
  spec.solver.threads = 2;
  const optimize::Summary two = Synthesise(problem, spec.solver, spec.synthesis, {});
  EXPECT_EQ(one.x, two.x);
  EXPECT_EQ(one.evaluations, two.evaluations);
  EXPECT_EQ(one.feasible, two.feasible);
}

TEST_F(SynthesisOnASlice, ASearchTheWallClockCapEndsSaysItIsNotReproducible) {
  ProblemSpec spec = Slice();
  spec.solver.max_evaluations = 10000000;  // a count the cap ends long before
  spec.solver.max_time_s = 0.05;
  const ClimbProblem problem(spec.Space(), spec.objective, spec.requirements);
  const optimize::Summary s = Synthesise(problem, spec.solver, spec.synthesis, {});
  EXPECT_EQ(s.stopped_by, "time") << s.message;
  EXPECT_NE(s.message.find("ended by the wall-clock cap (solver.max_time = 0.05 s): not reproducible"), std::string::npos)
      << s.message;
  // A count that ends first is no cap: nothing said.
  spec.solver.max_evaluations = 300;
  spec.solver.max_time_s = 600;
  const optimize::Summary counted = Synthesise(problem, spec.solver, spec.synthesis, {});
  EXPECT_NE(counted.stopped_by, "time") << counted.message;
  EXPECT_EQ(counted.message.find("wall-clock cap"), std::string::npos) << counted.message;
}

/// A stand-in for MuJoCo that climbs only designs with a slider at least
/// `min_height_m` tall, counting its calls.
ConfirmPolicy TallSlidersOnly(double min_height_m, int* calls) {
  return {.required = true, .engine = [min_height_m, calls](const Scenario& s) {
            ++*calls;
            SecondOpinion o;
            o.engine = "fake";
            o.outcome = s.slider.height_m >= min_height_m ? Outcome::kClimbed : Outcome::kFlippedForward;
            return o;
          }};
}

TEST(Synthesis, WhenTheBestCandidateIsNotConfirmedTheNextOnesAreTriedInOrder) {
  ProblemSpec spec = Slice();
  spec.solver.seed = 1;
  spec.solver.max_evaluations = 300;
  const Answer rigid = SolveProblem(spec);  // confirm.required = false
  ASSERT_TRUE(rigid.verified) << rigid.verdict;
  const double best = rigid.summary.objective;
  // The engine refuses the rigid optimum (and anything within 0.05 mm of it).
  int calls = 0;
  spec.confirm = TallSlidersOnly(best + 5e-5, &calls);
  const Answer a = SolveProblem(spec);
  ASSERT_TRUE(a.verified) << a.Report() << a.synthesis.phases;
  EXPECT_GE(a.summary.objective, best + 5e-5) << "the confirmed answer is not the refused optimum";
  EXPECT_GE(a.synthesis.confirmations, 2) << a.synthesis.phases;
  EXPECT_EQ(a.synthesis.confirmed, 1);
  EXPECT_NE(a.synthesis.phases.find("not_confirmed_by_mujoco"), std::string::npos) << a.synthesis.phases;
  EXPECT_NE(a.summary.message.find("candidate(s) asked MuJoCo (1 confirmed)"), std::string::npos) << a.summary.message;
  EXPECT_EQ(calls, a.synthesis.confirmations + 1);  // + SolveProblem's confirmation of the answer
}

TEST(Synthesis, WhenNoCandidateIsConfirmedTheAnswerSaysSoAndHowManyWereTried) {
  ProblemSpec spec = Slice();
  spec.solver.seed = 1;
  spec.solver.max_evaluations = 300;
  int calls = 0;
  spec.confirm = TallSlidersOnly(1.0, &calls);  // no slider in the box is 1 m tall
  const Answer a = SolveProblem(spec);
  ASSERT_TRUE(a.summary.feasible) << a.Report();
  EXPECT_FALSE(a.verified);
  EXPECT_EQ(a.unverified, Unverified::kNotConfirmed);
  EXPECT_EQ(a.synthesis.confirmed, 0);
  EXPECT_GE(a.synthesis.confirmations, 2);
  EXPECT_LE(a.synthesis.verifications, spec.synthesis.verify_candidates);
  EXPECT_NE(a.summary.message.find("none of the " + std::to_string(a.synthesis.confirmations) +
                                    " candidate(s) asked was confirmed by MuJoCo"),
            std::string::npos)
      << a.summary.message;
  EXPECT_NE(a.verdict.find(std::to_string(a.synthesis.confirmations) + " asked MuJoCo, none confirmed"), std::string::npos)
      << a.verdict;
  const nlohmann::json j = AnswerToJson(a);
  EXPECT_EQ(j["unverified_reason"], "not_confirmed_by_mujoco");
  EXPECT_EQ(j["mujoco_check"]["candidates_asked"], a.synthesis.confirmations);
}

TEST(Synthesis, ThePolishChosenIsEchoedInTheAnswerAndItsSolverStatusInTheMessage) {
  ProblemSpec spec = Slice();
  spec.solver.seed = 1;
  spec.solver.max_evaluations = 300;
  spec.synthesis.max_rounds = 1;
  spec.synthesis.polish = PolishMethod::kIpopt;
  const Answer a = SolveProblem(spec);
  const nlohmann::json j = AnswerToJson(a);
  EXPECT_EQ(j["problem"]["solver"]["synthesis_polish"], "ipopt");
  EXPECT_NE(a.summary.backend.find("ipopt on exact gradients"), std::string::npos) << a.summary.backend;
  // The slice's candidates climb, so the polishes proceed on gradients; each
  // ends with one of Ipopt's own statuses, named in the message.
  ASSERT_GT(a.synthesis.gradient_polishes, a.synthesis.polish_fallbacks) << a.synthesis.phases;
  EXPECT_NE(a.synthesis.phases.find("ipopt on exact gradients: "), std::string::npos) << a.synthesis.phases;
  EXPECT_NE(a.summary.message.find("the gradient polishes' solvers ended: "), std::string::npos) << a.summary.message;
  EXPECT_NE(a.summary.message.find(a.synthesis.polish_ends.front()), std::string::npos) << a.summary.message;
  spec.synthesis.polish = PolishMethod::kMma;
  EXPECT_EQ(AnswerToJson(SolveProblem(spec))["problem"]["solver"]["synthesis_polish"], "mma");
}

TEST(Synthesis, AnImpossibleProblemEndsInfeasibleWithTheStageReachedAndTheWorstConstraint) {
  ProblemSpec spec = Slice();
  spec.parameters = {{"slider.height", 0.03, 0.06, 0.05}, {"step.gap", 0.30, 0.50, 0.30}};  // a 1-2 in slider cannot climb
  spec.solver.max_evaluations = 150;
  const Answer a = SolveProblem(spec);
  EXPECT_FALSE(a.summary.feasible);
  EXPECT_EQ(a.summary.status, optimize::Status::kInfeasible) << a.summary.FullReport();
  EXPECT_FALSE(a.verified);
  EXPECT_FALSE(a.summary.worst_constraint_name.empty());
  EXPECT_NE(a.verdict.find(a.summary.worst_constraint_name), std::string::npos) << a.verdict;
  EXPECT_NE(a.verdict.find("having reached: "), std::string::npos) << a.verdict;  // the stage, named
}

TEST(Synthesis, TheProgressConstraintIsContinuousAndZeroExactlyForAClimb) {
  const ProblemSpec spec = Slice();
  const ClimbProblem climb(spec.Space(), spec.objective, spec.requirements);
  const SynthesisProblem problem(climb);
  const optimize::Evaluation climbs = problem.Evaluate({0.2475, 0.3855});
  ASSERT_TRUE(climbs.ok);
  EXPECT_DOUBLE_EQ(climbs.constraints[0], 0.0);
  const optimize::Evaluation low = problem.Evaluate({0.20, 0.3855});
  ASSERT_TRUE(low.ok);
  EXPECT_LT(low.constraints[0], 0.0);
  EXPECT_GT(low.constraints[0], -kClimbStages);
  EXPECT_NE(low.constraints[0], std::round(low.constraints[0])) << "continued inside the stage";
}

}  // namespace
}  // namespace stepsynth::problems
