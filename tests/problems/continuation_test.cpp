// Continuation: a target no rung can reach stays INFEASIBLE and says so; a
// feasible target is answered from scratch without a ladder.
#include "problems/continuation.hpp"

#include <chrono>

#include <gtest/gtest.h>

#include "tests/core/test_scenarios.hpp"

namespace stepsynth::problems {
namespace {

ProblemSpec Spec(double height_lower, double height_upper) {
  ProblemSpec spec;
  spec.name = "continuation";
  spec.base = testing::Climber();
  spec.parameters = {{"slider.height", height_lower, height_upper, height_lower}, {"step.gap", 0.30, 0.50, 0.30}};
  spec.requirements.accel_limit_mps2 = spec.requirements.brake_limit_mps2 = 0.7 * kStandardGravity;
  spec.strategy = Strategy::kSynthesis;
  spec.solver.progress = false;
  spec.solver.threads = 1;
  spec.robust.success_probability = 0.0;  // the nominal question
  return spec;
}

TEST(Continuation, AnImpossibleTargetStaysInfeasibleAndReportsTheLadder) {
  ProblemSpec spec = Spec(0.03, 0.06);  // a 1-2 in slider
  spec.solver.max_evaluations = 60;
  const Answer a = SolveWithContinuation(spec, {2});
  EXPECT_EQ(a.summary.status, optimize::Status::kInfeasible);
  EXPECT_NE(a.verdict.find("continuation"), std::string::npos) << a.verdict;
}

TEST(Continuation, AFeasibleTargetNeedsNoLadder) {
  ProblemSpec spec = Spec(0.20, 0.28);
  spec.solver.max_evaluations = 300;
  const Answer a = SolveWithContinuation(spec);
  ASSERT_TRUE(a.summary.feasible) << a.verdict;
  EXPECT_EQ(a.verdict.find("continuation"), std::string::npos) << a.verdict;
}

TEST(Continuation, TheWallClockCapBoundsTheWholeLadder) {
  // Before: every rung and the target again had the full solver.max_time
  // (`optimise --max-time 5` ran for more than a minute): here 6 rungs and the
  // target at 2 s each would take at least 14 s. With the cap on the whole
  // ladder it is 2 s plus the last evaluations and the verification, which
  // take up to about 3 s under the sanitizers on a loaded machine (3.6 s in
  // all at a 1 s cap in CI, 2026-12-25): the bound leaves room for that and
  // still fails the old behaviour.
  ProblemSpec spec = Spec(0.03, 0.06);
  spec.solver.max_evaluations = 100000;
  spec.solver.max_time_s = 2.0;
  const auto t0 = std::chrono::steady_clock::now();
  const Answer a = SolveWithContinuation(spec, {6});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(seconds, 10.0) << a.verdict;
  EXPECT_FALSE(a.summary.feasible);
  EXPECT_NE(a.verdict.find("wall-clock cap of 2 s (solver.max_time) ran out"), std::string::npos) << a.verdict;
  EXPECT_NE(a.verdict.find("not reproducible"), std::string::npos) << a.verdict;
}

}  // namespace
}  // namespace stepsynth::problems
