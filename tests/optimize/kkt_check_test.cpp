// The KKT check on problems whose optima are known in closed form: ~0 at the
// optimum, large away from it, a bound's multiplier of the wrong sign is not
// an optimum, and a missing gradient or an infeasible point is no claim.
#include "optimize/kkt_check.hpp"

#include <string>

#include <gtest/gtest.h>

namespace stepsynth::optimize {
namespace {

/// min (x-1)^2 + (y-2)^2  s.t.  g = 2 - x - y >= 0, x, y in [-1, 3]: optimum (0.5, 1.5), lambda = 1.
KktInput QuadraticAt(double x, double y) {
  KktInput in;
  in.variables = {{"x", "m", -1.0, 3.0, 0.0, 0.0}, {"y", "m", -1.0, 3.0, 0.0, 0.0}};
  in.x = {x, y};
  in.objective_gradient = {2 * (x - 1.0), 2 * (y - 2.0)};
  in.constraint_names = {"sum_limit"};
  in.constraints = {2.0 - x - y};
  in.constraint_gradients = {{-1.0, -1.0}};
  return in;
}

TEST(KktCheck, TheResidualIsZeroAtAKnownConstrainedOptimum) {
  const KktCheck k = CheckKkt(QuadraticAt(0.5, 1.5));
  ASSERT_TRUE(k.checked);
  EXPECT_LT(k.residual, 1e-12);
  EXPECT_TRUE(k.local_optimum);
  ASSERT_EQ(k.active_constraints.size(), 1u);
  EXPECT_EQ(k.active_constraints[0], "sum_limit");
  ASSERT_EQ(k.multipliers.size(), 1u);
  // Scaled variables (scale = range 4): lambda_scaled = lambda = 1 (both sides scale alike).
  EXPECT_NEAR(k.multipliers[0], 1.0, 1e-12);
  EXPECT_EQ(k.Verdict().rfind("local optimum (KKT residual", 0), 0u) << k.Verdict();
}

TEST(KktCheck, TheResidualIsLargeAwayFromTheOptimumOnTheActiveConstraint) {
  // (0, 2) is on the constraint, but grad f = (-2, 0) is not a multiple of (-1, -1).
  const KktCheck k = CheckKkt(QuadraticAt(0.0, 2.0));
  ASSERT_TRUE(k.checked);
  EXPECT_GT(k.residual, 0.3);
  EXPECT_FALSE(k.local_optimum);
  EXPECT_NE(k.Verdict().find("not a checked local optimum (KKT residual"), std::string::npos) << k.Verdict();
}

TEST(KktCheck, AnInteriorPointWithAGradientIsNoOptimum) {
  const KktCheck k = CheckKkt(QuadraticAt(0.0, 0.0));
  EXPECT_TRUE(k.active_constraints.empty());
  EXPECT_NEAR(k.residual, 1.0, 1e-12);
  EXPECT_FALSE(k.local_optimum);
}

KktInput LinearAt(double x) {
  KktInput in;  // min x on [1, 3]
  in.variables = {{"x", "m", 1.0, 3.0, 2.0, 0.0}};
  in.x = {x};
  in.objective_gradient = {1.0};
  return in;
}

TEST(KktCheck, AnActiveLowerBoundCarriesTheGradient) {
  const KktCheck k = CheckKkt(LinearAt(1.0));
  EXPECT_TRUE(k.local_optimum) << k.Verdict();
  ASSERT_EQ(k.active_bounds.size(), 1u);
  EXPECT_EQ(k.active_bounds[0], "x (lower)");
}

TEST(KktCheck, AnUpperBoundWithTheWrongSignIsNoOptimum) {
  // At the upper bound of min x the multiplier would have to be negative: NNLS gives 0.
  const KktCheck k = CheckKkt(LinearAt(3.0));
  ASSERT_EQ(k.active_bounds.size(), 1u);
  EXPECT_EQ(k.active_bounds[0], "x (upper)");
  EXPECT_NEAR(k.residual, 1.0, 1e-12);
  EXPECT_FALSE(k.local_optimum);
}

TEST(KktCheck, AnInfeasiblePointIsNoOptimumWhateverItsResidual) {
  KktInput in = QuadraticAt(1.0, 2.0);  // the unconstrained optimum, g = -1
  const KktCheck k = CheckKkt(in);
  EXPECT_NEAR(k.residual, 0.0, 1e-12);
  EXPECT_FALSE(k.local_optimum);
  EXPECT_NE(k.why.find("infeasible: sum_limit"), std::string::npos) << k.why;
}

TEST(KktCheck, AnActiveConstraintWithoutAGradientIsNotChecked) {
  KktInput in = QuadraticAt(0.5, 1.5);
  in.gradient_known = {false};
  const KktCheck k = CheckKkt(in);
  EXPECT_FALSE(k.checked);
  EXPECT_FALSE(k.local_optimum);
  EXPECT_NE(k.why.find("sum_limit has no gradient"), std::string::npos) << k.why;
}

}  // namespace
}  // namespace stepsynth::optimize
