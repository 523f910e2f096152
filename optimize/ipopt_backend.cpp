// Ipopt 3.11.9 adapter: a TNLP in the scaled variables u = x / scale, with
// finite-difference gradients and an L-BFGS Hessian. Debian's Ipopt uses the
// sequential MUMPS, which is not thread-safe: one solve at a time in the
// process (IpoptSolveLock, optimize/ipopt_application.hpp); parallelism only
// inside the finite differences.
#include <algorithm>
#include <exception>
#include <mutex>
#include <optional>

#include <coin/IpoptConfig.h>
#include <fmt/format.h>

#include "optimize/backend.hpp"
#include "optimize/finite_difference.hpp"
#include "optimize/ipopt_application.hpp"
#include "optimize/ipopt_tnlp.hpp"

namespace stepsynth::optimize {
namespace {

/// The back-end's problem: the whole box, the evaluator's values and finite
/// differences of them.
class StepsynthTnlp : public ScaledTnlp {
 public:
  StepsynthTnlp(Evaluator& ev, StartContext& ctx, std::vector<double> u0)
      : ScaledTnlp(ev.ScaledLower(), ev.ScaledUpper(), std::move(u0), ev.m()), ev_(ev), ctx_(ctx) {}

 protected:
  bool Objective(const double* u, double* f) override {
    PointPtr p = ev_.Evaluate(ev_.ToSi(u), ctx_);
    if (!p || !p->ok) return false;  // Ipopt backs off
    *f = p->evaluation.objective;
    return true;
  }

  bool Constraints(const double* u, double* g) override {
    PointPtr p = ev_.Evaluate(ev_.ToSi(u), ctx_);
    if (!p || !p->ok) return false;
    std::copy(p->evaluation.constraints.begin(), p->evaluation.constraints.begin() + m(), g);
    return true;
  }

  bool ObjectiveGradient(const double* u, double* grad) override {
    const Derivatives* d = Derivs(u);
    if (!d) return false;
    std::copy(d->grad.begin(), d->grad.begin() + n(), grad);
    return true;
  }

  bool Jacobian(const double* u, double* values) override {
    const Derivatives* d = Derivs(u);
    if (!d) return false;
    std::copy(d->jac.begin(), d->jac.end(), values);
    return true;
  }

  bool Continue() override { return ev_.CheckStop(ctx_) == StopReason::kNone; }

 private:
  const Derivatives* Derivs(const double* u) {
    std::vector<double> x = ev_.ToSi(u);
    if (!derivs_ || derivs_x_ != x) {
      derivs_.reset();
      Derivatives d = FiniteDifferences(ev_, ctx_, u, [](const Point& p) { return p.evaluation.objective; });
      if (!d.ok) return nullptr;
      derivs_ = std::move(d);
      derivs_x_ = std::move(x);
    }
    return &*derivs_;
  }

  Evaluator& ev_;
  StartContext& ctx_;
  std::optional<Derivatives> derivs_;  // the last gradient and Jacobian, for the same x
  std::vector<double> derivs_x_;
};

}  // namespace

std::string IpoptBackendName(const Options& o) {
  return fmt::format("ipopt {} (L-BFGS Hessian, {} finite differences, step {:g} * scale, "
                     "native constraints g >= 0)",
                     IPOPT_VERSION, o.fd_central ? "central" : "forward", o.fd_relative_step);
}

StartOutcome RunIpoptStart(Evaluator& ev, StartContext& ctx, const std::vector<double>& x0) {
  const Options& o = ev.options();
  ctx.limit = o.max_evaluations;
  ctx.stop = StopReason::kNone;
  StartOutcome out;
  std::lock_guard lock(IpoptSolveLock());
  try {
    IpoptSettings settings;
    settings.tol = o.ipopt_tol;
    settings.constr_viol_tol = std::max(o.constraint_tolerance, 1e-12);
    settings.max_iter = o.ipopt_max_iterations;
    std::string error;
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = MakeIpoptApplication(settings, &error);
    if (!Ipopt::IsValid(app)) {
      out.status = Status::kFailed;
      out.message = error;
      return out;
    }
    auto* raw = new StepsynthTnlp(ev, ctx, ev.ToScaled(ev.Clamp(x0)));
    Ipopt::SmartPtr<Ipopt::TNLP> tnlp = raw;
    const Ipopt::ApplicationReturnStatus s = app->OptimizeTNLP(tnlp);
    out.message = fmt::format("ipopt: {} after {} iterations", IpoptStatusName(s), raw->iterations());
    switch (s) {
      case Ipopt::Solve_Succeeded:
      case Ipopt::Solved_To_Acceptable_Level:
      case Ipopt::Feasible_Point_Found:
        out.status = Status::kConverged;
        break;
      case Ipopt::Search_Direction_Becomes_Too_Small:
        out.status = Status::kConverged;
        out.message += " (no further progress with these gradients; taken as converged)";
        break;
      case Ipopt::Infeasible_Problem_Detected:
        out.status = Status::kInfeasible;
        break;
      case Ipopt::Maximum_Iterations_Exceeded:
        out.status = Status::kMaxEvaluations;
        out.message += fmt::format(" (ipopt_max_iterations = {})", o.ipopt_max_iterations);
        break;
      case Ipopt::Maximum_CpuTime_Exceeded:
        out.status = Status::kMaxTime;
        break;
      default:
        // A stop of ours (callback false, refused evaluations) shows up as
        // User_Requested_Stop or as an evaluation error.
        if (ctx.stop != StopReason::kNone) {
          out.status = ToStatus(ctx.stop);
          out.message += ctx.stop == StopReason::kInterrupted ? " (stop requested)"
                         : ctx.stop == StopReason::kMaxTime   ? " (wall-time budget used up)"
                                                              : " (evaluation budget used up)";
        } else {
          out.status = Status::kFailed;
        }
        break;
    }
  } catch (const std::exception& e) {
    out.status = Status::kFailed;
    out.message = fmt::format("ipopt: exception {}", e.what());
  } catch (...) {
    out.status = Status::kFailed;
    out.message = "ipopt: unknown exception";
  }
  return out;
}

}  // namespace stepsynth::optimize
