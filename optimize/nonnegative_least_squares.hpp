// Non-negative least squares, min ||A z - b||_2 subject to z >= 0, by
// Lawson and Hanson's active-set method (Solving Least Squares Problems,
// 1974, chapter 23). For the small systems of a KKT check (columns: the
// active constraints' and bounds' gradients, rows: the free variables), so
// dense and unblocked.
#pragma once

#include <vector>

namespace stepsynth::optimize {

struct NnlsResult {
  std::vector<double> z;   ///< the solution, >= 0, one per column of A
  double residual = 0.0;   ///< ||A z - b||_2
  int iterations = 0;      ///< outer iterations (columns brought into the passive set)
  bool converged = false;  ///< the dual (A^T (b - A z)) is <= tolerance on every column at its bound
};

/// `a`: columns of A, each of b.size() entries (may be empty: z is empty and
/// the residual ||b||). `tolerance`: the dual feasibility threshold, relative
/// to max |A^T b| (Lawson-Hanson's stopping test).
NnlsResult SolveNonnegativeLeastSquares(const std::vector<std::vector<double>>& a, const std::vector<double>& b,
                                        double tolerance = 1e-12, int max_iterations = 0);

}  // namespace stepsynth::optimize
