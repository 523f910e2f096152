// A local polish on exact gradients (issue 24): NLopt's LD_SLSQP or LD_MMA,
// or Ipopt (limited-memory Hessian; optimize/ipopt_subsolve.hpp), from one point, on the objective and constraints of the evaluator's
// problem, with the derivatives from a GradientOracle (the climb's
// trajectory sensitivities: problems/design_gradients.hpp), held to the start
// point's mode sequence. The derivatives hold only within one sequence of
// contact events, so each sub-solve runs inside a trust region around the
// best accepted point; a trial whose sequence differs from the start's (or
// whose gradients are unknown) is rejected (optimize/polish_trials.hpp): the
// sub-solve stops there and the next one starts from the best accepted point
// in a region `shrink` times smaller (for Ipopt too, unless
// `ipopt_backtracks`). A sub-solve that ends on its region's edge grows it by `grow`.
// It ends when a sub-solve converges inside its region, when the region is
// below `min_region`, or on the budget. At the end, the KKT check
// (optimize/kkt_check.hpp) of the best accepted point.
//
// Cannot proceed (GradientPolishOutcome::proceeded = false) when the start
// point does not evaluate or the oracle gives no gradients there; the caller
// then falls back to the derivative-free polish (problems/synthesis_phases.cpp).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "optimize/evaluator.hpp"
#include "optimize/kkt_check.hpp"

namespace stepsynth::optimize {

/// The derivatives of the evaluator's problem at one point, SI per SI.
struct PointGradients {
  bool ok = false;          ///< false: no gradients here (`why` says why)
  std::string why;
  std::vector<double> objective;                    ///< d f / d x_j
  std::vector<std::vector<double>> constraints;     ///< [i][j] = d g_i / d x_j, every constraint of the problem
  std::vector<bool> known;                          ///< per constraint: its gradient is known (false: inactive-only use)
  /// The mode sequence the gradients hold for (e.g. the run's event kinds in
  /// order); the polish accepts only points with the start's sequence.
  std::string sequence;
};

/// The gradients at x (SI), given the evaluator's point there. Called from
/// the polishing thread only; may be expensive (a sensitivity run).
using GradientOracle = std::function<PointGradients(const std::vector<double>& x, const Point& point)>;

struct GradientPolishOptions {
  /// "LD_SLSQP", "LD_MMA" (NLopt's names without "NLOPT_") or "ipopt".
  std::string algorithm = "LD_SLSQP";
  double initial_region = 0.05;  ///< the first trust region's half-width, share of each variable's range, (0, 1]
  double shrink = 0.25;          ///< the region's factor after a rejected trial, (0, 1)
  double grow = 2.0;             ///< its factor after a sub-solve that ended on the region's edge, >= 1
  double min_region = 1e-6;      ///< ends when the region is below this share of the ranges
  int max_subproblems = 12;      ///< sub-solves (NLopt runs) at most
  double xtol_rel = 1e-7;        ///< each sub-solve's relative step tolerance (scaled variables)
  double ftol_rel = 1e-10;       ///< each sub-solve's relative objective tolerance (NLopt's)
  double ipopt_tol = 1e-8;       ///< each Ipopt sub-solve's `tol` (its scaled NLP error), > 0
  int ipopt_max_iterations = 100;  ///< each Ipopt sub-solve's `max_iter`, >= 1
  /// Ipopt only. false (the default): the sub-solve stops at a rejected
  /// trial and the next starts in a region `shrink` times smaller (NLopt's
  /// rule); true: a rejected trial is a false from Ipopt's evaluation, its
  /// line search backs off and the sub-solve goes on (a failed solve still
  /// shrinks the region). Measured on a sequence boundary (tests/optimize/
  /// gradient_polish_test.cpp, ShrinkingCostsLessThanBacktracking...):
  /// backtracking pushes against the boundary every iteration and used the
  /// whole budget of 2000 evaluations (1976 trials rejected) where
  /// shrinking used 49, to the same point.
  bool ipopt_backtracks = false;
  KktOptions kkt;                ///< the check at the end

  /// false with a message naming the option and its allowed range.
  bool IsValid(std::string* error) const;
};

struct GradientPolishOutcome {
  /// false: the start point gave no gradients (or did not evaluate): nothing
  /// was polished and `message` says why; the caller falls back.
  bool proceeded = false;
  PointPtr best;               ///< the best accepted point (the start when nothing better was accepted)
  std::string message;         ///< "LD_SLSQP on exact gradients: ...", or why it could not proceed
  /// The last sub-solve's own status: NLopt's result name ("XTOL_REACHED") or
  /// Ipopt's ("Solve_Succeeded"); empty when it did not proceed.
  std::string solver_status;
  int gradient_evaluations = 0;  ///< oracle calls (each a sensitivity run)
  int rejected = 0;            ///< trials rejected: another sequence or no gradients
  int subproblems = 0;
  std::optional<KktCheck> kkt; ///< at `best` (when it proceeded)
};

/// Polishes from x0 (SI) within ctx's remaining budget (ctx.limit) and the
/// evaluator's wall time. ctx.best ends as the better of its value before the
/// call and the best accepted point: a rejected trial is never the polish's best.
GradientPolishOutcome GradientPolish(Evaluator& evaluator, StartContext& ctx, const std::vector<double>& x0,
                                     const GradientOracle& oracle, const GradientPolishOptions& options = {});

}  // namespace stepsynth::optimize
