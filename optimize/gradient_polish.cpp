#include "optimize/gradient_polish.hpp"

#include <algorithm>
#include <cmath>
#include <exception>

#include <fmt/format.h>
#include <nlopt.hpp>

#include "optimize/ipopt_subsolve.hpp"
#include "optimize/nlopt_call.hpp"
#include "optimize/polish_trials.hpp"

namespace stepsynth::optimize {

bool GradientPolishOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (algorithm != "LD_SLSQP" && algorithm != "LD_MMA" && algorithm != "ipopt")
    return fail(fmt::format("gradient polish algorithm \"{}\": must be \"LD_SLSQP\", \"LD_MMA\" or \"ipopt\"", algorithm));
  if (!(initial_region > 0.0 && initial_region <= 1.0)) return fail("gradient polish initial_region: must be in (0, 1]");
  if (!(shrink > 0.0 && shrink < 1.0)) return fail("gradient polish shrink: must be in (0, 1)");
  if (!(grow >= 1.0)) return fail("gradient polish grow: must be >= 1");
  if (!(min_region > 0.0 && min_region < initial_region)) return fail("gradient polish min_region: must be in (0, initial_region)");
  if (max_subproblems < 1) return fail("gradient polish max_subproblems: must be >= 1");
  if (!(ipopt_tol > 0.0)) return fail("gradient polish ipopt_tol: must be > 0");
  if (ipopt_max_iterations < 1) return fail("gradient polish ipopt_max_iterations: must be >= 1");
  return true;
}

namespace {

/// NLopt's callbacks' data: the record and the run to stop.
struct NloptSubSolve {
  PolishTrials* trials = nullptr;
  nlopt::opt* opt = nullptr;

  /// The accepted trial at u, or null (then NLopt is stopped).
  const AcceptedTrial* At(const double* u) {
    const AcceptedTrial* a = nullptr;
    try {
      a = trials->At(u);
    } catch (const std::exception& e) {
      trials->Fail(std::string("callback: ") + e.what());
    }
    if (!a || trials->stop() != TrialStop::kNone) opt->force_stop();
    return a;
  }
};

double Objective(unsigned n, const double* u, double* grad, void* data) {
  auto* s = static_cast<NloptSubSolve*>(data);
  const AcceptedTrial* a = s->At(u);
  if (!a) {
    if (grad) std::fill(grad, grad + n, 0.0);
    return HUGE_VAL;
  }
  if (grad)
    for (unsigned j = 0; j < n; ++j) grad[j] = a->gradients.objective[j] * s->trials->scales()[j];
  return a->point->evaluation.objective;
}

/// NLopt's constraints are c(u) <= 0: c_i = -g_i.
void Constraints(unsigned m, double* result, unsigned n, const double* u, double* grad, void* data) {
  auto* s = static_cast<NloptSubSolve*>(data);
  const AcceptedTrial* a = s->At(u);
  for (unsigned i = 0; i < m; ++i) {
    result[i] = a ? -a->point->evaluation.constraints[i] : 1.0;
    if (grad)
      for (unsigned j = 0; j < n; ++j)
        grad[i * n + j] = a && a->gradients.known[i] ? -a->gradients.constraints[i][j] * s->trials->scales()[j] : 0.0;
  }
}

/// One NLopt sub-solve (LD_SLSQP or LD_MMA) in [lo, hi] from u0.
SubSolveEnd RunNloptSubSolve(PolishTrials& trials, const Evaluator& ev, const StartContext& ctx,
                             const GradientPolishOptions& o, const std::vector<double>& lo,
                             const std::vector<double>& hi, std::vector<double> u0) {
  const int m = ev.m();
  nlopt::opt opt(o.algorithm == "LD_MMA" ? nlopt::LD_MMA : nlopt::LD_SLSQP, static_cast<unsigned>(ev.n()));
  NloptSubSolve s{&trials, &opt};
  nlopt::result code = nlopt::FAILURE;
  try {
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_min_objective(Objective, &s);
    if (m > 0) opt.add_inequality_mconstraint(Constraints, &s, std::vector<double>(static_cast<std::size_t>(m), 1e-9));
    opt.set_xtol_rel(o.xtol_rel);
    opt.set_ftol_rel(o.ftol_rel);
    opt.set_maxeval(std::max(1, ctx.limit - ctx.used));
    opt.set_maxtime(std::max(1e-3, ev.RemainingSeconds()));
    double f = 0.0;
    code = opt.optimize(u0, f);
  } catch (const nlopt::forced_stop&) {
    code = nlopt::FORCED_STOP;
  } catch (const nlopt::roundoff_limited&) {
    code = nlopt::ROUNDOFF_LIMITED;
  } catch (const std::exception& e) {
    code = nlopt::FAILURE;
    trials.Fail(e.what());
  }
  return SubSolveEnd{NloptResultName(code), code < 0};
}

KktInput KktInputOf(const Evaluator& ev, const AcceptedTrial& a) {
  KktInput k;
  k.variables = ev.variables();
  k.x = a.point->x;
  k.objective_gradient = a.gradients.objective;
  k.constraint_names = ev.constraint_names();
  k.constraints = a.point->evaluation.constraints;
  k.constraint_gradients = a.gradients.constraints;
  k.gradient_known = a.gradients.known;
  return k;
}

}  // namespace

