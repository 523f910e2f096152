// Solve(options, problem) -> Summary, with NLopt or Ipopt behind it, in the
// style of Ceres's Solver::Options / Solver::Summary.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "optimize/problem.hpp"

namespace stepsynth::optimize {

enum class Backend { kNlopt, kIpopt };

struct Options {
  Backend backend = Backend::kNlopt;
  /// NLopt algorithm, by NLopt's name without the "NLOPT_" prefix: global
  /// "GN_ISRES" (default; handles inequality constraints), "GN_CRS2_LM",
  /// "GN_DIRECT_L", "G_MLSL_LDS" (with local_algorithm); local "LN_COBYLA",
  /// "LN_BOBYQA" (bounds only: constraints go into a penalty, said in the
  /// summary), "LD_SLSQP" (finite-difference gradients). Ignored by Ipopt.
  std::string algorithm = "GN_ISRES";
  std::string local_algorithm = "LN_COBYLA";  ///< for G_MLSL_LDS and the polish after a global run
  bool polish = true;              ///< after a global NLopt method, refine the best point with local_algorithm
  /// With polish, the share of max_evaluations the global phase may use; the
  /// polish gets the rest (and whatever the global phase left), in (0, 1].
  double global_fraction = 0.7;
  int max_evaluations = 3000;      ///< objective+constraint evaluations (simulations) in all, per start
  double max_time_s = 120.0;       ///< wall-clock budget for the whole solve
  double xtol_rel = 1e-6;          ///< relative step tolerance (scaled variables)
  double ftol_rel = 1e-9;          ///< relative objective tolerance
  double constraint_tolerance = 1e-7;  ///< g_i >= -this counts as satisfied
  int starts = 1;                  ///< multi-start: independent starts from seeded random points (the first from Variable::initial)
  unsigned seed = 1;               ///< random seed (NLopt's stochastic methods and the start points)
  int threads = 0;                 ///< worker threads for independent evaluations; 0 = all cores
  double fd_relative_step = 1e-6;  ///< finite-difference step, relative to each variable's scale (SLSQP, Ipopt)
  bool fd_central = true;          ///< central differences (2n simulations per gradient); false: forward (n)
  bool progress = true;            ///< one line per improvement on stderr (at most two a second, and a last one)
  /// How the progress lines print an objective (the minimised value): with
  /// its unit, as the question reads it (set by commands/optimise_run.cpp);
  /// empty: the bare number.
  std::function<std::string(double)> objective_text;
  /// A minimised objective as the progress lines print it (objective_text, or "%.6g").
  std::string ShowObjective(double minimised) const;
  /// Bound-only methods (GN_CRS2_LM, GN_DIRECT_L, G_MLSL_LDS, LN_BOBYQA)
  /// minimise objective + penalty * sum_i max(0, -g_i)^2; the reported best
  /// point is still the best feasible one evaluated.
  double penalty = 1e3;
  /// Ipopt: maximum iterations; L-BFGS Hessian always.
  int ipopt_max_iterations = 200;
  /// Ipopt: convergence tolerance "tol" (scaled NLP error); Ipopt's own
  /// default 1e-8 is too tight for finite-difference gradients.
  double ipopt_tol = 1e-6;

  /// false with a message naming the option and the allowed range.
  bool IsValid(std::string* error) const;
};

enum class Status {
  kConverged,       ///< a stopping tolerance was met at a feasible point
  kMaxEvaluations,  ///< evaluation budget used up; best feasible point returned
  kMaxTime,
  kInterrupted,     ///< Ctrl-C (or RequestStop()); best point so far returned
  kInfeasible,      ///< no evaluated point satisfied every constraint; best infeasible point returned
  kFailed,          ///< the back-end failed (message says how)
  kInvalidOptions,
};
const char* ToString(Status s);

struct HistoryEntry {
  int evaluation = 0;            ///< 1-based index
  double objective = 0.0;
  double worst_constraint = 0.0; ///< min_i g_i (negative: violated)
  bool ok = true;
};

struct Summary {
  Status status = Status::kFailed;
  std::string message;           ///< why it stopped, in words (incl. the back-end's own code)
  /// What ended the search: "time" (max_time), "evaluations" (max_evaluations),
  /// "convergence" (the method's own criterion), "interrupt" (Ctrl-C or
  /// SIGTERM); empty when the back-end does not say.
  std::string stopped_by;
  std::string backend;           ///< "nlopt GN_ISRES + LN_COBYLA", "ipopt 3.11.9"...
  std::vector<std::string> variable_names;
  std::vector<Variable> variables;  ///< the problem's variables (units, bounds, scales), for FullReport
  std::vector<double> x;         ///< best point (SI); feasible if any feasible point was seen
  double objective = 0.0;
  std::vector<std::string> constraint_names;
  std::vector<double> constraints;
  bool feasible = false;
  std::string worst_constraint_name;  ///< the most violated (or least slack) constraint at x
  int evaluations = 0;
  int starts_completed = 0;
  double wall_time_s = 0.0;
  std::vector<HistoryEntry> history;  ///< every evaluation, in order of completion

  std::string BriefReport() const;
  std::string FullReport() const;
};

/// Minimises problem's objective subject to its constraints and bounds.
/// Never throws for a valid problem: failures are in the Summary.
Summary Solve(const Options& options, const Problem& problem);

/// Asks any running Solve to stop at the next evaluation and return the best
/// point so far (safe to call from a signal handler). The request stays until
/// ResetStop(): a Solve started meanwhile returns kInterrupted at once.
void RequestStop();
/// Installs a SIGINT and SIGTERM handler that calls RequestStop() and records
/// the signal (optimize/stop.hpp; the CLI does this); a second signal while the
/// request is pending terminates as usual.
void InstallInterruptHandler();
/// Clears a previous stop request.
void ResetStop();

}  // namespace stepsynth::optimize
