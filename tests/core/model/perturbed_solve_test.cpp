// Specification of PerturbedSolveScope (core/model/corner_contact.hpp): inside
// one, SolveConstrained may solve the bordered system another way than by the
// full-pivoting factorisation (its Schur complement); the answer must be the
// direct solve's to rounding, a singular system must still be reported, and
// outside a scope nothing changes bit for bit.
#include "core/model/corner_contact.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace stepsynth {
namespace {

using Eigen::Matrix4d;
using Eigen::Vector4d;

/// A symmetric positive definite mass matrix of a robot's size (kg, kg m).
Matrix4d Mass(double scale = 1.0) {
  Matrix4d m;
  m << 2.6, 0.0, -0.31, 0.12,  //
      0.0, 2.6, 0.42, 0.05,     //
      -0.31, 0.42, 0.21, 0.01,  //
      0.12, 0.05, 0.01, 0.4;
  return scale * m;
}

/// Three contact rows: a wheel's normal and tangent, and the slider's stop.
ConstraintSet Rows(double tilt = 0.0) {
  ConstraintSet rows;
  ConstraintRow normal, tangent, stop;
  normal.jacobian = normal.direction = Vector4d(0.1 + tilt, 1.0, 0.2, 0.0);
  normal.target = -0.3;
  tangent.jacobian = Vector4d(1.0, -0.1, 0.05, 0.0);
  tangent.direction = tangent.jacobian + Vector4d(0.0, 0.9, 0.0, 0.0);  // sliding: friction rides on it
  tangent.target = 0.7;
  stop.jacobian = stop.direction = Vector4d(0, 0, 0, 1);
  rows.Add(normal);
  rows.Add(tangent);
  rows.Add(stop);
  return rows;
}

/// The bordered system solved directly, as SolveConstrained documents it.
Eigen::VectorXd Direct(const Matrix4d& mass, const Vector4d& rhs, const ConstraintSet& rows) {
  const int n = rows.count;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(4 + n, 4 + n);
  Eigen::VectorXd b(4 + n);
  K.topLeftCorner<4, 4>() = mass;
  b.head<4>() = rhs;
  for (int k = 0; k < n; ++k) {
    K.block<4, 1>(0, 4 + k) = -rows.rows[k].direction;
    K.block<1, 4>(4 + k, 0) = rows.rows[k].jacobian.transpose();
    b(4 + k) = rows.rows[k].target;
  }
  return K.fullPivLu().solve(b);
}

double RelativeError(const ConstrainedSolution& s, const Eigen::VectorXd& direct, int n) {
  double worst = 0.0, scale = direct.cwiseAbs().maxCoeff();
  for (int i = 0; i < 4; ++i) worst = std::max(worst, std::abs(s.x(i) - direct(i)));
  for (int k = 0; k < n; ++k) worst = std::max(worst, std::abs(s.multipliers[k] - direct(4 + k)));
  return worst / scale;
}

TEST(PerturbedSolveScope, SystemsMovedBy1e7AreSolvedToTheDirectSolvesRounding) {
  const Vector4d rhs(0.3, -25.5, 1.2, -4.0);
  const ConstrainedSolution nominal = SolveConstrained(Mass(), rhs, Rows());
  ASSERT_TRUE(nominal.ok);
  const PerturbedSolveScope scope;
  // A difference column of the sensitivities: the mass, the geometry and the
  // force each moved by 1e-7 relative.
  for (int column = 0; column < 3; ++column) {
    const Matrix4d mass = Mass(column == 0 ? 1.0 + 1e-7 : 1.0);
    const ConstraintSet rows = Rows(column == 1 ? 1e-7 : 0.0);
    const Vector4d moved_rhs = column == 2 ? Vector4d(rhs * (1.0 + 1e-7)) : rhs;
    const ConstrainedSolution s = SolveConstrained(mass, moved_rhs, rows);
    ASSERT_TRUE(s.ok);
    const Eigen::VectorXd direct = Direct(mass, moved_rhs, rows);
    EXPECT_LT(RelativeError(s, direct, rows.count), 1e-13) << "column " << column;  // rounding: kappa eps
    // The difference quotient it feeds (the derivative) agrees with the
    // direct solves' to 1e-5 relative (rounding over a 1e-7 step).
    const Eigen::VectorXd direct_nominal = Direct(Mass(), rhs, Rows());
    for (int i = 0; i < 4; ++i) {
      const double quotient = (s.x(i) - nominal.x(i)) / 1e-7, expected = (direct(i) - direct_nominal(i)) / 1e-7;
      EXPECT_NEAR(quotient, expected, 1e-5 * std::max(1.0, std::abs(expected))) << "column " << column << " x" << i;
    }
  }
}

TEST(PerturbedSolveScope, AnySystemIsSolvedToTheDirectSolvesRoundingNotOnlyOneNearAnEarlierOne) {
  const Vector4d rhs(0.3, -25.5, 1.2, -4.0);
  ASSERT_TRUE(SolveConstrained(Mass(), rhs, Rows()).ok);
  const PerturbedSolveScope scope;
  // Far from the last system, with the slider's row carrying the rail
  // friction's (the mass block no longer symmetric), and with no rows.
  Matrix4d rail = Mass(2.0);
  rail.row(3) += 0.3 * Vector4d(0.2, -1.0, 0.05, 0.0).transpose();
  for (const Matrix4d& mass : {Mass(2.0), rail}) {
    for (const ConstraintSet& rows : {Rows(0.5), ConstraintSet{}}) {
      const ConstrainedSolution s = SolveConstrained(mass, rhs, rows);
      ASSERT_TRUE(s.ok);
      EXPECT_LT(RelativeError(s, Direct(mass, rhs, rows), rows.count), 1e-13) << "rows " << rows.count;
    }
  }
}

TEST(PerturbedSolveScope, ANearlyRedundantRowIsLeftToTheFullPivotingFactorisation) {
  // Two normal rows 1e-13 apart: the Schur complement's last pivot is
  // rounding, so the full pivoting's factorisation answers, with the bits
  // (and the rank decision) it gives outside a scope.
  const Vector4d rhs(0.3, -25.5, 1.2, -4.0);
  ConstraintSet rows = Rows();
  ConstraintRow twin = rows.rows[0];
  twin.jacobian(0) += 1e-13;
  twin.direction = twin.jacobian;
  rows.Add(twin);
  const ConstrainedSolution outside = SolveConstrained(Mass(), rhs, rows);
  const PerturbedSolveScope scope;
  const ConstrainedSolution inside = SolveConstrained(Mass(), rhs, rows);
  EXPECT_EQ(inside.ok, outside.ok);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(inside.x(i), outside.x(i));
}

TEST(PerturbedSolveScope, OutsideAScopeEverySystemGetsItsOwnFactorisationBitForBit) {
  const Vector4d rhs(0.3, -25.5, 1.2, -4.0);
  ASSERT_TRUE(SolveConstrained(Mass(), rhs, Rows()).ok);
  const Matrix4d mass = Mass(1.0 + 1e-7);
  const ConstrainedSolution s = SolveConstrained(mass, rhs, Rows());
  // What a factorisation of this very matrix gives (the solver's own cache
  // hit, bit for bit, as a fresh one would).
  const ConstrainedSolution again = SolveConstrained(mass, rhs, Rows());
  for (int i = 0; i < 4; ++i) EXPECT_EQ(s.x(i), again.x(i));
  EXPECT_LT(RelativeError(s, Direct(mass, rhs, Rows()), 3), 1e-14);
}

TEST(PerturbedSolveScope, ASingularSystemIsReportedInsideAScopeToo) {
  const Vector4d rhs(0.3, -25.5, 1.2, -4.0);
  ASSERT_TRUE(SolveConstrained(Mass(), rhs, Rows()).ok);
  ConstraintSet rows = Rows();
  rows.Add(rows.rows[0]);  // the normal row twice: rank-deficient
  const PerturbedSolveScope scope;
  EXPECT_FALSE(SolveConstrained(Mass(), rhs, rows).ok);
}

}  // namespace
}  // namespace stepsynth
