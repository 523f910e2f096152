#include "optimize/gradient_polish.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <map>

#include <fmt/format.h>
#include <nlopt.hpp>

#include "optimize/nlopt_call.hpp"

namespace stepsynth::optimize {

bool GradientPolishOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (algorithm != "LD_SLSQP" && algorithm != "LD_MMA")
    return fail(fmt::format("gradient polish algorithm \"{}\": must be \"LD_SLSQP\" or \"LD_MMA\"", algorithm));
  if (!(initial_region > 0.0 && initial_region <= 1.0)) return fail("gradient polish initial_region: must be in (0, 1]");
  if (!(shrink > 0.0 && shrink < 1.0)) return fail("gradient polish shrink: must be in (0, 1)");
  if (!(grow >= 1.0)) return fail("gradient polish grow: must be >= 1");
  if (!(min_region > 0.0 && min_region < initial_region)) return fail("gradient polish min_region: must be in (0, initial_region)");
  if (max_subproblems < 1) return fail("gradient polish max_subproblems: must be >= 1");
  return true;
}

namespace {

/// An accepted point: the evaluator's point and its gradients.
struct Accepted {
  PointPtr point;
  PointGradients gradients;
};

/// One sub-solve's state, shared by NLopt's callbacks.
struct SubSolve {
  Evaluator* ev = nullptr;
  StartContext* ctx = nullptr;
  const GradientOracle* oracle = nullptr;
  const std::string* sequence = nullptr;
  nlopt::opt* opt = nullptr;
  std::vector<double> scales;
  std::map<std::vector<double>, std::optional<Accepted>> seen;  ///< x (SI) -> accepted, or rejected (nullopt)
  std::optional<Accepted> best;  ///< best accepted by merit
  int gradient_evaluations = 0, rejected = 0;
  std::string stop_reason;       ///< why a callback stopped NLopt ("" none)
  std::string first_rejection;

  /// The accepted point at u (scaled), or null: rejected or refused (then NLopt is stopped).
  const Accepted* At(const double* u) {
    const std::vector<double> x = ev->ToSi(u);
    auto it = seen.find(x);
    if (it == seen.end()) {
      const PointPtr p = ev->Evaluate(x, *ctx);
      if (!p) {
        stop_reason = "budget";
        opt->force_stop();
        return nullptr;
      }
      std::optional<Accepted> a;
      if (!p->ok) {
        Reject(fmt::format("the trial did not evaluate ({})", p->evaluation.message));
      } else {
        PointGradients g = (*oracle)(x, *p);
        ++gradient_evaluations;
        if (g.sequence != *sequence) {
          Reject("a trial left the start's event sequence");
        } else if (!g.ok) {
          Reject("no gradients at a trial: " + g.why);
        } else {
          a = Accepted{p, std::move(g)};
          if (!best || Better(*p, *best->point)) best = a;
        }
      }
      it = seen.emplace(x, std::move(a)).first;
    }
    if (!it->second) {
      opt->force_stop();
      return nullptr;
    }
    return &*it->second;
  }

