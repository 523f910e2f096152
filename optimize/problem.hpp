// One description of a design optimisation problem, independent of the
// back-end that solves it (optimize/solver.hpp): named, bounded, scaled
// decision variables, an objective to minimise and inequality constraints
// g_i(x) >= 0, all evaluated through simulations.
#pragma once

#include <string>
#include <vector>

namespace stepsynth::optimize {

struct Variable {
  std::string name;        ///< e.g. "slider.height"
  std::string unit;        ///< SI unit of the value, e.g. "m"
  double lower = 0.0;      ///< bound, SI
  double upper = 1.0;      ///< bound, SI
  double initial = 0.5;    ///< starting point, SI, inside the bounds
  /// Typical magnitude; the back-ends work on x / scale so that every
  /// variable is O(1). Defaults to upper - lower when <= 0.
  double scale = 0.0;
};

/// The result of evaluating one point.
struct Evaluation {
  double objective = 0.0;
  std::vector<double> constraints;  ///< g_i(x), feasible when >= 0, one per Problem::ConstraintNames()
  bool ok = true;                   ///< false: the point could not be evaluated (a solver failure); message says why
  std::string message;
};

class Problem {
 public:
  virtual ~Problem() = default;
  virtual std::vector<Variable> Variables() const = 0;
  virtual std::vector<std::string> ConstraintNames() const = 0;
  /// Pure function of x (SI values, in the order of Variables()). Must be
  /// safe to call concurrently from several threads. Must not throw.
  virtual Evaluation Evaluate(const std::vector<double>& x) const = 0;
};

}  // namespace stepsynth::optimize