GradientPolishOutcome GradientPolish(Evaluator& ev, StartContext& ctx, const std::vector<double>& x0,
                                     const GradientOracle& oracle, const GradientPolishOptions& o) {
  GradientPolishOutcome out;
  const PointPtr before = ctx.best;
  std::string error;
  if (!o.IsValid(&error)) {
    out.message = error;
    return out;
  }
  const PointPtr p0 = ev.Evaluate(ev.Clamp(x0), ctx);
  if (!p0 || !p0->ok) {
    out.message = p0 ? "the start did not evaluate: " + p0->evaluation.message : "no budget for the start";
    return out;
  }
  PointGradients g0;
  try {
    g0 = oracle(p0->x, *p0);
  } catch (const std::exception& e) {
    g0.ok = false;
    g0.why = e.what();
  }
  ++out.gradient_evaluations;
  if (!g0.ok) {
    out.message = "no gradients at the start: " + g0.why;
    return out;
  }
  out.proceeded = true;
  const std::string sequence = g0.sequence;
  AcceptedTrial best{p0, g0};
  const int n = ev.n();
  const std::vector<double> lower = ev.ScaledLower(), upper = ev.ScaledUpper();
  const bool ipopt = o.algorithm == "ipopt";
  double region = o.initial_region;
  std::string last_code = "none", first_rejection;
  bool converged = false;
  for (int k = 0; k < o.max_subproblems && region >= o.min_region; ++k) {
    if (ev.CheckStop(ctx) != StopReason::kNone) break;
    // NLopt's SLSQP and MMA cannot be told a point is refused: a rejected
    // trial stops them. Ipopt's line search could back off from it instead
    // (ipopt_backtracks), which measured worse (gradient_polish.hpp): by
    // default it stops Ipopt too.
    PolishTrials trials(ev, ctx, oracle, sequence, best, !ipopt || !o.ipopt_backtracks);
    const std::vector<double> ub = ev.ToScaled(best.point->x);
    std::vector<double> lo(static_cast<std::size_t>(n)), hi(static_cast<std::size_t>(n));
    for (int j = 0; j < n; ++j) {
      const double r = region * (upper[j] - lower[j]);
      lo[j] = std::max(lower[j], ub[j] - r);
      hi[j] = std::min(upper[j], ub[j] + r);
    }
    const SubSolveEnd end = ipopt ? RunIpoptSubSolve(trials, lo, hi, ub, {o.ipopt_tol, o.ipopt_max_iterations})
                                  : RunNloptSubSolve(trials, ev, ctx, o, lo, hi, ub);
    ++out.subproblems;
    out.gradient_evaluations += trials.gradient_evaluations();
    out.rejected += trials.rejected();
    if (first_rejection.empty()) first_rejection = trials.first_rejection();
    last_code = end.code;
    const bool improved = trials.best() && Better(*trials.best()->point, *best.point);
    if (improved) best = *trials.best();
    if (trials.stop() == TrialStop::kBudget) break;
    if (trials.stop() != TrialStop::kNone || end.failed) {
      // A rejected trial: the sequence holds nearer the best point only. The
      // solver failed (e.g. SLSQP's "more than 3 times" line searches, Ipopt's
      // restoration after refused trials): a smaller region once more.
      region *= o.shrink;
      continue;
    }
    // Converged within the region: done unless the answer sits on the region's
    // edge (not a bound of the box), where a larger region may go further.
    const std::vector<double> ux = ev.ToScaled(best.point->x);
    bool on_edge = false;
    for (int j = 0; j < n; ++j) {
      const double tol = 1e-6 * (upper[j] - lower[j]);
      on_edge = on_edge || (lo[j] > lower[j] && ux[j] - lo[j] <= tol) || (hi[j] < upper[j] && hi[j] - ux[j] <= tol);
    }
    if (on_edge && improved) {
      region = std::min(1.0, region * o.grow);
      continue;
    }
    converged = true;
    break;
  }
  out.best = best.point;
  out.kkt = CheckKkt(KktInputOf(ev, best), o.kkt);
  out.solver_status = last_code;
  out.message = fmt::format("{} on exact gradients: {} ({} sub-solve(s), last {}; {} gradient run(s); {} trial(s) rejected{}); {}",
                            o.algorithm, converged ? "converged" : region < o.min_region ? "trust region collapsed" : "stopped",
                            out.subproblems, last_code, out.gradient_evaluations, out.rejected,
                            first_rejection.empty() ? "" : ", first: " + first_rejection, out.kkt->Verdict());
  ctx.best = best.point;
  if (before && Better(*before, *ctx.best)) ctx.best = before;
  return out;
}

}  // namespace stepsynth::optimize
