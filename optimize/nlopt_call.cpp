#include "optimize/nlopt_call.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <new>
#include <stdexcept>

#include "optimize/finite_difference.hpp"

namespace stepsynth::optimize {
namespace {

/// The callbacks' view of one NLopt run.
struct RunData {
  Evaluator* evaluator = nullptr;
  StartContext* ctx = nullptr;
  nlopt::opt* opt = nullptr;
  const NloptCall* call = nullptr;
  double largest = -std::numeric_limits<double>::infinity();  ///< largest value handed to NLopt this run
  std::string error;  ///< an exception caught in a callback

  double Value(const Point& p) {
    double v = p.evaluation.objective;
    if (call->penalty) {
      const double w = evaluator->options().penalty;
      for (double g : p.evaluation.constraints) v += w * std::pow(std::max(0.0, -g), 2);
    }
    largest = std::max(largest, v);
    return v;
  }
  /// A failed evaluation is a very bad point: worse than anything seen (or
  /// the call's fixed value).
  double FailedValue() const {
    if (call->failed_value) return *call->failed_value;
    const double w = evaluator->options().penalty;
    return std::isfinite(largest) ? largest + w * (1.0 + std::abs(largest)) : w;
  }
  void Stop() { opt->force_stop(); }
};

double Objective(unsigned n, const double* u, double* grad, void* data) {
  auto& d = *static_cast<RunData*>(data);
  try {
    if (grad) {
      Derivatives der = FiniteDifferences(*d.evaluator, *d.ctx, u, [&d](const Point& p) { return d.Value(p); });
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
      Derivatives der = FiniteDifferences(*d.evaluator, *d.ctx, u, [&d](const Point& q) { return d.Value(q); });
      for (std::size_t k = 0; k < der.jac.size(); ++k) grad[k] = -der.jac[k];
      if (d.ctx->stop == StopReason::kNone) p = der.center;
    } else {
      p = d.evaluator->Evaluate(d.evaluator->ToSi(u), *d.ctx);  // a cache hit after the objective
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

/// Everything but the optimize() call; throws what NLopt throws.
void Configure(nlopt::opt& opt, Evaluator& ev, const StartContext& ctx, const NloptCall& call, RunData& data) {
  const auto n = static_cast<unsigned>(ev.n());
  const auto m = static_cast<unsigned>(ev.m());
  const std::vector<double> lo = ev.ScaledLower(), hi = ev.ScaledUpper();
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  if (call.initial_step_share > 0.0) {
    std::vector<double> step(n);
    for (unsigned j = 0; j < n; ++j) step[j] = call.initial_step_share * (hi[j] - lo[j]);
    opt.set_initial_step(step);
  }
  opt.set_min_objective(Objective, &data);
  if (m > 0 && !call.penalty)
    opt.add_inequality_mconstraint(Constraints, &data, std::vector<double>(m, ev.options().constraint_tolerance));
  // All of NLopt's stopping criteria are off by default.
  opt.set_maxeval(std::max(1, ctx.limit - ctx.used));
  opt.set_maxtime(std::max(1e-3, ev.RemainingSeconds()));
  opt.set_xtol_rel(call.xtol_rel);
  opt.set_ftol_rel(call.ftol_rel);
  if (!call.local_algorithm.empty()) {
    nlopt::opt local(Algorithm(call.local_algorithm), n);
    local.set_xtol_rel(call.xtol_rel);
    local.set_ftol_rel(call.ftol_rel);
    opt.set_local_optimizer(local);
  }
}

}  // namespace

NloptCallResult RunNlopt(Evaluator& ev, StartContext& ctx, const NloptCall& call, const std::vector<double>& x0) {
  NloptCallResult out;
  RunData data;
  try {
    nlopt::opt opt(Algorithm(call.algorithm), static_cast<unsigned>(ev.n()));
    data.evaluator = &ev;
    data.ctx = &ctx;
    data.opt = &opt;
    data.call = &call;
    Configure(opt, ev, ctx, call, data);
    std::vector<double> u = ev.ToScaled(ev.Clamp(x0));
    double f = 0.0;
    try {
      out.code = opt.optimize(u, f);
    } catch (const nlopt::roundoff_limited&) {
      out.code = nlopt::ROUNDOFF_LIMITED;
    } catch (const nlopt::forced_stop&) {
      out.code = nlopt::FORCED_STOP;
    }
  } catch (const std::invalid_argument& e) {
    out.code = nlopt::INVALID_ARGS;
    out.setup_error = e.what();
  } catch (const std::bad_alloc&) {
    out.code = nlopt::OUT_OF_MEMORY;
  } catch (const std::exception& e) {
    out.code = nlopt::FAILURE;
    out.setup_error = e.what();
  }
  out.callback_error = data.error;
  return out;
}

const char* NloptResultName(int code) {
  // Outside NLopt's codes the value is no nlopt_result at all: converting it
  // would be undefined behaviour (clang's UBSan checks enum loads).
  if (code < NLOPT_FORCED_STOP || code > NLOPT_MAXTIME_REACHED) return "unknown result";
  const char* name = nlopt_result_to_string(static_cast<nlopt_result>(code));
  return name ? name : "unknown result";
}

}  // namespace stepsynth::optimize
