// NLopt 2.7.1 adapter: one start (a global phase, optionally a local polish),
// each phase one RunNlopt call (optimize/nlopt_call.hpp), its result code
// mapped to a solver-neutral Status.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <nlopt.hpp>

#include "optimize/backend.hpp"
#include "optimize/nlopt_call.hpp"

namespace stepsynth::optimize {
namespace {

constexpr const char* kGlobal[] = {"GN_ISRES", "GN_CRS2_LM", "GN_DIRECT_L", "G_MLSL_LDS"};
constexpr const char* kLocal[] = {"LN_COBYLA", "LN_BOBYQA", "LD_SLSQP"};

bool Contains(const auto& list, const std::string& name) {
  return std::find(std::begin(list), std::end(list), name) != std::end(list);
}

struct PhaseOutcome {
  Status status = Status::kFailed;
  std::string message;
};

/// One NLopt optimisation from x0 (SI) within ctx's current limit.
PhaseOutcome RunPhase(Evaluator& ev, StartContext& ctx, const std::string& name,
                      const std::vector<double>& x0) {
  const Options& o = ev.options();
  PhaseOutcome out;
  NloptCall call;
  call.algorithm = name;
  call.penalty = ev.m() > 0 && !NloptHandlesConstraints(name);
  call.xtol_rel = o.xtol_rel;
  call.ftol_rel = o.ftol_rel;
  if (name == "G_MLSL_LDS") call.local_algorithm = o.local_algorithm;
  const NloptCallResult run = RunNlopt(ev, ctx, call, x0);
  const nlopt::result code = run.code;
  const std::string& what = run.setup_error;
  out.message = fmt::format("{}: {}", name, NloptResultName(code));
  switch (code) {
    case nlopt::SUCCESS:
    case nlopt::STOPVAL_REACHED:
    case nlopt::FTOL_REACHED:
    case nlopt::XTOL_REACHED:
      out.status = Status::kConverged;
      break;
    case nlopt::ROUNDOFF_LIMITED:
      out.status = Status::kConverged;
      out.message += " (no further progress possible in floating point; taken as converged)";
      break;
    case nlopt::MAXEVAL_REACHED:
      out.status = Status::kMaxEvaluations;
      break;
    case nlopt::MAXTIME_REACHED:
      out.status = Status::kMaxTime;
      break;
    case nlopt::FORCED_STOP:
      if (!run.callback_error.empty()) {
        out.status = Status::kFailed;
        out.message += " after an exception in a callback: " + run.callback_error;
      } else if (ctx.stop != StopReason::kNone) {
        out.status = ToStatus(ctx.stop);
        out.message += ctx.stop == StopReason::kInterrupted ? " (stop requested)"
                       : ctx.stop == StopReason::kMaxTime   ? " (wall-time budget used up)"
                                                            : " (evaluation budget used up)";
      } else {
        out.status = Status::kFailed;
      }
      break;
    default:
      out.status = Status::kFailed;
      if (!what.empty()) out.message += " (" + what + ")";
      break;
  }
  return out;
}

}  // namespace

bool IsNloptGlobalAlgorithm(const std::string& name) { return Contains(kGlobal, name); }
bool IsNloptLocalAlgorithm(const std::string& name) { return Contains(kLocal, name); }
bool NloptHandlesConstraints(const std::string& name) {
  return name == "GN_ISRES" || name == "LN_COBYLA" || name == "LD_SLSQP";
}

std::string NloptBackendName(const Options& o, bool has_constraints) {
  int major = 0, minor = 0, bugfix = 0;
  nlopt_version(&major, &minor, &bugfix);
  const bool global = IsNloptGlobalAlgorithm(o.algorithm);
  std::string s = fmt::format("nlopt {}.{}.{} {}", major, minor, bugfix, o.algorithm);
  if (o.algorithm == "G_MLSL_LDS") s += fmt::format(" (local {})", o.local_algorithm);
  auto how = [&](const std::string& name) {
    if (!has_constraints) return std::string();
    return NloptHandlesConstraints(name) && name != "G_MLSL_LDS"
               ? std::string(" [native constraints]")
               : fmt::format(" [constraints as penalty {:g} * sum max(0,-g)^2]", o.penalty);
  };
  s += how(o.algorithm);
  if (global && o.polish) s += fmt::format(" + {} polish{}", o.local_algorithm, how(o.local_algorithm));
  if (o.algorithm == "LD_SLSQP" || (global && o.polish && o.local_algorithm == "LD_SLSQP") ||
      (o.algorithm == "G_MLSL_LDS" && o.local_algorithm == "LD_SLSQP"))
    s += fmt::format(" ({} finite differences, step {:g} * scale)",
                     o.fd_central ? "central" : "forward", o.fd_relative_step);
  return s;
}

StartOutcome RunNloptStart(Evaluator& ev, StartContext& ctx, const std::vector<double>& x0,
                           unsigned seed) {
  const Options& o = ev.options();
  nlopt::srand(seed);  // thread-local in this build: one seed per start thread
  const bool global = IsNloptGlobalAlgorithm(o.algorithm);
  const bool polish = global && o.polish;
  ctx.limit = polish ? std::max(1, static_cast<int>(std::ceil(o.global_fraction * o.max_evaluations)))
                     : o.max_evaluations;
  ctx.stop = StopReason::kNone;
  PhaseOutcome first = RunPhase(ev, ctx, o.algorithm, x0);
  StartOutcome out{first.status, first.message};
  if (!polish) return out;
  // The global phase's own budget running out is expected; anything else
  // that stopped it (interrupt, wall time, failure) also skips the polish.
  const bool budget_only = first.status == Status::kMaxEvaluations || first.status == Status::kConverged;
  if (!budget_only) return out;
  ctx.limit = o.max_evaluations;
  ctx.stop = StopReason::kNone;
  if (ev.CheckStop(ctx) != StopReason::kNone) {
    out.message += "; no budget left for the polish";
    return out;
  }
  const std::vector<double> from = ctx.best && ctx.best->ok ? ctx.best->x : x0;
  PhaseOutcome second = RunPhase(ev, ctx, o.local_algorithm, from);
  out.status = second.status;
  out.message += "; polish " + second.message;
  return out;
}

}  // namespace stepsynth::optimize
