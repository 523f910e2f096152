// One Ipopt sub-solve of the gradient polish (optimize/ipopt_subsolve.hpp):
// in a region holding the optimum it converges to it with Ipopt's own status;
// in a smaller one it ends on the region's edge; a record that stops on a
// rejection ends Ipopt (User_Requested_Stop), one that does not lets it back
// off and go on.
#include "optimize/ipopt_subsolve.hpp"

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "tests/optimize/test_problems.hpp"

namespace stepsynth::optimize {
namespace {

/// Exact gradients of testing::ConstrainedQuadratic; its mode is "A" for x <= boundary, else "B".
GradientOracle Exact(double boundary) {
  return testing::ConstrainedQuadraticGradients(testing::ModesSplitAt(boundary));
}

struct SubSolveFixture : ::testing::Test {
  testing::ConstrainedQuadratic problem;
  Options options = testing::QuietOptions();
  Evaluator ev{problem, options, nullptr};
  StartContext ctx;
  GradientOracle oracle = Exact(0.25);
  std::string sequence = "A";
  AcceptedTrial start;
  std::vector<double> u0;

  void SetUp() override {
    ctx.limit = 500;
    const PointPtr p = ev.Evaluate({-0.5, -0.5}, ctx);
    start = AcceptedTrial{p, oracle(p->x, *p)};
    u0 = ev.ToScaled(p->x);
  }
  /// The region u0 -/+ half_width within the box (scaled units; the variables' scale is their range, 4).
  std::pair<std::vector<double>, std::vector<double>> Region(double half_width) const {
    const std::vector<double> lower = ev.ScaledLower(), upper = ev.ScaledUpper();
    std::vector<double> lo(2), hi(2);
    for (int j = 0; j < 2; ++j) {
      lo[j] = std::max(lower[j], u0[j] - half_width);
      hi[j] = std::min(upper[j], u0[j] + half_width);
    }
    return {lo, hi};
  }
};

TEST_F(SubSolveFixture, ConvergesToTheOptimumInsideTheRegion) {
  oracle = Exact(10.0);  // one mode over the whole box
  PolishTrials trials(ev, ctx, oracle, sequence, start, true);
  const auto [lo, hi] = Region(1.0);
  const SubSolveEnd end = RunIpoptSubSolve(trials, lo, hi, u0, {});
  EXPECT_FALSE(end.failed) << end.code;
  EXPECT_EQ(end.code, "Solve_Succeeded");
  ASSERT_TRUE(trials.best());
  EXPECT_NEAR(trials.best()->point->x[0], 0.5, 1e-5);
  EXPECT_NEAR(trials.best()->point->x[1], 1.5, 1e-5);
}

TEST_F(SubSolveFixture, EndsOnTheEdgeOfASmallRegion) {
  PolishTrials trials(ev, ctx, oracle, sequence, start, true);
  const auto [lo, hi] = Region(0.05);  // x, y within -/+ 0.2 of -0.5
  const SubSolveEnd end = RunIpoptSubSolve(trials, lo, hi, u0, {});
  EXPECT_FALSE(end.failed) << end.code;
  EXPECT_NEAR(trials.best()->point->x[0], -0.3, 1e-5);
  EXPECT_NEAR(trials.best()->point->x[1], -0.3, 1e-5);
}

TEST_F(SubSolveFixture, ARejectionStopsIpoptOnlyWhenTheRecordStopsOnIt) {
  const auto [lo, hi] = Region(0.5);  // reaches x = 1.5, into mode B
  PolishTrials stopping(ev, ctx, oracle, sequence, start, true);
  const SubSolveEnd stopped = RunIpoptSubSolve(stopping, lo, hi, u0, {});
  EXPECT_TRUE(stopped.failed);
  EXPECT_EQ(stopped.code, "User_Requested_Stop");
  EXPECT_EQ(stopping.stop(), TrialStop::kRejected);

  PolishTrials going_on(ev, ctx, oracle, sequence, start, false);
  RunIpoptSubSolve(going_on, lo, hi, u0, {});
  EXPECT_GT(going_on.rejected(), 1);  // backed off and tried again
  EXPECT_LE(going_on.best()->point->x[0], 0.25);
  EXPECT_LT(going_on.best()->point->evaluation.objective, start.point->evaluation.objective);
}

}  // namespace
}  // namespace stepsynth::optimize
