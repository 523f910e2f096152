// What solver.cpp needs from each back-end: run one start from x0 and say
// how it ended. The best point is the evaluator's (StartContext::best), not
// the back-end's own idea of it.
#pragma once

#include <string>
#include <vector>

#include "optimize/evaluator.hpp"
#include "optimize/solver.hpp"

namespace stepsynth::optimize {

struct StartOutcome {
  Status status = Status::kFailed;  ///< before the feasibility check of the best point
  std::string message;              ///< the back-end's own codes, e.g. "GN_ISRES: MAXEVAL_REACHED; polish LN_COBYLA: XTOL_REACHED"
};

/// Algorithm names Options accepts (without "NLOPT_").
bool IsNloptGlobalAlgorithm(const std::string& name);
bool IsNloptLocalAlgorithm(const std::string& name);
/// Whether NLopt handles the constraints itself (else a penalty objective).
bool NloptHandlesConstraints(const std::string& name);
/// "nlopt 2.7.1 GN_ISRES + LN_COBYLA polish", with the penalty said where used.
std::string NloptBackendName(const Options& options, bool has_constraints);
/// Seeds NLopt's (thread-local) generator and runs one start.
StartOutcome RunNloptStart(Evaluator& evaluator, StartContext& ctx, const std::vector<double>& x0,
                           unsigned seed);

/// "ipopt 3.11.9 (L-BFGS, central finite differences)".
std::string IpoptBackendName(const Options& options);
/// One Ipopt solve from x0; never two at once in the process (MUMPS).
StartOutcome RunIpoptStart(Evaluator& evaluator, StartContext& ctx, const std::vector<double>& x0);

}  // namespace stepsynth::optimize
