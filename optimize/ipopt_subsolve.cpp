#include "optimize/ipopt_subsolve.hpp"

#include <algorithm>
#include <exception>
#include <mutex>

#include "optimize/ipopt_application.hpp"
#include "optimize/ipopt_tnlp.hpp"

namespace stepsynth::optimize {
namespace {

/// The trust region's problem: the record's accepted trials and their exact gradients.
class TrustRegionTnlp : public ScaledTnlp {
 public:
  TrustRegionTnlp(PolishTrials& trials, std::vector<double> lower, std::vector<double> upper, std::vector<double> u0,
                  int m)
      : ScaledTnlp(std::move(lower), std::move(upper), std::move(u0), m), trials_(trials) {}

 protected:
  bool Objective(const double* u, double* f) override {
    const AcceptedTrial* a = At(u);
    if (!a) return false;  // rejected or refused: Ipopt backs off
    *f = a->point->evaluation.objective;
    return true;
  }

  bool Constraints(const double* u, double* g) override {
    const AcceptedTrial* a = At(u);
    if (!a) return false;
    std::copy(a->point->evaluation.constraints.begin(), a->point->evaluation.constraints.begin() + m(), g);
    return true;
  }

  bool ObjectiveGradient(const double* u, double* grad) override {
    const AcceptedTrial* a = At(u);
    if (!a) return false;
    const std::vector<double>& scales = trials_.scales();
    for (int j = 0; j < n(); ++j) grad[j] = a->gradients.objective[j] * scales[j];  // d f / d u = d f / d x * scale
    return true;
  }

  bool Jacobian(const double* u, double* values) override {
    const AcceptedTrial* a = At(u);
    if (!a) return false;
    const std::vector<double>& scales = trials_.scales();
    for (int i = 0; i < m(); ++i)
      for (int j = 0; j < n(); ++j)
        values[i * n() + j] = a->gradients.known[i] ? a->gradients.constraints[i][j] * scales[j] : 0.0;
    return true;
  }

  bool Continue() override { return trials_.stop() == TrialStop::kNone; }

 private:
  const AcceptedTrial* At(const double* u) {
    try {
      return trials_.At(u);
    } catch (const std::exception& e) {
      trials_.Fail(std::string("callback: ") + e.what());
      return nullptr;
    }
  }

  PolishTrials& trials_;
};

bool Converged(Ipopt::ApplicationReturnStatus s) {
  return s == Ipopt::Solve_Succeeded || s == Ipopt::Solved_To_Acceptable_Level ||
         s == Ipopt::Search_Direction_Becomes_Too_Small;  // no further progress with these gradients
}

}  // namespace

SubSolveEnd RunIpoptSubSolve(PolishTrials& trials, const std::vector<double>& lower, const std::vector<double>& upper,
                             const std::vector<double>& u0, const IpoptSubSolveOptions& o) {
  SubSolveEnd end;
  end.failed = true;
  std::lock_guard lock(IpoptSolveLock());
  try {
    IpoptSettings settings;
    settings.tol = o.tol;
    settings.constr_viol_tol = 1e-8;  // below the evaluator's feasibility tolerance (1e-7)
    settings.max_iter = o.max_iterations;
    std::string error;
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = MakeIpoptApplication(settings, &error);
    if (!Ipopt::IsValid(app)) {
      end.code = error;
      return end;
    }
    const int m = static_cast<int>(trials.best()->point->evaluation.constraints.size());
    Ipopt::SmartPtr<Ipopt::TNLP> tnlp = new TrustRegionTnlp(trials, lower, upper, u0, m);
    const Ipopt::ApplicationReturnStatus s = app->OptimizeTNLP(tnlp);
    end.code = IpoptStatusName(s);
    end.failed = !Converged(s);
  } catch (const std::exception& e) {
    end.code = std::string("ipopt exception: ") + e.what();
  } catch (...) {
    end.code = "ipopt: unknown exception";
  }
  return end;
}

}  // namespace stepsynth::optimize
