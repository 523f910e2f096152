// The trial points of one sub-solve of the gradient polish
// (optimize/gradient_polish.hpp), whichever solver proposes them (NLopt's
// LD_SLSQP or LD_MMA, or Ipopt: optimize/ipopt_subsolve.hpp): each is
// evaluated once, its gradients asked of the oracle, and it is accepted only
// when it evaluated, has gradients and keeps the start's event sequence.
// The record is the one place that rule lives. Internal to optimize/.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "optimize/gradient_polish.hpp"

namespace stepsynth::optimize {

/// A point the polish accepted: the evaluator's point and its gradients.
struct AcceptedTrial {
  PointPtr point;
  PointGradients gradients;
};

/// Why a sub-solve should stop now.
enum class TrialStop {
  kNone,
  kBudget,    ///< the evaluator refused a point (evaluations, wall time or a stop request)
  kRejected,  ///< a trial was rejected and the record stops on rejection
  kError,     ///< a solver callback threw (`error` says what)
};

class PolishTrials {
 public:
  /// `best` is the sub-solve's centre, accepted already. With
  /// `stop_on_rejection` a rejected trial stops the sub-solve (kRejected);
  /// without, it is only refused and the solver may try elsewhere.
  PolishTrials(Evaluator& ev, StartContext& ctx, const GradientOracle& oracle, const std::string& sequence,
               const AcceptedTrial& best, bool stop_on_rejection);

  /// The accepted trial at u (scaled), or null: rejected, or refused because
  /// the sub-solve is stopping (`stop()` then says why). Once stopping,
  /// no new point is evaluated.
  const AcceptedTrial* At(const double* u);
  /// A solver callback's exception: stops the sub-solve with kError.
  void Fail(const std::string& what);

  TrialStop stop() const { return stop_; }
  const std::string& error() const { return error_; }
  const std::optional<AcceptedTrial>& best() const { return best_; }  ///< best accepted by merit (Better)
  int gradient_evaluations() const { return gradient_evaluations_; }
  int rejected() const { return rejected_; }
  const std::string& first_rejection() const { return first_rejection_; }
  const std::vector<double>& scales() const { return ev_.scales(); }

 private:
  void Reject(const std::string& why);

  Evaluator& ev_;
  StartContext& ctx_;
  const GradientOracle& oracle_;
  const std::string& sequence_;
  bool stop_on_rejection_;
  std::map<std::vector<double>, std::optional<AcceptedTrial>> seen_;  ///< x (SI) -> accepted, or rejected (nullopt)
  std::optional<AcceptedTrial> best_;
  TrialStop stop_ = TrialStop::kNone;
  std::string error_, first_rejection_;
  int gradient_evaluations_ = 0, rejected_ = 0;
};

}  // namespace stepsynth::optimize