  void Reject(const std::string& why) {
    ++rejected;
    if (first_rejection.empty()) first_rejection = why;
    stop_reason = "rejected";
  }
};

double Objective(unsigned n, const double* u, double* grad, void* data) {
  auto* s = static_cast<SubSolve*>(data);
  try {
    const Accepted* a = s->At(u);
    if (!a) {
      if (grad) std::fill(grad, grad + n, 0.0);
      return HUGE_VAL;
    }
    if (grad)
      for (unsigned j = 0; j < n; ++j) grad[j] = a->gradients.objective[j] * s->scales[j];
    return a->point->evaluation.objective;
  } catch (const std::exception& e) {
    s->stop_reason = std::string("callback: ") + e.what();
    s->opt->force_stop();
    return HUGE_VAL;
  }
}

/// NLopt's constraints are c(u) <= 0: c_i = -g_i.
void Constraints(unsigned m, double* result, unsigned n, const double* u, double* grad, void* data) {
  auto* s = static_cast<SubSolve*>(data);
  try {
    const Accepted* a = s->At(u);
    for (unsigned i = 0; i < m; ++i) {
      result[i] = a ? -a->point->evaluation.constraints[i] : 1.0;
      if (grad)
        for (unsigned j = 0; j < n; ++j)
          grad[i * n + j] = a && a->gradients.known[i] ? -a->gradients.constraints[i][j] * s->scales[j] : 0.0;
    }
  } catch (const std::exception& e) {
    s->stop_reason = std::string("callback: ") + e.what();
    s->opt->force_stop();
    for (unsigned i = 0; i < m; ++i) result[i] = 1.0;
  }
}

KktInput KktInputOf(const Evaluator& ev, const Accepted& a) {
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
  Accepted best{p0, g0};
  const int n = ev.n();
  const int m = ev.m();
  const std::vector<double> lower = ev.ScaledLower(), upper = ev.ScaledUpper();
  double region = o.initial_region;
  std::string last_code = "none", first_rejection;
  bool converged = false;
  for (int k = 0; k < o.max_subproblems && region >= o.min_region; ++k) {
    if (ev.CheckStop(ctx) != StopReason::kNone) break;
    nlopt::opt opt(o.algorithm == "LD_MMA" ? nlopt::LD_MMA : nlopt::LD_SLSQP, static_cast<unsigned>(n));
    SubSolve s;
    s.ev = &ev;
    s.ctx = &ctx;
    s.oracle = &oracle;
    s.sequence = &sequence;
    s.opt = &opt;
    s.scales = ev.scales();
    s.seen.emplace(ev.ToSi(ev.ToScaled(best.point->x).data()), best);
    s.best = best;
    const std::vector<double> ub = ev.ToScaled(best.point->x);
    std::vector<double> lo(static_cast<std::size_t>(n)), hi(static_cast<std::size_t>(n));
    for (int j = 0; j < n; ++j) {
      const double r = region * (upper[j] - lower[j]);
      lo[j] = std::max(lower[j], ub[j] - r);
      hi[j] = std::min(upper[j], ub[j] + r);
    }
    std::vector<double> u = ub;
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
      code = opt.optimize(u, f);
    } catch (const nlopt::forced_stop&) {
      code = nlopt::FORCED_STOP;
    } catch (const nlopt::roundoff_limited&) {
      code = nlopt::ROUNDOFF_LIMITED;
    } catch (const std::exception& e) {
      code = nlopt::FAILURE;
      if (s.stop_reason.empty()) s.stop_reason = e.what();
    }
    ++out.subproblems;
    out.gradient_evaluations += s.gradient_evaluations;
    out.rejected += s.rejected;
    if (first_rejection.empty()) first_rejection = s.first_rejection;
    last_code = NloptResultName(code);
    const bool improved = s.best && Better(*s.best->point, *best.point);
    if (improved) best = *s.best;
    if (s.stop_reason == "budget") break;
    if (s.stop_reason == "rejected") {
      region *= o.shrink;  // backtrack: the sequence holds nearer the best point only
      continue;
    }
    if (!s.stop_reason.empty() || code < 0) {
      // NLopt itself failed (e.g. SLSQP's "more than 3 times" line searches): try a smaller region once more.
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
  out.message = fmt::format("{} on exact gradients: {} ({} sub-solve(s), last {}; {} gradient run(s); {} trial(s) rejected{}); {}",
                            o.algorithm, converged ? "converged" : region < o.min_region ? "trust region collapsed" : "stopped",
                            out.subproblems, last_code, out.gradient_evaluations, out.rejected,
                            first_rejection.empty() ? "" : ", first: " + first_rejection, out.kkt->Verdict());
  ctx.best = best.point;
  if (before && Better(*before, *ctx.best)) ctx.best = before;
  return out;
}

}  // namespace stepsynth::optimize
