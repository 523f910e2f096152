// Lawson-Hanson NNLS on systems whose answers are known by hand.
#include "optimize/nonnegative_least_squares.hpp"

#include <gtest/gtest.h>

namespace stepsynth::optimize {
namespace {

TEST(NonnegativeLeastSquares, AnInteriorSolutionIsTheLeastSquaresSolution) {
  // Columns (1, 0) and (1, 1); b = (3, 2) = 1 * (1, 0) + 2 * (1, 1).
  const NnlsResult r = SolveNonnegativeLeastSquares({{1.0, 0.0}, {1.0, 1.0}}, {3.0, 2.0});
  ASSERT_EQ(r.z.size(), 2u);
  EXPECT_NEAR(r.z[0], 1.0, 1e-12);
  EXPECT_NEAR(r.z[1], 2.0, 1e-12);
  EXPECT_NEAR(r.residual, 0.0, 1e-12);
  EXPECT_TRUE(r.converged);
}

TEST(NonnegativeLeastSquares, ANegativeCoefficientIsClampedToZero) {
  // b = (-1, 0) wants -1 of the column (1, 0): the best non-negative fit is 0.
  const NnlsResult r = SolveNonnegativeLeastSquares({{1.0, 0.0}, {0.0, 1.0}}, {-1.0, 2.0});
  EXPECT_NEAR(r.z[0], 0.0, 1e-12);
  EXPECT_NEAR(r.z[1], 2.0, 1e-12);
  EXPECT_NEAR(r.residual, 1.0, 1e-12);
}

TEST(NonnegativeLeastSquares, NoColumnsLeaveTheRightHandSide) {
  const NnlsResult r = SolveNonnegativeLeastSquares({}, {3.0, 4.0});
  EXPECT_TRUE(r.z.empty());
  EXPECT_NEAR(r.residual, 5.0, 1e-12);
}

}  // namespace
}  // namespace stepsynth::optimize
