#include "optimize/polish_trials.hpp"

#include <fmt/format.h>

namespace stepsynth::optimize {

PolishTrials::PolishTrials(Evaluator& ev, StartContext& ctx, const GradientOracle& oracle, const std::string& sequence,
                           const AcceptedTrial& best, bool stop_on_rejection)
    : ev_(ev), ctx_(ctx), oracle_(oracle), sequence_(sequence), stop_on_rejection_(stop_on_rejection), best_(best) {
  seen_.emplace(ev.ToSi(ev.ToScaled(best.point->x).data()), best);  // the key At() looks up
}

const AcceptedTrial* PolishTrials::At(const double* u) {
  const std::vector<double> x = ev_.ToSi(u);
  auto it = seen_.find(x);
  if (it == seen_.end()) {
    if (stop_ != TrialStop::kNone) return nullptr;
    const PointPtr p = ev_.Evaluate(x, ctx_);
    if (!p) {
      stop_ = TrialStop::kBudget;
      return nullptr;
    }
    std::optional<AcceptedTrial> a;
    if (!p->ok) {
      Reject(fmt::format("the trial did not evaluate ({})", p->evaluation.message));
    } else {
      PointGradients g = oracle_(x, *p);
      ++gradient_evaluations_;
      if (g.sequence != sequence_) {
        Reject("a trial left the start's event sequence");
      } else if (!g.ok) {
        Reject("no gradients at a trial: " + g.why);
      } else {
        a = AcceptedTrial{p, std::move(g)};
        if (!best_ || Better(*p, *best_->point)) best_ = a;
      }
    }
    it = seen_.emplace(x, std::move(a)).first;
  }
  return it->second ? &*it->second : nullptr;
}

void PolishTrials::Fail(const std::string& what) {
  if (error_.empty()) error_ = what;
  stop_ = TrialStop::kError;
}

void PolishTrials::Reject(const std::string& why) {
  ++rejected_;
  if (first_rejection_.empty()) first_rejection_ = why;
  if (stop_on_rejection_ && stop_ == TrialStop::kNone) stop_ = TrialStop::kRejected;
}

}  // namespace stepsynth::optimize
