#include "optimize/solver.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <random>
#include <thread>

#include <fmt/format.h>

#include "optimize/backend.hpp"
#include "optimize/evaluator.hpp"
#include "optimize/stop.hpp"
#include "optimize/thread_pool.hpp"

namespace stepsynth::optimize {

// ---- options ----------------------------------------------------------------

const char* ToString(Status s) {
  switch (s) {
    case Status::kConverged: return "CONVERGED";
    case Status::kMaxEvaluations: return "MAX_EVALUATIONS";
    case Status::kMaxTime: return "MAX_TIME";
    case Status::kInterrupted: return "INTERRUPTED";
    case Status::kInfeasible: return "INFEASIBLE";
    case Status::kFailed: return "FAILED";
    case Status::kInvalidOptions: return "INVALID_OPTIONS";
  }
  return "UNKNOWN";
}

std::string Options::ShowObjective(double minimised) const {
  return objective_text ? objective_text(minimised) : fmt::format("{:.6g}", minimised);
}

bool Options::IsValid(std::string* error) const {
  auto fail = [&](std::string message) {
    if (error) *error = std::move(message);
    return false;
  };
  if (backend != Backend::kNlopt && backend != Backend::kIpopt)
    return fail("backend: must be kNlopt or kIpopt");
  if (backend == Backend::kNlopt) {
    if (!IsNloptGlobalAlgorithm(algorithm) && !IsNloptLocalAlgorithm(algorithm))
      return fail(fmt::format(
          "algorithm: unknown NLopt algorithm '{}'; expected one of GN_ISRES, GN_CRS2_LM, "
          "GN_DIRECT_L, G_MLSL_LDS, LN_COBYLA, LN_BOBYQA, LD_SLSQP", algorithm));
    const bool needs_local = algorithm == "G_MLSL_LDS" || (polish && IsNloptGlobalAlgorithm(algorithm));
    if (needs_local && !IsNloptLocalAlgorithm(local_algorithm))
      return fail(fmt::format(
          "local_algorithm: unknown local NLopt algorithm '{}'; expected one of LN_COBYLA, "
          "LN_BOBYQA, LD_SLSQP", local_algorithm));
  }
  if (max_evaluations < 1)
    return fail(fmt::format("max_evaluations: must be >= 1, got {}", max_evaluations));
  if (!(max_time_s > 0.0) || !std::isfinite(max_time_s))
    return fail(fmt::format("max_time_s: must be > 0 and finite, got {}", max_time_s));
  if (!(xtol_rel >= 0.0) || !std::isfinite(xtol_rel))
    return fail(fmt::format("xtol_rel: must be >= 0 and finite, got {}", xtol_rel));
  if (!(ftol_rel >= 0.0) || !std::isfinite(ftol_rel))
    return fail(fmt::format("ftol_rel: must be >= 0 and finite, got {}", ftol_rel));
  if (!(constraint_tolerance >= 0.0) || !std::isfinite(constraint_tolerance))
    return fail(fmt::format("constraint_tolerance: must be >= 0 and finite, got {}", constraint_tolerance));
  if (starts < 1) return fail(fmt::format("starts: must be >= 1, got {}", starts));
  if (threads < 0 || threads > ThreadPool::kMaxWorkers)
    return fail(fmt::format("threads: must be 0 (all cores) to {}, got {}", ThreadPool::kMaxWorkers, threads));
  if (!(fd_relative_step > 0.0 && fd_relative_step <= 0.1))
    return fail(fmt::format("fd_relative_step: must be in (0, 0.1], got {}", fd_relative_step));
  if (!(penalty > 0.0) || !std::isfinite(penalty))
    return fail(fmt::format("penalty: must be > 0 and finite, got {}", penalty));
  if (!(global_fraction > 0.0 && global_fraction <= 1.0))
    return fail(fmt::format("global_fraction: must be in (0, 1], got {}", global_fraction));
  if (ipopt_max_iterations < 1)
    return fail(fmt::format("ipopt_max_iterations: must be >= 1, got {}", ipopt_max_iterations));
  if (!(ipopt_tol > 0.0) || !std::isfinite(ipopt_tol))
    return fail(fmt::format("ipopt_tol: must be > 0 and finite, got {}", ipopt_tol));
  return true;
}

// ---- solve -----------------------------------------------------------------

namespace {

bool ValidateProblem(const std::vector<Variable>& vars, std::string* error) {
  if (vars.empty()) {
    *error = "problem: no variables";
    return false;
  }
  for (std::size_t j = 0; j < vars.size(); ++j) {
    const Variable& v = vars[j];
    const std::string name = v.name.empty() ? fmt::format("#{}", j) : "'" + v.name + "'";
    if (!std::isfinite(v.lower) || !std::isfinite(v.upper) || !(v.lower < v.upper)) {
      *error = fmt::format("problem: variable {} needs finite bounds lower < upper, got [{}, {}]",
                           name, v.lower, v.upper);
      return false;
    }
    if (!(v.initial >= v.lower && v.initial <= v.upper)) {
      *error = fmt::format("problem: variable {} initial {} is outside [{}, {}]", name, v.initial,
                           v.lower, v.upper);
      return false;
    }
    if (!std::isfinite(v.scale)) {
      *error = fmt::format("problem: variable {} has a non-finite scale", name);
      return false;
    }
  }
  return true;
}

std::vector<std::vector<double>> StartPoints(const std::vector<Variable>& vars, int starts,
                                             unsigned seed) {
  std::vector<std::vector<double>> points;
  std::vector<double> x0;
  for (const auto& v : vars) x0.push_back(v.initial);
  points.push_back(x0);
  std::mt19937 rng(seed);
  for (int k = 1; k < starts; ++k) {
    std::vector<double> x;
    for (const auto& v : vars) x.push_back(std::uniform_real_distribution<double>(v.lower, v.upper)(rng));
    points.push_back(std::move(x));
  }
  return points;
}

struct StartRecord {
  bool ran = false;
  StartOutcome outcome;
  PointPtr best;
};

/// Runs every start (in parallel for NLopt only: the Debian Ipopt, with
/// sequential MUMPS, must not run twice at once); a start is skipped once a
/// stop is requested or the wall time is used up.
std::vector<StartRecord> RunStarts(Evaluator& ev, const Options& options, const std::vector<std::vector<double>>& x0s,
                                   bool nlopt, int threads) {
  std::vector<StartRecord> records(x0s.size());
  auto run_start = [&](std::size_t k) {
    if (StopRequested() || ev.RemainingSeconds() <= 0.0) return;
    StartContext ctx;
    ctx.index = static_cast<int>(k);
    StartRecord& r = records[k];
    r.outcome = nlopt ? RunNloptStart(ev, ctx, x0s[k], options.seed + static_cast<unsigned>(k))
                      : RunIpoptStart(ev, ctx, x0s[k]);
    r.best = ctx.best;
    r.ran = true;
  };
  const int parallel_starts = nlopt ? std::min<int>(threads, options.starts) : 1;
  if (parallel_starts > 1) {
    std::atomic<std::size_t> next{0};
    std::vector<std::thread> workers;
    for (int t = 0; t < parallel_starts; ++t) {
      workers.emplace_back([&] {
        for (std::size_t k = next.fetch_add(1); k < x0s.size(); k = next.fetch_add(1)) run_start(k);
      });
    }
    for (auto& w : workers) w.join();
  } else {
    for (std::size_t k = 0; k < x0s.size(); ++k) run_start(k);
  }
  return records;
}

/// Which start found the best point, and whether time ran out for any.
struct StartsSeen {
  int best_start = -1;        ///< the start whose best is the overall best (else the first that ran; -1: none ran)
  bool any_max_time = false;  ///< a start ran out of time, or never ran for lack of it
  int completed = 0;
};

StartsSeen ReviewStarts(const std::vector<StartRecord>& records, const PointPtr& best) {
  StartsSeen seen;
  for (std::size_t k = 0; k < records.size(); ++k) {
    const StartRecord& r = records[k];
    if (!r.ran) {
      seen.any_max_time = seen.any_max_time || !StopRequested();
      continue;
    }
    ++seen.completed;
    seen.any_max_time = seen.any_max_time || r.outcome.status == Status::kMaxTime;
    // Better() is a total order (ties broken on x): "neither is better" is the same point.
    if (seen.best_start < 0 && r.best && best && !Better(*best, *r.best) && !Better(*r.best, *best))
      seen.best_start = static_cast<int>(k);
  }
  if (seen.best_start < 0) {  // nothing evaluated: report the first start that ran
    for (std::size_t k = 0; k < records.size() && seen.best_start < 0; ++k)
      if (records[k].ran) seen.best_start = static_cast<int>(k);
  }
  return seen;
}

/// The status and message of a run whose best point was evaluated.
void SetVerdict(Summary& s, const Options& options, const Point& best, const std::vector<StartRecord>& records,
                const StartsSeen& seen) {
  if (StopRequested()) {
    s.status = Status::kInterrupted;
    s.message = fmt::format("stop requested after {} evaluations; best {} point so far returned",
                            s.evaluations, s.feasible ? "feasible" : "infeasible");
  } else if (!s.feasible) {
    s.status = Status::kInfeasible;
    s.message = fmt::format(
        "no evaluated point satisfied every constraint (tolerance {:g}); the best infeasible point "
        "violates '{}' by {:.6g} (total violation {:.6g})",
        options.constraint_tolerance, s.worst_constraint_name, -best.worst_constraint, best.violation);
  } else if (seen.any_max_time) {
    s.status = Status::kMaxTime;
    s.message = fmt::format("wall-time budget of {:g} s used up ({} of {} starts run); best feasible point returned",
                            options.max_time_s, s.starts_completed, options.starts);
  } else {
    s.status = seen.best_start >= 0 ? records[static_cast<std::size_t>(seen.best_start)].outcome.status : Status::kFailed;
    if (s.status == Status::kInfeasible) s.status = Status::kFailed;  // the back-end said so, yet the point is feasible
    s.message = s.status == Status::kConverged        ? "converged at a feasible point"
                : s.status == Status::kMaxEvaluations ? "evaluation budget used up; best feasible point returned"
                : s.status == Status::kMaxTime        ? "wall-time budget used up; best feasible point returned"
                                                      : "the back-end failed; best feasible point seen returned";
  }
}

}  // namespace

Summary Solve(const Options& options, const Problem& problem) {
  const auto t0 = std::chrono::steady_clock::now();
  Summary s;
  auto finish = [&]() -> Summary& {
    s.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return s;
  };
  std::string error;
  if (!options.IsValid(&error)) {
    s.status = Status::kInvalidOptions;
    s.message = error;
    return finish();
  }
  const std::vector<Variable> vars = problem.Variables();
  s.variables = vars;
  for (const auto& v : vars) s.variable_names.push_back(v.name);
  s.constraint_names = problem.ConstraintNames();
  if (!ValidateProblem(vars, &error)) {
    s.status = Status::kFailed;
    s.message = error;
    return finish();
  }
  const bool nlopt = options.backend == Backend::kNlopt;
  s.backend = nlopt ? NloptBackendName(options, !s.constraint_names.empty()) : IpoptBackendName(options);

  const int threads = options.threads == 0 ? ThreadPool::HardwareThreads() : options.threads;
  ThreadPool pool(threads - 1);  // the calling thread takes part too
  Evaluator ev(problem, options, &pool);
  const std::vector<StartRecord> records = RunStarts(ev, options, StartPoints(vars, options.starts, options.seed), nlopt, threads);

  // The best point over every evaluation, and the start that found it.
  s.history = ev.history();
  s.evaluations = ev.evaluations();
  const PointPtr best = ev.best();
  const StartsSeen seen = ReviewStarts(records, best);
  s.starts_completed = seen.completed;
  const std::string start_note =
      options.starts > 1 && seen.best_start >= 0
          ? fmt::format(" (start {} of {} found the best point)", seen.best_start + 1, options.starts)
          : std::string();
  const std::string backend_message =
      seen.best_start >= 0 ? records[static_cast<std::size_t>(seen.best_start)].outcome.message : std::string();

  if (!best || !best->ok) {
    s.x.clear();
    for (const auto& v : vars) s.x.push_back(v.initial);
    s.objective = NAN;
    s.feasible = false;
    s.status = StopRequested() ? Status::kInterrupted : Status::kFailed;
    s.message = best ? fmt::format("no point could be evaluated ({} tried; the last said: {}); "
                                   "the initial point is returned",
                                   s.evaluations, best->evaluation.message)
                     : "no point was evaluated; the initial point is returned";
    if (!backend_message.empty()) s.message += "; " + backend_message;
    ev.PrintProgress("done");
    return finish();
  }
  s.x = best->x;
  s.objective = best->evaluation.objective;
  s.constraints = best->evaluation.constraints;
  s.feasible = best->feasible;
  if (best->worst_index >= 0) s.worst_constraint_name = s.constraint_names[static_cast<std::size_t>(best->worst_index)];
  SetVerdict(s, options, *best, records, seen);
  if (!backend_message.empty()) s.message += "; " + backend_message;
  s.message += start_note;
  ev.PrintProgress("done");
  return finish();
}

}  // namespace stepsynth::optimize
