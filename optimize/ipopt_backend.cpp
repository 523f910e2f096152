// Ipopt 3.11.9 adapter: a TNLP in the scaled variables u = x / scale, with
// finite-difference gradients and an L-BFGS Hessian. Debian's Ipopt uses the
// sequential MUMPS, which is not thread-safe: one solve at a time in the
// process (g_ipopt_mutex); parallelism only inside the finite differences.
#include <algorithm>
#include <exception>
#include <mutex>
#include <optional>

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpTNLP.hpp>
#include <coin/IpoptConfig.h>
#include <fmt/format.h>

#include "optimize/backend.hpp"
#include "optimize/finite_difference.hpp"

namespace stepsynth::optimize {
namespace {

std::mutex g_ipopt_mutex;

using Ipopt::Index;
using Ipopt::Number;

class StepsynthTnlp : public Ipopt::TNLP {
 public:
  StepsynthTnlp(Evaluator& ev, StartContext& ctx, std::vector<double> u0)
      : ev_(ev), ctx_(ctx), u0_(std::move(u0)) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = ev_.n();
    m = ev_.m();
    nnz_jac_g = n * m;  // dense
    nnz_h_lag = 0;      // limited-memory Hessian
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    const auto lo = ev_.ScaledLower();
    const auto hi = ev_.ScaledUpper();
    std::copy(lo.begin(), lo.begin() + n, x_l);
    std::copy(hi.begin(), hi.begin() + n, x_u);
    std::fill(g_l, g_l + m, 0.0);   // g(x) >= 0
    std::fill(g_u, g_u + m, 2e19);  // > nlp_upper_bound_inf (1e19): no upper bound
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    std::copy(u0_.begin(), u0_.begin() + n, x);
    return true;
  }

  bool eval_f(Index, const Number* u, bool, Number& obj_value) override {
    PointPtr p = At(u);
    if (!p || !p->ok) return false;  // Ipopt backs off
    obj_value = p->evaluation.objective;
    return true;
  }

  bool eval_grad_f(Index n, const Number* u, bool, Number* grad_f) override {
    const Derivatives* d = Derivs(u);
    if (!d) return false;
    std::copy(d->grad.begin(), d->grad.begin() + n, grad_f);
    return true;
  }

  bool eval_g(Index, const Number* u, bool, Index m, Number* g) override {
    PointPtr p = At(u);
    if (!p || !p->ok) return false;
    std::copy(p->evaluation.constraints.begin(), p->evaluation.constraints.begin() + m, g);
    return true;
  }

  bool eval_jac_g(Index n, const Number* u, bool, Index m, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    if (!values) {
      Index k = 0;
      for (Index i = 0; i < m; ++i) {
        for (Index j = 0; j < n; ++j, ++k) {
          iRow[k] = i;
          jCol[k] = j;
        }
      }
      return true;
    }
    const Derivatives* d = Derivs(u);
    if (!d) return false;
    std::copy(d->jac.begin(), d->jac.end(), values);
    return true;
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number, Number, Number, Number,
                             Number, Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    iterations_ = iter;
    return ev_.CheckStop(ctx_) == StopReason::kNone;
  }

  void finalize_solution(Ipopt::SolverReturn status, Index, const Number* u, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    solver_return_ = status;
    if (u) solution_ = ev_.ToSi(u);  // for the record; the reported point is the evaluator's best
  }

  int iterations() const { return iterations_; }
  const std::vector<double>& solution() const { return solution_; }

 private:
  // No exception may leave an eval_*: Ipopt would report
  // NonIpopt_Exception_Thrown; we prefer a false (a failed point).
  PointPtr At(const Number* u) {
    try {
      return ev_.Evaluate(ev_.ToSi(u), ctx_);
    } catch (...) {
      return nullptr;
    }
  }

  const Derivatives* Derivs(const Number* u) {
    try {
      std::vector<double> x = ev_.ToSi(u);
      if (!derivs_ || derivs_x_ != x) {
        derivs_.reset();
        Derivatives d = FiniteDifferences(ev_, ctx_, u, [](const Point& p) { return p.evaluation.objective; });
        if (!d.ok) return nullptr;
        derivs_ = std::move(d);
        derivs_x_ = std::move(x);
      }
      return &*derivs_;
    } catch (...) {
      return nullptr;
    }
  }

  Evaluator& ev_;
  StartContext& ctx_;
  std::vector<double> u0_;
  std::optional<Derivatives> derivs_;  // the last gradient and Jacobian, for the same x
  std::vector<double> derivs_x_;
  std::vector<double> solution_;
  Ipopt::SolverReturn solver_return_ = Ipopt::UNASSIGNED;
  int iterations_ = 0;
};

const char* Name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "unknown ApplicationReturnStatus";
}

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
  std::lock_guard lock(g_ipopt_mutex);
  try {
    // Without a console journal nothing is printed (no banner either);
    // the options go in before Initialize, which reads print_level.
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication(false);
    auto opts = app->Options();
    bool set_ok = opts->SetIntegerValue("print_level", 0) &&
                  opts->SetStringValue("hessian_approximation", "limited-memory") &&
                  opts->SetNumericValue("tol", o.ipopt_tol) &&
                  opts->SetNumericValue("constr_viol_tol", std::max(o.constraint_tolerance, 1e-12)) &&
                  opts->SetIntegerValue("max_iter", o.ipopt_max_iterations) &&
                  // CPU time counts every thread's; the wall-time budget is
                  // checked in intermediate_callback instead.
                  opts->SetNumericValue("max_cpu_time", 1e7);
    if (!set_ok) {
      out.status = Status::kFailed;
      out.message = "ipopt: an option was rejected";
      return out;
    }
    Ipopt::ApplicationReturnStatus init = app->Initialize("");  // "": no ipopt.opt from the cwd
    if (init != Ipopt::Solve_Succeeded) {
      out.status = Status::kFailed;
      out.message = fmt::format("ipopt: Initialize returned {}", Name(init));
      return out;
    }
    auto* raw = new StepsynthTnlp(ev, ctx, ev.ToScaled(ev.Clamp(x0)));
    Ipopt::SmartPtr<Ipopt::TNLP> tnlp = raw;
    const Ipopt::ApplicationReturnStatus s = app->OptimizeTNLP(tnlp);
    out.message = fmt::format("ipopt: {} after {} iterations", Name(s), raw->iterations());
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
