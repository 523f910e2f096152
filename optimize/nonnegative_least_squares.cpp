#include "optimize/nonnegative_least_squares.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace stepsynth::optimize {

NnlsResult SolveNonnegativeLeastSquares(const std::vector<std::vector<double>>& columns, const std::vector<double>& b_in,
                                        double tolerance, int max_iterations) {
  const int rows = static_cast<int>(b_in.size());
  const int cols = static_cast<int>(columns.size());
  Eigen::MatrixXd a(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) a(i, j) = columns[static_cast<std::size_t>(j)].at(static_cast<std::size_t>(i));
  const Eigen::VectorXd b = Eigen::Map<const Eigen::VectorXd>(b_in.data(), rows);
  if (max_iterations <= 0) max_iterations = 3 * std::max(cols, 1) + 10;

  Eigen::VectorXd z = Eigen::VectorXd::Zero(cols);
  std::vector<bool> passive(static_cast<std::size_t>(cols), false);
  NnlsResult out;
  const double scale = cols > 0 ? std::max((a.transpose() * b).cwiseAbs().maxCoeff(), 1e-300) : 1.0;
  // The least-squares solution on the passive columns (zero elsewhere).
  auto solve_passive = [&]() {
    std::vector<int> idx;
    for (int j = 0; j < cols; ++j)
      if (passive[static_cast<std::size_t>(j)]) idx.push_back(j);
    Eigen::MatrixXd ap(rows, static_cast<int>(idx.size()));
    for (std::size_t k = 0; k < idx.size(); ++k) ap.col(static_cast<int>(k)) = a.col(idx[k]);
    const Eigen::VectorXd zp = ap.colPivHouseholderQr().solve(b);
    Eigen::VectorXd s = Eigen::VectorXd::Zero(cols);
    for (std::size_t k = 0; k < idx.size(); ++k) s(idx[k]) = zp(static_cast<int>(k));
    return s;
  };
  while (out.iterations < max_iterations) {
    const Eigen::VectorXd w = a.transpose() * (b - a * z);
    int enter = -1;
    double best = tolerance * scale;
    for (int j = 0; j < cols; ++j)
      if (!passive[static_cast<std::size_t>(j)] && w(j) > best) best = w(j), enter = j;
    if (enter < 0) {
      out.converged = true;
      break;
    }
    ++out.iterations;
    passive[static_cast<std::size_t>(enter)] = true;
    // Inner loop: step towards the passive least-squares solution until it is
    // non-negative, dropping the columns that reach 0 on the way.
    for (int inner = 0; inner < 3 * cols + 3; ++inner) {
      const Eigen::VectorXd s = solve_passive();
      bool positive = true;
      for (int j = 0; j < cols; ++j)
        if (passive[static_cast<std::size_t>(j)] && s(j) <= 0.0) positive = false;
      if (positive) {
        z = s;
        break;
      }
      double alpha = std::numeric_limits<double>::infinity();
      for (int j = 0; j < cols; ++j)
        if (passive[static_cast<std::size_t>(j)] && s(j) <= 0.0) alpha = std::min(alpha, z(j) / (z(j) - s(j)));
      z += alpha * (s - z);
      const double zero = 1e-14 * std::max(1.0, z.cwiseAbs().maxCoeff());
      for (int j = 0; j < cols; ++j)
        if (passive[static_cast<std::size_t>(j)] && z(j) <= zero) passive[static_cast<std::size_t>(j)] = false, z(j) = 0.0;
    }
  }
  out.z.assign(z.data(), z.data() + cols);
  out.residual = (a * z - b).norm();
  return out;
}

}  // namespace stepsynth::optimize
