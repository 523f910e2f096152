// NLopt 2.7.1 adapter. In its C++ API optimize() throws for every negative
// result (roundoff_limited and forced_stop included); our callbacks catch
// everything themselves and stop NLopt with force_stop().
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <new>
#include <stdexcept>

#include <fmt/format.h>
#include <nlopt.hpp>

#include "optimize/backend.hpp"
#include "optimize/finite_difference.hpp"

namespace stepsynth::optimize {
namespace {

constexpr const char* kGlobal[] = {"GN_ISRES", "GN_CRS2_LM", "GN_DIRECT_L", "G_MLSL_LDS"};
constexpr const char* kLocal[] = {"LN_COBYLA", "LN_BOBYQA", "LD_SLSQP"};

bool Contains(const auto& list, const std::string& name) {
  return std::find(std::begin(list), std::end(list), name) != std::end(list);
}

/// The callbacks' view of one NLopt run.
struct RunData {
  Evaluator* evaluator = nullptr;
  StartContext* ctx = nullptr;
  nlopt::opt* opt = nullptr;
  bool penalty = false;    ///< objective + penalty * sum max(0, -g_i)^2
  double largest = -std::numeric_limits<double>::infinity();  ///< largest value handed to NLopt this run
  std::string error;       ///< an exception caught in a callback

  double Value(const Point& p) {
    double v = p.evaluation.objective;
    if (penalty) {
      const double w = evaluator->options().penalty;
      for (double g : p.evaluation.constraints) v += w * std::pow(std::max(0.0, -g), 2);
    }
    largest = std::max(largest, v);
    return v;
  }
  /// A failed evaluation is a very bad point: worse than anything seen.
  double FailedValue() const {
    const double w = evaluator->options().penalty;
    return std::isfinite(largest) ? largest + w * (1.0 + std::abs(largest)) : w;
  }
  void Stop() { opt->force_stop(); }
};

double Objective(unsigned n, const double* u, double* grad, void* data) {
  auto& d = *static_cast<RunData*>(data);
  try {
    if (grad) {
      Derivatives der = FiniteDifferences(*d.evaluator, *d.ctx, u,
                                          [&d](const Point& p) { return d.Value(p); });
      std::copy(der.grad.begin(), der.grad.end(), grad);
      if (d.ctx->stop != StopReason::kNone || !der.center) {
        d.Stop();
        return HUGE_VAL;
      }
      return der.center->ok ? d.Value(*der.center) : d.FailedValue();
    }
    PointPtr p = d.evaluator->Evaluate(d.evaluator->ToSi(u), *d.ctx);
    if (!p) {
      d.Stop();
      return HUGE_VAL;
    }
    return p->ok ? d.Value(*p) : d.FailedValue();
  } catch (const std::exception& e) {
    d.error = e.what();
  } catch (...) {
    d.error = "unknown exception in the objective callback";
  }
  if (grad) std::fill(grad, grad + n, 0.0);
  d.Stop();
  return HUGE_VAL;
}

/// NLopt's convention is fc(u) <= 0; ours g(x) >= 0, so fc = -g.
void Constraints(unsigned m, double* result, unsigned n, const double* u, double* grad, void* data) {
  auto& d = *static_cast<RunData*>(data);
  try {
    PointPtr p;
    if (grad) {
      Derivatives der = FiniteDifferences(*d.evaluator, *d.ctx, u,
                                          [&d](const Point& q) { return d.Value(q); });
      for (std::size_t k = 0; k < der.jac.size(); ++k) grad[k] = -der.jac[k];
      if (d.ctx->stop != StopReason::kNone) p = nullptr;
      else p = der.center;
    } else {
      p = d.evaluator->Evaluate(d.evaluator->ToSi(u), *d.ctx);
    }
    if (!p) {
      std::fill(result, result + m, HUGE_VAL);
      d.Stop();
      return;
    }
    for (unsigned i = 0; i < m; ++i) result[i] = p->ok ? -p->evaluation.constraints[i] : 1.0;
    return;
  } catch (const std::exception& e) {
    d.error = e.what();
  } catch (...) {
    d.error = "unknown exception in the constraint callback";
  }
  std::fill(result, result + m, HUGE_VAL);
  if (grad) std::fill(grad, grad + static_cast<std::size_t>(m) * n, 0.0);
  d.Stop();
}

nlopt::algorithm Algorithm(const std::string& name) {
  const int a = nlopt_algorithm_from_string(name.c_str());
  if (a < 0) throw std::invalid_argument("unknown NLopt algorithm " + name);
  return static_cast<nlopt::algorithm>(a);
}

struct PhaseOutcome {
  Status status = Status::kFailed;
  std::string message;
};

/// One NLopt optimisation from x0 (SI) within ctx's current limit.
PhaseOutcome RunPhase(Evaluator& ev, StartContext& ctx, const std::string& name,
                      const std::vector<double>& x0) {
  const Options& o = ev.options();
  const auto n = static_cast<unsigned>(ev.n());
  const auto m = static_cast<unsigned>(ev.m());
  PhaseOutcome out;
  nlopt::result code = nlopt::FAILURE;
  std::string what;
  RunData data;
  try {
    nlopt::opt opt(Algorithm(name), n);
    data.evaluator = &ev;
    data.ctx = &ctx;
    data.opt = &opt;
    data.penalty = m > 0 && !NloptHandlesConstraints(name);
    opt.set_lower_bounds(ev.ScaledLower());
    opt.set_upper_bounds(ev.ScaledUpper());
    opt.set_min_objective(Objective, &data);
    if (m > 0 && !data.penalty)
      opt.add_inequality_mconstraint(Constraints, &data, std::vector<double>(m, o.constraint_tolerance));
    // All of NLopt's stopping criteria are off by default.
    opt.set_maxeval(std::max(1, ctx.limit - ctx.used));
    opt.set_maxtime(std::max(1e-3, ev.RemainingSeconds()));
    opt.set_xtol_rel(o.xtol_rel);
    opt.set_ftol_rel(o.ftol_rel);
    if (name == "G_MLSL_LDS") {
      nlopt::opt local(Algorithm(o.local_algorithm), n);
      local.set_xtol_rel(o.xtol_rel);
      local.set_ftol_rel(o.ftol_rel);
      opt.set_local_optimizer(local);
    }
    std::vector<double> u = ev.ToScaled(ev.Clamp(x0));
    double f = 0.0;
    try {
      code = opt.optimize(u, f);
    } catch (const nlopt::roundoff_limited&) {
      code = nlopt::ROUNDOFF_LIMITED;
    } catch (const nlopt::forced_stop&) {
      code = nlopt::FORCED_STOP;
    }
  } catch (const std::invalid_argument& e) {
    code = nlopt::INVALID_ARGS;
    what = e.what();
  } catch (const std::bad_alloc&) {
    code = nlopt::OUT_OF_MEMORY;
  } catch (const std::exception& e) {
    code = nlopt::FAILURE;
    what = e.what();
  }
  const char* code_name = nlopt_result_to_string(static_cast<nlopt_result>(code));
  out.message = fmt::format("{}: {}", name, code_name ? code_name : "unknown result");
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
      if (!data.error.empty()) {
        out.status = Status::kFailed;
        out.message += " after an exception in a callback: " + data.error;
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
