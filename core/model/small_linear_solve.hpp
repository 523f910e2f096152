// Closed-form solves of the small dense systems of the rigid model's contact
// dynamics. SolveDynamics reduces each phase to n <= 4 equations
// in the free accelerations; a general pivoted LU of a dynamic-size matrix
// costs ~700 instructions for them, more than all the physics around it.
// Here n = 1, 2, 3 are solved by Cramer's rule with the cofactors written out
// (the matrices are small, well scaled and far from singular: the forward
// error is of the LU's order, cond * eps), n = 4 (free flight) by Eigen's
// fixed-size LU. A singular system gives a non-finite solution, as the LU
// does, which SolveDynamics reports as `ok = false`.
#pragma once

#include <Eigen/Dense>

namespace stepsynth {

/// A system of n <= 4 equations: the top-left n x n block of `a` and the
/// first n entries of `b`. Writes the solution to the first n entries of `x`.
inline void SolveSmallSystem(int n, const Eigen::Matrix4d& a, const Eigen::Vector4d& b, Eigen::Vector4d& x) {
  switch (n) {
    case 1:
      x(0) = b(0) / a(0, 0);
      return;
    case 2: {
      const double inv_det = 1.0 / (a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0));
      x(0) = (b(0) * a(1, 1) - a(0, 1) * b(1)) * inv_det;
      x(1) = (a(0, 0) * b(1) - b(0) * a(1, 0)) * inv_det;
      return;
    }
    case 3: {
      // Cofactors of the first row; x = adj(a) b / det(a).
      const double c00 = a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1);
      const double c01 = a(1, 2) * a(2, 0) - a(1, 0) * a(2, 2);
      const double c02 = a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0);
      const double inv_det = 1.0 / (a(0, 0) * c00 + a(0, 1) * c01 + a(0, 2) * c02);
      const double c10 = a(0, 2) * a(2, 1) - a(0, 1) * a(2, 2);
      const double c11 = a(0, 0) * a(2, 2) - a(0, 2) * a(2, 0);
      const double c12 = a(0, 1) * a(2, 0) - a(0, 0) * a(2, 1);
      const double c20 = a(0, 1) * a(1, 2) - a(0, 2) * a(1, 1);
      const double c21 = a(0, 2) * a(1, 0) - a(0, 0) * a(1, 2);
      const double c22 = a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0);
      x(0) = (c00 * b(0) + c10 * b(1) + c20 * b(2)) * inv_det;
      x(1) = (c01 * b(0) + c11 * b(1) + c21 * b(2)) * inv_det;
      x(2) = (c02 * b(0) + c12 * b(1) + c22 * b(2)) * inv_det;
      return;
    }
    case 4:
      x = a.partialPivLu().solve(b);
      return;
    default:
      return;
  }
}

}  // namespace stepsynth
