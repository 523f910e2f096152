// One sub-solve of the gradient polish with Ipopt (GradientPolishOptions::
// algorithm = "ipopt", optimize/gradient_polish.hpp): Ipopt on the exact
// gradients of the objective and the constraints' Jacobian, its
// limited-memory quasi-Newton Hessian, inside the trust region [lower, upper]
// (scaled), from u0. A trial the record rejects (optimize/polish_trials.hpp)
// is a false from Ipopt's evaluation, so its line search backs off; the
// record's stop (budget, or a rejection when it stops on rejection) ends
// Ipopt at its next iteration (User_Requested_Stop).
#pragma once

#include <string>
#include <vector>

#include "optimize/polish_trials.hpp"

namespace stepsynth::optimize {

/// How a sub-solve ended, whichever solver ran it.
struct SubSolveEnd {
  std::string code;     ///< the solver's own status: NLopt's result name, or Ipopt's ApplicationReturnStatus name
  bool failed = false;  ///< the solver failed (or was stopped) rather than converged
};

struct IpoptSubSolveOptions {
  double tol = 1e-8;         ///< Ipopt's `tol` (scaled NLP error), > 0
  int max_iterations = 100;  ///< Ipopt's `max_iter` per sub-solve, >= 1
};

/// Never throws; holds IpoptSolveLock() (optimize/ipopt_application.hpp) for the solve.
SubSolveEnd RunIpoptSubSolve(PolishTrials& trials, const std::vector<double>& lower, const std::vector<double>& upper,
                             const std::vector<double>& u0, const IpoptSubSolveOptions& options);

}  // namespace stepsynth::optimize
