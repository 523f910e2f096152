// The gradient polish on crafted smooth problems with exact gradients: it
// converges to the known optimum (on a constraint, on a bound) and says so by
// the KKT check; a trial in another "event sequence" is rejected and never
// becomes its answer; with no gradients at the start it does not proceed.
#include "optimize/gradient_polish.hpp"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "tests/optimize/test_problems.hpp"

namespace stepsynth::optimize {
namespace {

Options Quiet() {
  Options o;
  o.progress = false;
  o.max_evaluations = 2000;
  o.max_time_s = 60.0;
  return o;
}

/// Exact gradients of testing::ConstrainedQuadratic; `sequence_of` names the mode at x.
GradientOracle QuadraticGradients(std::function<std::string(const std::vector<double>&)> sequence_of = {}) {
  return [sequence_of](const std::vector<double>& x, const Point&) {
    PointGradients g;
    g.ok = true;
    g.objective = {2 * (x[0] - 1.0), 2 * (x[1] - 2.0)};
    g.constraints = {{-1.0, -1.0}};
    g.known = {true};
    g.sequence = sequence_of ? sequence_of(x) : "one mode";
    return g;
  };
}

TEST(GradientPolish, ConvergesToTheKnownConstrainedOptimum) {
  testing::ConstrainedQuadratic problem;
  const Options o = Quiet();
  Evaluator ev(problem, o, nullptr);
  StartContext ctx;
  ctx.limit = 2000;
  const GradientPolishOutcome out = GradientPolish(ev, ctx, {-0.5, -0.5}, QuadraticGradients());
  ASSERT_TRUE(out.proceeded) << out.message;
  ASSERT_TRUE(out.best);
  EXPECT_NEAR(out.best->x[0], 0.5, 1e-5);
  EXPECT_NEAR(out.best->x[1], 1.5, 1e-5);
  EXPECT_EQ(out.rejected, 0);
  ASSERT_TRUE(out.kkt);
  EXPECT_TRUE(out.kkt->local_optimum) << out.message;
  EXPECT_EQ(out.kkt->active_constraints, std::vector<std::string>{"sum_limit"});
  EXPECT_EQ(ctx.best, out.best);
  EXPECT_NE(out.message.find("LD_SLSQP on exact gradients: converged"), std::string::npos) << out.message;
}

TEST(GradientPolish, ConvergesOntoAnActiveBound) {
  testing::BoundedRosenbrock problem;  // optimum (0.8, 0.64) on x's upper bound
  const Options o = Quiet();
  Evaluator ev(problem, o, nullptr);
  StartContext ctx;
  ctx.limit = 2000;
  const GradientOracle rosenbrock = [](const std::vector<double>& x, const Point&) {
    PointGradients g;
    g.ok = true;
    g.objective = {-2 * (1 - x[0]) - 400 * x[0] * (x[1] - x[0] * x[0]), 200 * (x[1] - x[0] * x[0])};
    g.sequence = "smooth";
    return g;
  };
  GradientPolishOptions po;
  po.max_subproblems = 40;
  const GradientPolishOutcome out = GradientPolish(ev, ctx, {0.5, 0.3}, rosenbrock, po);
  ASSERT_TRUE(out.proceeded);
  EXPECT_NEAR(out.best->x[0], 0.8, 1e-6);
  EXPECT_NEAR(out.best->x[1], 0.64, 1e-4);
  ASSERT_TRUE(out.kkt);
  EXPECT_TRUE(out.kkt->local_optimum) << out.message;
  EXPECT_EQ(out.kkt->active_bounds, std::vector<std::string>{"x (upper)"});
}

TEST(GradientPolish, ATrialThatChangesTheEventSequenceIsRejected) {
  // The gradients hold only for x <= 0.25 ("mode A"); the optimum (0.5, 1.5) lies in mode B.
  testing::ConstrainedQuadratic problem;
  const Options o = Quiet();
  Evaluator ev(problem, o, nullptr);
  StartContext ctx;
  ctx.limit = 2000;
  auto mode = [](const std::vector<double>& x) { return std::string(x[0] <= 0.25 ? "A" : "B"); };
  GradientPolishOptions po;
  po.initial_region = 0.5;  // the first sub-solve reaches into mode B
  const GradientPolishOutcome out = GradientPolish(ev, ctx, {-0.5, -0.5}, QuadraticGradients(mode), po);
  ASSERT_TRUE(out.proceeded);
  EXPECT_GE(out.rejected, 1);
  EXPECT_LE(out.best->x[0], 0.25);  // never an answer in another sequence
  EXPECT_LE(ctx.best->x[0], 0.25);
  const double start = std::pow(-0.5 - 1.0, 2) + std::pow(-0.5 - 2.0, 2);
  EXPECT_LT(out.best->evaluation.objective, start);
  EXPECT_NE(out.message.find("a trial left the start's event sequence"), std::string::npos) << out.message;
}

TEST(GradientPolish, WithoutGradientsAtTheStartItDoesNotProceed) {
  testing::ConstrainedQuadratic problem;
  const Options o = Quiet();
  Evaluator ev(problem, o, nullptr);
  StartContext ctx;
  ctx.limit = 2000;
  const GradientOracle none = [](const std::vector<double>&, const Point&) {
    PointGradients g;
    g.why = "the run does not climb";
    return g;
  };
  const GradientPolishOutcome out = GradientPolish(ev, ctx, {-0.5, -0.5}, none);
  EXPECT_FALSE(out.proceeded);
  EXPECT_FALSE(out.kkt);
  EXPECT_NE(out.message.find("no gradients at the start: the run does not climb"), std::string::npos) << out.message;
}

TEST(GradientPolish, DefaultOptionsAreValidAndBadOnesNamed) {
  std::string error;
  EXPECT_TRUE(GradientPolishOptions{}.IsValid(&error)) << error;
  GradientPolishOptions bad;
  bad.algorithm = "LN_COBYLA";
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("LN_COBYLA"), std::string::npos);
}

}  // namespace
}  // namespace stepsynth::optimize
