// The first-order optimality (KKT) check of a point of
//   min f(x)  subject to  g_i(x) >= 0,  lower <= x <= upper:
// the constraints within `active_constraint` of 0 and the bounds within
// `active_bound` of their value are the active set; the multipliers
// lambda >= 0 come from a non-negative least-squares fit of grad f onto the
// active constraints' gradients and the active bounds' normals
// (optimize/nonnegative_least_squares.hpp), and the residual is what is left
// of grad f, in the scaled variables x / scale, relative to |grad f|:
//   r = || grad f - sum lambda_i grad g_i - sum mu_l e_l + sum mu_u e_u ||_inf / || grad f ||_inf.
// r <= tolerance at a feasible point is a checked claim "first-order local
// optimum" (stationarity, dual feasibility by construction, complementarity by
// the active set); it says nothing about second order.
#pragma once

#include <string>
#include <vector>

#include "optimize/problem.hpp"

namespace stepsynth::optimize {

struct KktOptions {
  /// The verdict's threshold on the relative residual r (above). 1e-3: the
  /// gradients are exact to ~1e-6 relative (docs/sensitivities.md), so a
  /// residual above it is the point's, not the gradients' noise.
  double tolerance = 1e-3;
  /// |g_i| <= this (the constraints' own normalised units: 1e-4 of 1 cm of
  /// climb margin is 1 um) counts as active.
  double active_constraint = 1e-4;
  /// A variable within this share of its range of a bound is at it.
  double active_bound = 1e-6;
  /// g_i >= -this counts as satisfied (optimize::Options::constraint_tolerance).
  double feasibility = 1e-7;
};

/// The point and its derivatives, SI (per SI of each variable).
struct KktInput {
  std::vector<Variable> variables;
  std::vector<double> x;
  std::vector<double> objective_gradient;               ///< d f / d x_j
  std::vector<std::string> constraint_names;
  std::vector<double> constraints;                      ///< g_i(x)
  std::vector<std::vector<double>> constraint_gradients; ///< [i][j] = d g_i / d x_j
  /// Per constraint: false when its gradient is unknown (then the check of a
  /// point where it is active is not made). Empty: every gradient known.
  std::vector<bool> gradient_known;
};

struct KktCheck {
  bool checked = false;     ///< the residual was computed (false: `why` says what was missing)
  bool feasible = false;
  double residual = 0.0;    ///< r above (0 when grad f = 0 and nothing is active)
  std::vector<std::string> active_bounds;       ///< "slider.height (lower)", ...
  std::vector<std::string> active_constraints;  ///< constraint names
  std::vector<double> multipliers;              ///< per active constraint, then per active bound, >= 0 (scaled units)
  /// grad f - sum of the fitted multipliers times the active gradients, in
  /// the scaled variables: -this is a first-order feasible descent direction
  /// (the NNLS optimum has A^T r <= 0), empty when not checked.
  std::vector<double> residual_vector;
  bool local_optimum = false;  ///< checked, feasible and residual <= tolerance
  std::string why;             ///< when not a local optimum: why not
  double tolerance = 0.0;      ///< KktOptions::tolerance used
  /// "local optimum (KKT residual 3.2e-09 <= 1e-03)" or "not a checked local optimum (WHY)".
  std::string Verdict() const;
};

KktCheck CheckKkt(const KktInput& input, const KktOptions& options = {});

}  // namespace stepsynth::optimize
