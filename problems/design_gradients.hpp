// Exact gradients of a ClimbProblem's objective and constraints at a design
// (issue 24): the trajectory sensitivities of the search run
// (core/sensitivity/trajectory_sensitivity.hpp) with respect to each free
// variable, mapped onto the constraints of problems/climb_problem.hpp. Each
// free variable is its own SensitivityParameter, written through
// DesignSpace::Apply (the same map from x to a scenario as every search
// evaluation), so problems/ needs no key table of commands/. The derivatives
// hold within the run's event sequence (`sequence`), which the gradient
// polish keeps (optimize/gradient_polish.hpp).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/sim/result.hpp"
#include "optimize/gradient_polish.hpp"
#include "problems/climb_problem.hpp"

namespace stepsynth::problems {

/// A constraint whose gradient is unknown (an infinite margin, a margin the
/// failure rule sets) is taken as locally constant when its normalised value
/// is at least this (1/2 cm of climb margin, 0.5 rad): it cannot become active
/// within a trust region's step. Nearer 0, the point has no gradients.
inline constexpr double kUnknownGradientSlack = 0.5;

struct DesignGradients {
  bool ok = false;             ///< every constraint's gradient is known or its constraint is slack
  std::string why;             ///< when not ok
  Result run;                  ///< the search run at x (SearchScenario)
  optimize::Evaluation evaluation;  ///< ClimbProblem::Assess of it (the nominal constraints)
  std::vector<double> objective;                 ///< d f / d x_j, SI
  std::vector<std::vector<double>> constraints;  ///< [i][j], in ConstraintNames() order
  std::vector<bool> known;
  std::string sequence;        ///< EventSequence(run)
  std::vector<std::string> warnings;  ///< the sensitivities' (a reset branch change within the step, ...)
};

/// The run's events in order, as kinds and sides ("front liftoff, ..."): the mode sequence of the derivatives.
std::string EventSequence(const Result& run);

/// The gradients at x (the problem's free variables, SI). A robust problem's
/// success_probability has none (known = false; not ok). Never throws: a
/// failed run or sensitivity computation is `why`.
DesignGradients ComputeDesignGradients(const ClimbProblem& problem, const std::vector<double>& x);

/// The oracle of the gradient polish for an evaluator whose constraints are
/// `names`: the problem's own (by name; "climbed" is the synthesis's progress,
/// constant 0 in a climbing sequence), and "objective_bound" of a later
/// round, (bound - f) / (0.1 |bound|), when `objective_bound` is given.
optimize::GradientOracle MakeGradientOracle(const ClimbProblem& problem, const std::vector<std::string>& names,
                                            std::optional<double> objective_bound = std::nullopt);

/// The KKT check of the answer x of `problem` (its nominal constraints),
/// with `robust_probability` > 0 noting that a robust requirement's
/// constraint is not part of the check (then never "local optimum").
optimize::KktCheck CheckDesignOptimality(const ClimbProblem& problem, const std::vector<double>& x,
                                         double robust_probability = 0.0, const optimize::KktOptions& options = {});

}  // namespace stepsynth::problems
