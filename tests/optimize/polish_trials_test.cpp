// The trial record of the gradient polish (optimize/polish_trials.hpp): a
// trial is accepted only when it evaluated, has gradients and keeps the
// start's event sequence; a rejection stops the sub-solve only when asked; a
// stopping record evaluates nothing more; a refused evaluation is the budget.
#include "optimize/polish_trials.hpp"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/optimize/test_problems.hpp"

namespace stepsynth::optimize {
namespace {

/// Gradients of testing::ConstrainedQuadratic; mode "A" for x <= 0.25, "B" beyond; none for y > 2.
PointGradients Oracle(const std::vector<double>& x, const Point& p) {
  PointGradients g = testing::ConstrainedQuadraticGradients(testing::ModesSplitAt(0.25))(x, p);
  g.ok = x[1] <= 2.0;
  g.why = g.ok ? "" : "a margin near 0 has no gradient";
  return g;
}

struct TrialsFixture : ::testing::Test {
  testing::ConstrainedQuadratic problem;
  Options options = testing::QuietOptions();
  Evaluator ev{problem, options, nullptr};
  StartContext ctx;
  GradientOracle oracle = Oracle;
  std::string sequence = "A";

  AcceptedTrial Start() {
    ctx.limit = 100;
    const PointPtr p = ev.Evaluate({-0.5, -0.5}, ctx);
    return AcceptedTrial{p, Oracle(p->x, *p)};
  }
  std::vector<double> Scaled(std::vector<double> x) const { return ev.ToScaled(x); }
};

TEST_F(TrialsFixture, AcceptsATrialOfTheStartsSequenceAndKeepsTheBestByMerit) {
  PolishTrials trials(ev, ctx, oracle, sequence, Start(), true);
  const AcceptedTrial* a = trials.At(Scaled({0.0, 0.0}).data());
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(trials.stop(), TrialStop::kNone);
  EXPECT_EQ(trials.best()->point, a->point);  // nearer the optimum than the start
  EXPECT_EQ(trials.gradient_evaluations(), 1);
  EXPECT_EQ(trials.At(Scaled({0.0, 0.0}).data()), a);  // asked again: the same record, no new run
  EXPECT_EQ(trials.gradient_evaluations(), 1);
}

TEST_F(TrialsFixture, ATrialOfAnotherSequenceIsRejectedAndStopsOnlyWhenAsked) {
  PolishTrials going_on(ev, ctx, oracle, sequence, Start(), false);
  EXPECT_EQ(going_on.At(Scaled({1.0, 0.0}).data()), nullptr);
  EXPECT_EQ(going_on.rejected(), 1);
  EXPECT_EQ(going_on.first_rejection(), "a trial left the start's event sequence");
  EXPECT_EQ(going_on.stop(), TrialStop::kNone);
  EXPECT_NE(going_on.At(Scaled({0.0, 0.0}).data()), nullptr);  // the solver may try elsewhere

  PolishTrials stopping(ev, ctx, oracle, sequence, Start(), true);
  EXPECT_EQ(stopping.At(Scaled({1.0, 0.0}).data()), nullptr);
  EXPECT_EQ(stopping.stop(), TrialStop::kRejected);
  const int calls = problem.calls.load();
  EXPECT_EQ(stopping.At(Scaled({0.1, 0.1}).data()), nullptr);  // stopping: nothing more is evaluated
  EXPECT_EQ(problem.calls.load(), calls);
}

TEST_F(TrialsFixture, ATrialWithoutGradientsIsRejectedWithTheOraclesReason) {
  PolishTrials trials(ev, ctx, oracle, sequence, Start(), true);
  EXPECT_EQ(trials.At(Scaled({0.0, 2.5}).data()), nullptr);
  EXPECT_EQ(trials.first_rejection(), "no gradients at a trial: a margin near 0 has no gradient");
}

TEST_F(TrialsFixture, ARefusedEvaluationIsTheBudget) {
  const AcceptedTrial start = Start();
  ctx.limit = ctx.used;  // nothing more may be evaluated
  PolishTrials trials(ev, ctx, oracle, sequence, start, true);
  EXPECT_NE(trials.At(Scaled({-0.5, -0.5}).data()), nullptr);  // the start is on record
  EXPECT_EQ(trials.At(Scaled({0.0, 0.0}).data()), nullptr);
  EXPECT_EQ(trials.stop(), TrialStop::kBudget);
  EXPECT_EQ(trials.rejected(), 0);
}

}  // namespace
}  // namespace stepsynth::optimize
