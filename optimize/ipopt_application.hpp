// What every Ipopt solve of stepsynth shares (the back-end,
// optimize/ipopt_backend.cpp, and the gradient polish's sub-solves,
// optimize/ipopt_subsolve.cpp): the process-wide lock, the application with
// the options both set, and the names of Ipopt's return codes.
//
// Debian's Ipopt 3.11.9 uses the sequential MUMPS, which is not thread-safe:
// hold IpoptSolveLock() for the whole of every solve.
#pragma once

#include <mutex>
#include <string>

#include <coin/IpIpoptApplication.hpp>

namespace stepsynth::optimize {

/// The one lock of every Ipopt solve in the process.
std::mutex& IpoptSolveLock();

/// The options an Ipopt solve of stepsynth sets (others stay Ipopt's defaults).
struct IpoptSettings {
  double tol = 1e-8;              ///< Ipopt's `tol`: the scaled NLP error at convergence, > 0
  double constr_viol_tol = 1e-4;  ///< Ipopt's `constr_viol_tol`, absolute, > 0
  int max_iter = 3000;            ///< Ipopt's `max_iter`, >= 0
  /// Ipopt's `bound_push` and `bound_frac` (how far inside its bounds the
  /// start is moved, absolute and as a share of the interval); 0: Ipopt's
  /// defaults (0.01 both).
  double bound_push = 0.0;
};

/// An initialised application: print_level 0 (no banner), the limited-memory
/// Hessian, `settings`, no CPU-time limit (the wall time is the caller's to
/// check, in intermediate_callback) and no ipopt.opt read from the working
/// directory. Null with `error` set when Ipopt refuses an option or fails
/// to initialise.
Ipopt::SmartPtr<Ipopt::IpoptApplication> MakeIpoptApplication(const IpoptSettings& settings, std::string* error);

/// Ipopt's name of a return status ("Solve_Succeeded").
/// Takes the status as an int (an ApplicationReturnStatus converts to it), so
/// that a value outside the enum, e.g. a newer Ipopt's, is named "unknown"
/// instead of being loaded as the enum (undefined behaviour, UBSan).
const char* IpoptStatusName(int status);

}  // namespace stepsynth::optimize
