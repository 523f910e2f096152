#include "optimize/local_polish.hpp"

#include <algorithm>
#include <cmath>
#include <exception>

#include <fmt/format.h>
#include <nlopt.hpp>

namespace stepsynth::optimize {
namespace {

struct PolishData {
  Evaluator* ev = nullptr;
  StartContext* ctx = nullptr;
  nlopt::opt* opt = nullptr;
  bool penalty = false;
  std::string error;

  PointPtr At(const double* u) {
    PointPtr p = ev->Evaluate(ev->ToSi(u), *ctx);
    if (!p) opt->force_stop();
    return p;
  }
};

/// Objective in the scaled variables; a failed simulation is a large value.
double Objective(unsigned, const double* u, double*, void* data) {
  auto& d = *static_cast<PolishData*>(data);
  try {
    const PointPtr p = d.At(u);
    if (!p) return HUGE_VAL;
    if (!p->ok) return 1e30;
    double v = p->evaluation.objective;
    if (d.penalty)
      for (double g : p->evaluation.constraints) v += d.ev->options().penalty * std::pow(std::max(0.0, -g), 2);
    return v;
  } catch (const std::exception& e) {
    d.error = e.what();
  }
  d.opt->force_stop();
  return HUGE_VAL;
}

/// NLopt wants fc(u) <= 0; ours g >= 0.
void Constraints(unsigned m, double* result, unsigned, const double* u, double*, void* data) {
  auto& d = *static_cast<PolishData*>(data);
  try {
    const PointPtr p = d.At(u);  // a cache hit: the objective asked for the same u
    for (unsigned i = 0; i < m; ++i) result[i] = p && p->ok ? -p->evaluation.constraints[i] : 1.0;
    return;
  } catch (const std::exception& e) {
    d.error = e.what();
  }
  std::fill(result, result + m, HUGE_VAL);
  d.opt->force_stop();
}

}  // namespace

PolishOutcome Polish(Evaluator& ev, StartContext& ctx, const std::vector<double>& x0, const PolishOptions& o) {
  PolishOutcome out;
  const StartContext before = ctx;
  ctx.best = nullptr;
  const auto n = static_cast<unsigned>(ev.n()), m = static_cast<unsigned>(ev.m());
  nlopt::result code = nlopt::FAILURE;
  try {
    nlopt::opt opt(o.algorithm == "LN_BOBYQA" ? nlopt::LN_BOBYQA : nlopt::LN_COBYLA, n);
    PolishData data{&ev, &ctx, &opt, m > 0 && o.algorithm == "LN_BOBYQA", {}};
    const std::vector<double> lo = ev.ScaledLower(), hi = ev.ScaledUpper();
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    std::vector<double> step(n);
    for (unsigned j = 0; j < n; ++j) step[j] = o.initial_step * (hi[j] - lo[j]);
    opt.set_initial_step(step);
    opt.set_min_objective(Objective, &data);
    if (m > 0 && !data.penalty)
      opt.add_inequality_mconstraint(Constraints, &data, std::vector<double>(m, ev.options().constraint_tolerance));
    opt.set_maxeval(std::max(1, ctx.limit - ctx.used));
    opt.set_maxtime(std::max(1e-3, ev.RemainingSeconds()));
    opt.set_xtol_rel(o.xtol_rel);
    std::vector<double> u = ev.ToScaled(ev.Clamp(x0));
    double f = 0.0;
    try {
      code = opt.optimize(u, f);
    } catch (const nlopt::roundoff_limited&) {
      code = nlopt::ROUNDOFF_LIMITED;
    } catch (const nlopt::forced_stop&) {
      code = nlopt::FORCED_STOP;
    }
    if (!data.error.empty()) out.message = " (" + data.error + ")";
  } catch (const std::exception& e) {
    out.message = fmt::format(" ({})", e.what());
  }
  const char* name = nlopt_result_to_string(static_cast<nlopt_result>(code));
  out.message = fmt::format("{}: {}{}", o.algorithm, name ? name : "?", out.message);
  out.best = ctx.best;
  if (before.best && (!ctx.best || Better(*before.best, *ctx.best))) ctx.best = before.best;
  return out;
}

}  // namespace stepsynth::optimize
