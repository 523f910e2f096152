#include "optimize/kkt_check.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "optimize/nonnegative_least_squares.hpp"

namespace stepsynth::optimize {

std::string KktCheck::Verdict() const {
  if (local_optimum) return fmt::format("local optimum (KKT residual {:.2g} <= {:.0e})", residual, tolerance);
  return fmt::format("not a checked local optimum ({})", why);
}

KktCheck CheckKkt(const KktInput& in, const KktOptions& o) {
  KktCheck out;
  out.tolerance = o.tolerance;
  const std::size_t n = in.x.size();
  std::vector<double> scale(n, 1.0);
  for (std::size_t j = 0; j < n && j < in.variables.size(); ++j) {
    const Variable& v = in.variables[j];
    scale[j] = v.scale > 0.0 ? v.scale : v.upper - v.lower;
  }
  // Infeasible: no optimality claim, whatever the residual.
  out.feasible = true;
  std::string violated;
  for (std::size_t i = 0; i < in.constraints.size(); ++i)
    if (!(in.constraints[i] >= -o.feasibility)) {
      out.feasible = false;
      violated = fmt::format("{} = {:.3g}", in.constraint_names.at(i), in.constraints[i]);
      break;
    }
  // The active set and its columns, in the scaled variables u = x / scale.
  std::vector<std::vector<double>> columns;
  std::string unknown;
  for (std::size_t i = 0; i < in.constraints.size(); ++i) {
    if (!(std::abs(in.constraints[i]) <= o.active_constraint)) continue;
    const bool known = in.gradient_known.empty() || in.gradient_known[i];
    std::vector<double> c(n, 0.0);
    bool moves = false;
    for (std::size_t j = 0; known && j < n; ++j) {
      c[j] = in.constraint_gradients.at(i).at(j) * scale[j];
      moves = moves || c[j] != 0.0;
    }
    // A known gradient of exactly 0 (the synthesis's progress, held at 0 by
    // the event sequence) restricts no first-order move: not an active constraint.
    if (known && !moves) continue;
    out.active_constraints.push_back(in.constraint_names.at(i));
    if (!known) {
      unknown = in.constraint_names.at(i);
      continue;
    }
    columns.push_back(std::move(c));
  }
  for (std::size_t j = 0; j < n && j < in.variables.size(); ++j) {
    const Variable& v = in.variables[j];
    const double range = v.upper - v.lower;
    const bool at_lower = in.x[j] - v.lower <= o.active_bound * range;
    const bool at_upper = !at_lower && v.upper - in.x[j] <= o.active_bound * range;
    if (!at_lower && !at_upper) continue;
    out.active_bounds.push_back(fmt::format("{} ({})", v.name, at_lower ? "lower" : "upper"));
    // g = x - lower >= 0 has gradient +e_j (scaled: +scale * 1/scale = 1); u - x: -e_j.
    std::vector<double> c(n, 0.0);
    c[j] = at_lower ? 1.0 : -1.0;
    columns.push_back(std::move(c));
  }
  std::vector<double> grad(n);
  double grad_norm = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    grad[j] = in.objective_gradient.at(j) * scale[j];
    grad_norm = std::max(grad_norm, std::abs(grad[j]));
  }
  if (!unknown.empty()) {
    out.why = fmt::format("the active constraint {} has no gradient", unknown);
    return out;
  }
  for (double g : grad)
    if (!std::isfinite(g)) {
      out.why = "the objective's gradient is not finite";
      return out;
    }
  const NnlsResult fit = SolveNonnegativeLeastSquares(columns, grad);
  out.checked = true;
  out.multipliers = fit.z;
  double left = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    double r = grad[j];
    for (std::size_t k = 0; k < columns.size(); ++k) r -= fit.z[k] * columns[k][j];
    out.residual_vector.push_back(r);
    left = std::max(left, std::abs(r));
  }
  out.residual = grad_norm > 0.0 ? left / grad_norm : 0.0;
  if (!out.feasible) {
    out.why = fmt::format("infeasible: {}", violated);
  } else if (!(out.residual <= o.tolerance)) {
    out.why = fmt::format("KKT residual {:.2g} > {:.0e}", out.residual, o.tolerance);
  } else {
    out.local_optimum = true;
  }
  return out;
}

}  // namespace stepsynth::optimize
