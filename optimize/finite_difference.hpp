// Finite-difference derivatives in the scaled variables u = x / scale, the
// stencil evaluated in parallel (Evaluator::EvaluateMany). One simulation
// gives the objective and every constraint, so the objective gradient and
// the constraint Jacobian come from the same points.
#pragma once

#include <functional>
#include <vector>

#include "optimize/evaluator.hpp"

namespace stepsynth::optimize {

struct Derivatives {
  PointPtr center;             ///< the point at u (null if refused)
  std::vector<double> grad;    ///< d value / du_j, n entries
  std::vector<double> jac;     ///< d g_i / du_j, row-major m x n
  bool ok = false;             ///< center evaluated and ok; components whose
                               ///< stencil points all failed are 0
};

/// Steps of options.fd_relative_step in u (fd_relative_step * scale in x),
/// central (options.fd_central) or forward; one-sided next to a bound or when
/// one side's evaluation failed. value(point) is the scalar whose gradient is
/// wanted (the objective, or a penalised one); it is only called for ok points.
Derivatives FiniteDifferences(Evaluator& evaluator, StartContext& ctx, const double* u,
                              const std::function<double(const Point&)>& value);

}  // namespace stepsynth::optimize
