#include "core/sensitivity/run_family.hpp"

#include <stdexcept>

namespace stepsynth {

RunFamily::RunFamily(const Scenario& base, const std::vector<SensitivityParameter>& parameters,
                     double relative_step, bool central, bool backward_runs) {
  scenarios_.push_back(std::make_unique<Scenario>(base));
  nominal_ = std::make_unique<RigidRun>(*scenarios_.back());
  for (const SensitivityParameter& p : parameters) {
    if (!(p.scale > 0.0)) throw std::invalid_argument(p.key + ": the difference scale must be > 0");
    const double h = relative_step * p.scale;
    steps_.push_back(h);
    forward_.push_back(!central || p.value - h < p.lower);
    for (int sign : {+1, -1}) {
      auto sc = std::make_unique<Scenario>(base);
      p.set(*sc, p.value + offset(static_cast<int>(steps_.size()) - 1, sign) * h);
      runs_.push_back(std::make_unique<RigidRun>(*sc));
      scenarios_.push_back(std::move(sc));
    }
    backward_index_.push_back(-1);
    if (backward_runs && forward_.back() && !(p.value - h < p.lower)) {
      auto sc = std::make_unique<Scenario>(base);
      p.set(*sc, p.value - h);
      backward_index_.back() = static_cast<int>(backward_runs_.size());
      backward_runs_.push_back(std::make_unique<RigidRun>(*sc));
      key_of_backward_.push_back(static_cast<int>(steps_.size()) - 1);
      scenarios_.push_back(std::move(sc));
    }
  }
  stale_.assign(runs_.size() + backward_runs_.size(), false);
}

void RunFamily::Restore(const SimState& snapshot, const std::vector<SensitivityColumn>& columns) {
  nominal_->RestoreState(snapshot);
  pending_ = snapshot;
  pending_d_.resize(steps_.size());
  for (int k = 0; k < size(); ++k) pending_d_[k] = columns[k].d;
  stale_.assign(runs_.size() + backward_runs_.size(), true);
}

void RunFamily::Refresh(std::size_t i) {
  // Run (k, sign), or backward run j: its parameter and its offset in steps.
  const bool backward = i >= runs_.size();
  const int k = backward ? key_of_backward_[i - runs_.size()] : static_cast<int>(i / 2);
  const double o = backward ? -1.0 : offset(k, i % 2 == 0 ? +1 : -1);
  DiscreteValues d = DiscreteValuesOf(pending_);
  for (int j = 0; j < kDiscreteValueCount; ++j) d[j] += o * steps_[k] * pending_d_[k][j];
  (backward ? *backward_runs_[i - runs_.size()] : *runs_[i]).RestoreState(pending_, [&](SimState& s) {
    SetDiscreteValues(s, d);
  });
  stale_[i] = false;
}

}  // namespace stepsynth
