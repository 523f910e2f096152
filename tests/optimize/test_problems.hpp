// Small analytic problems with known optima for the optimize/ tests.
#pragma once

#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include <functional>
#include <string>

#include "optimize/gradient_polish.hpp"
#include "optimize/problem.hpp"
#include "optimize/solver.hpp"

namespace stepsynth::optimize::testing {

/// min (x-1)^2 + (y-2)^2  s.t.  x + y <= 2: optimum (0.5, 1.5), f = 0.5.
class ConstrainedQuadratic : public Problem {
 public:
  std::vector<Variable> Variables() const override {
    return {{"x", "m", -1.0, 3.0, -0.5, 0.0}, {"y", "m", -1.0, 3.0, -0.5, 0.0}};
  }
  std::vector<std::string> ConstraintNames() const override { return {"sum_limit"}; }
  Evaluation Evaluate(const std::vector<double>& x) const override {
    calls.fetch_add(1);
    Evaluation e;
    e.objective = std::pow(x[0] - 1.0, 2) + std::pow(x[1] - 2.0, 2);
    e.constraints = {2.0 - x[0] - x[1]};
    return e;
  }
  mutable std::atomic<int> calls{0};
};

/// Rosenbrock (1-x)^2 + 100 (y-x^2)^2 with x <= 0.8: the optimum sits on the
/// bound, (0.8, 0.64), f = 0.04. No constraints.
class BoundedRosenbrock : public Problem {
 public:
  std::vector<Variable> Variables() const override {
    return {{"x", "1", -2.0, 0.8, -1.2, 0.0}, {"y", "1", -1.0, 3.0, 1.0, 0.0}};
  }
  std::vector<std::string> ConstraintNames() const override { return {}; }
  Evaluation Evaluate(const std::vector<double>& x) const override {
    Evaluation e;
    e.objective = std::pow(1.0 - x[0], 2) + 100.0 * std::pow(x[1] - x[0] * x[0], 2);
    return e;
  }
};

/// x + y >= 10 cannot hold in [0, 2]^2: the least violation is at (2, 2),
/// violated by 6; "x_nonnegative" always holds.
class InfeasibleProblem : public Problem {
 public:
  std::vector<Variable> Variables() const override {
    return {{"x", "m", 0.0, 2.0, 1.0, 0.0}, {"y", "m", 0.0, 2.0, 1.0, 0.0}};
  }
  std::vector<std::string> ConstraintNames() const override { return {"x_nonnegative", "reach"}; }
  Evaluation Evaluate(const std::vector<double>& x) const override {
    Evaluation e;
    e.objective = x[0] * x[0] + x[1] * x[1];
    e.constraints = {x[0], x[0] + x[1] - 10.0};
    return e;
  }
};

/// ConstrainedQuadratic whose evaluation fails (ok = false) for x > 1, half
/// of x's range [-1, 3]; the optimum (0.5, 1.5) is in the good half.
class HalfFailingQuadratic : public ConstrainedQuadratic {
 public:
  Evaluation Evaluate(const std::vector<double>& x) const override {
    if (x[0] > 1.0) {
      Evaluation e;
      e.ok = false;
      e.message = "simulation diverged";
      return e;
    }
    return ConstrainedQuadratic::Evaluate(x);
  }
};

/// ConstrainedQuadratic taking `delay` per evaluation, like a simulation.
class SlowQuadratic : public ConstrainedQuadratic {
 public:
  explicit SlowQuadratic(std::chrono::microseconds delay) : delay_(delay) {}
  Evaluation Evaluate(const std::vector<double>& x) const override {
    std::this_thread::sleep_for(delay_);
    return ConstrainedQuadratic::Evaluate(x);
  }

 private:
  std::chrono::microseconds delay_;
};

/// Options for quick, quiet tests.
/// Exact gradients of ConstrainedQuadratic for the gradient polish;
/// `sequence_of` names the "event sequence" at x (default: one mode everywhere).
inline GradientOracle ConstrainedQuadraticGradients(std::function<std::string(const std::vector<double>&)> sequence_of = {}) {
  return [sequence_of](const std::vector<double>& x, const Point&) {
    PointGradients g;
    g.ok = true;
    g.objective = {2 * (x[0] - 1.0), 2 * (x[1] - 2.0)};
    g.constraints = {{-1.0, -1.0}};
    g.known = {true};
    g.sequence = sequence_of ? sequence_of(x) : "one mode";
    return g;
  };
}

/// Mode "A" for x <= boundary, else "B".
inline std::function<std::string(const std::vector<double>&)> ModesSplitAt(double boundary) {
  return [boundary](const std::vector<double>& x) { return std::string(x[0] <= boundary ? "A" : "B"); };
}

inline Options QuietOptions() {
  Options o;
  o.progress = false;
  o.threads = 1;
  o.max_time_s = 30.0;
  return o;
}

}  // namespace stepsynth::optimize::testing
