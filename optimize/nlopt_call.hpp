// One NLopt optimisation over the evaluator's scaled variables: the callbacks
// (objective, constraints, finite-difference gradients for LD_ algorithms),
// the optional penalty objective and the mapping of NLopt's exceptions to its
// result codes. Both the back-end (optimize/nlopt_backend.cpp) and the
// synthesis polish (optimize/local_polish.cpp) run NLopt through it.
//
// NLopt 2.7.1's C++ optimize() throws for every negative result
// (roundoff_limited and forced_stop included) while x still holds the best
// point; the callbacks catch everything themselves and stop NLopt with
// force_stop(). The best point is the evaluator's (StartContext::best), not
// NLopt's idea of it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlopt.hpp>

#include "optimize/evaluator.hpp"

namespace stepsynth::optimize {

struct NloptCall {
  std::string algorithm = "LN_COBYLA";  ///< NLopt's name without "NLOPT_"
  /// Constraints as the evaluator's quadratic penalty on the objective
  /// (objective + penalty * sum max(0, -g_i)^2) instead of NLopt constraints.
  bool penalty = false;
  /// The objective of a failed simulation: empty = worse than anything seen
  /// this run (largest value + penalty * (1 + |largest|)); else this value.
  std::optional<double> failed_value;
  /// Initial step as a share of each scaled variable's range; 0 = NLopt's own.
  double initial_step_share = 0.0;
  double xtol_rel = 0.0;  ///< relative step tolerance; 0 = off (NLopt's default)
  double ftol_rel = 0.0;  ///< relative objective tolerance; 0 = off
  /// The local optimiser of G_MLSL_LDS (with the same tolerances); empty = none.
  std::string local_algorithm;
};

struct NloptCallResult {
  nlopt::result code = nlopt::FAILURE;
  std::string callback_error;  ///< an exception caught in a callback (then code is FORCED_STOP)
  std::string setup_error;     ///< an exception while setting NLopt up or running it
};

/// Runs NLopt from x0 (SI) within ctx's limit (ctx.limit - ctx.used
/// evaluations) and the evaluator's remaining wall time. Never throws: an
/// unknown algorithm name or NLopt's invalid arguments become INVALID_ARGS,
/// bad_alloc OUT_OF_MEMORY, anything else FAILURE, with setup_error set.
NloptCallResult RunNlopt(Evaluator& evaluator, StartContext& ctx, const NloptCall& call,
                         const std::vector<double>& x0);

/// NLopt's name of a result code ("XTOL_REACHED"), "unknown result" if none.
/// An int, so that a code NLopt does not define is representable.
const char* NloptResultName(int code);

}  // namespace stepsynth::optimize
