// The gradient polish on crafted smooth problems with exact gradients: each
// algorithm (NLopt's LD_SLSQP and LD_MMA, Ipopt with either rejection rule)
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

using testing::ConstrainedQuadraticGradients;
using testing::ModesSplitAt;

/// One algorithm of the polish: GradientPolishOptions::algorithm and, for
/// Ipopt, its rejection rule.
struct Algorithm {
  std::string name;
  bool ipopt_backtracks = true;
};

GradientPolishOptions OptionsOf(const Algorithm& a) {
  GradientPolishOptions o;
  o.algorithm = a.name;
  o.ipopt_backtracks = a.ipopt_backtracks;
  return o;
}

class EveryAlgorithm : public ::testing::TestWithParam<Algorithm> {};

TEST_P(EveryAlgorithm, ConvergesToTheKnownConstrainedOptimum) {
  testing::ConstrainedQuadratic problem;
  const Options o = Quiet();
  Evaluator ev(problem, o, nullptr);
  StartContext ctx;
  ctx.limit = 2000;
  GradientPolishOptions po = OptionsOf(GetParam());
  po.max_subproblems = 40;  // MMA's conservative steps grow the region a few times
  const GradientPolishOutcome out = GradientPolish(ev, ctx, {-0.5, -0.5}, ConstrainedQuadraticGradients(), po);
  ASSERT_TRUE(out.proceeded) << out.message;
  EXPECT_NEAR(out.best->x[0], 0.5, 1e-5) << out.message;
  EXPECT_NEAR(out.best->x[1], 1.5, 1e-5) << out.message;
  EXPECT_EQ(out.rejected, 0);
  ASSERT_TRUE(out.kkt);
  EXPECT_TRUE(out.kkt->local_optimum) << out.message;
  EXPECT_EQ(out.kkt->active_constraints, std::vector<std::string>{"sum_limit"});
  EXPECT_EQ(ctx.best, out.best);
  EXPECT_NE(out.message.find(GetParam().name + " on exact gradients: converged"), std::string::npos) << out.message;
  EXPECT_FALSE(out.solver_status.empty());
}

TEST_P(EveryAlgorithm, ConvergesOntoAnActiveBound) {
  testing::BoundedRosenbrock problem;  // optimum (0.8, 0.64) on x's upper bound
  const Options o = Quiet();
  Evaluator ev(problem, o, nullptr);
  StartContext ctx;
  ctx.limit = 4000;
  const GradientOracle rosenbrock = [](const std::vector<double>& x, const Point&) {
    PointGradients g;
    g.ok = true;
    g.objective = {-2 * (1 - x[0]) - 400 * x[0] * (x[1] - x[0] * x[0]), 200 * (x[1] - x[0] * x[0])};
    g.sequence = "smooth";
    return g;
  };
  GradientPolishOptions po = OptionsOf(GetParam());
  po.max_subproblems = 40;
  const GradientPolishOutcome out = GradientPolish(ev, ctx, {0.5, 0.3}, rosenbrock, po);
  ASSERT_TRUE(out.proceeded);
  EXPECT_NEAR(out.best->x[0], 0.8, 1e-6) << out.message;
  EXPECT_NEAR(out.best->x[1], 0.64, 1e-4) << out.message;
  ASSERT_TRUE(out.kkt);
  EXPECT_TRUE(out.kkt->local_optimum) << out.message;
  EXPECT_EQ(out.kkt->active_bounds, std::vector<std::string>{"x (upper)"});
}

/// The polish of testing::ConstrainedQuadratic from (-0.5, -0.5) when its
/// gradients hold only for x <= 0.25 ("mode A"): the optimum (0.5, 1.5) lies
/// in mode B, and the first sub-solve (region 0.5) reaches into it.
struct AcrossASequenceBoundary {
  testing::ConstrainedQuadratic problem;
  Options o = Quiet();
  Evaluator ev{problem, o, nullptr};
  StartContext ctx;
  GradientPolishOutcome out;

  explicit AcrossASequenceBoundary(GradientPolishOptions po) {
    ctx.limit = 2000;
    po.initial_region = 0.5;
    out = GradientPolish(ev, ctx, {-0.5, -0.5}, ConstrainedQuadraticGradients(ModesSplitAt(0.25)), po);
  }
};

TEST_P(EveryAlgorithm, RejectsATrialThatChangesTheEventSequence) {
  const AcrossASequenceBoundary run(OptionsOf(GetParam()));
  const GradientPolishOutcome& out = run.out;
  ASSERT_TRUE(out.proceeded);
  EXPECT_GE(out.rejected, 1);
  EXPECT_LE(out.best->x[0], 0.25);  // never an answer in another sequence
  EXPECT_LE(run.ctx.best->x[0], 0.25);
  const double start = std::pow(-0.5 - 1.0, 2) + std::pow(-0.5 - 2.0, 2);
  EXPECT_LT(out.best->evaluation.objective, start);
  EXPECT_NE(out.message.find("a trial left the start's event sequence"), std::string::npos) << out.message;
}

INSTANTIATE_TEST_SUITE_P(GradientPolish, EveryAlgorithm,
                         ::testing::Values(Algorithm{"LD_SLSQP"}, Algorithm{"LD_MMA"}, Algorithm{"ipopt", true},
                                           Algorithm{"ipopt", false}),
                         [](const ::testing::TestParamInfo<Algorithm>& info) {
                           std::string n = info.param.name == "ipopt"
                                               ? (info.param.ipopt_backtracks ? "ipopt_backtracking" : "ipopt_shrinking")
                                               : info.param.name;
                           return n;
                         });

TEST(GradientPolish, ShrinkingCostsIpoptLessThanBacktrackingOnASequenceBoundary) {
  // Why ipopt_backtracks is off by default: the sequence's boundary x = 0.25
  // is a constraint Ipopt does not know; backtracking from it every iteration
  // spends the budget where stopping and shrinking the region does not.
  GradientPolishOptions po;
  po.algorithm = "ipopt";
  po.ipopt_backtracks = false;
  const AcrossASequenceBoundary shrunk(po);
  po.ipopt_backtracks = true;
  const AcrossASequenceBoundary backtracked(po);
  const int shrinking = shrunk.ctx.used, backtracking = backtracked.ctx.used;
  const double shrunk_x = shrunk.out.best->x[0], backtracked_x = backtracked.out.best->x[0];
  EXPECT_LT(4 * shrinking, backtracking);
  EXPECT_NEAR(shrunk_x, 0.25, 1e-3);  // both end at the boundary
  EXPECT_NEAR(backtracked_x, 0.25, 1e-3);
  EXPECT_FALSE(GradientPolishOptions{}.ipopt_backtracks);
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
  EXPECT_NE(error.find("\"LD_SLSQP\", \"LD_MMA\" or \"ipopt\""), std::string::npos) << error;
  for (const char* ok : {"LD_MMA", "ipopt"}) {
    GradientPolishOptions good;
    good.algorithm = ok;
    EXPECT_TRUE(good.IsValid(&error)) << ok << ": " << error;
  }
  GradientPolishOptions no_iterations;
  no_iterations.ipopt_max_iterations = 0;
  EXPECT_FALSE(no_iterations.IsValid(&error));
  EXPECT_NE(error.find("ipopt_max_iterations"), std::string::npos) << error;
}

}  // namespace
}  // namespace stepsynth::optimize
