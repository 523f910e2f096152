// A local polish for the synthesis strategy: NLopt's COBYLA (constraints
// handled natively) or BOBYQA (bound-constrained: constraints as the
// evaluator's quadratic penalty) from one point, with an initial step that is
// a share of each variable's range. optimize/nlopt_backend.cpp leaves NLopt's
// own initial step, which on a thin feasible sliver jumps straight out of it.
#pragma once

#include <string>
#include <vector>

#include "optimize/evaluator.hpp"

namespace stepsynth::optimize {

struct PolishOptions {
  std::string algorithm = "LN_COBYLA";  ///< or "LN_BOBYQA"
  double initial_step = 0.02;           ///< share of each variable's range, (0, 1]
  double xtol_rel = 1e-5;               ///< relative step tolerance (scaled variables)
};

struct PolishOutcome {
  PointPtr best;         ///< best by merit among the points this polish requested (may be null)
  std::string message;   ///< NLopt's result code, e.g. "LN_COBYLA: XTOL_REACHED"
};

/// Runs one polish from x0 (SI) within ctx's remaining budget (ctx.limit).
PolishOutcome Polish(Evaluator& evaluator, StartContext& ctx, const std::vector<double>& x0, const PolishOptions& options);

}  // namespace stepsynth::optimize
