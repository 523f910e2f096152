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
      scenarios_.push_back(std::move(sc));
    }
  }
}

void RunFamily::Restore(const SimState& snapshot, const std::vector<SensitivityColumn>& columns) {
  nominal_->RestoreState(snapshot);
  const DiscreteValues d0 = DiscreteValuesOf(snapshot);
  SimState moved = snapshot;
  for (int k = 0; k < size(); ++k) {
    for (int sign : {+1, -1}) {
      DiscreteValues d = d0;
      for (int i = 0; i < kDiscreteValueCount; ++i) d[i] += offset(k, sign) * steps_[k] * columns[k].d[i];
      SetDiscreteValues(moved, d);
      this->moved(k, sign).RestoreState(moved);
    }
    if (backward_index_[k] >= 0) {
      DiscreteValues d = d0;
      for (int i = 0; i < kDiscreteValueCount; ++i) d[i] -= steps_[k] * columns[k].d[i];
      SetDiscreteValues(moved, d);
      backward_runs_[backward_index_[k]]->RestoreState(moved);
    }
  }
}

}  // namespace stepsynth
