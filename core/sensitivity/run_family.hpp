// The nominal run and, per parameter, two runs of the scenario with that
// parameter moved by +h and -h: what every directional difference of the
// replay evaluates the model, the guards and the resets on. Each run is an
// ordinary RigidRun put into a snapshot of the nominal run's state
// (RigidRun::RestoreState), with the discrete state's continuous values
// (discrete_values.hpp) moved along their sensitivities, so no model,
// guard or reset is written twice: a change of the model needs none here.
#pragma once

#include <memory>
#include <vector>

#include "core/sensitivity/discrete_values.hpp"
#include "core/sensitivity/parameter.hpp"
#include "core/sim/rigid_run.hpp"

namespace stepsynth {

/// One column of the sensitivity matrix: d(state vector)/dp_k and
/// d(discrete values)/dp_k, per SI unit of the parameter.
struct SensitivityColumn {
  StateVector y{};
  DiscreteValues d{};
};

class RunFamily {
 public:
  /// `relative_step`: h_k = relative_step * parameter.scale; `central`
  /// false: every key is differenced forward. `backward_runs` (with central
  /// false): a run at -h_k per key too (backward()), for a difference that
  /// must not take the + side (a profile knot the + run has moved past).
  RunFamily(const Scenario& base, const std::vector<SensitivityParameter>& parameters, double relative_step,
            bool central = true, bool backward_runs = false);
  RunFamily(const RunFamily&) = delete;
  RunFamily& operator=(const RunFamily&) = delete;

  int size() const { return static_cast<int>(steps_.size()); }
  double step(int k) const { return steps_[k]; }
  RigidRun& nominal() { return *nominal_; }
  /// Parameter k moved by offset(k, sign) * h_k (sign +1 or -1), in the
  /// state of the last Restore (put into it here, at its first use since).
  RigidRun& moved(int k, int sign) { return Current(2 * static_cast<std::size_t>(k) + (sign > 0 ? 0 : 1)); }
  /// The same run, for the caller to put into a state itself
  /// (RigidRun::RestoreState) before any use: the last Restore's state is
  /// not put into it (until the next Restore).
  RigidRun& Detached(int k, int sign) {
    const std::size_t i = 2 * static_cast<std::size_t>(k) + (sign > 0 ? 0 : 1);
    stale_[i] = false;
    return *runs_[i];
  }
  /// The side's offset in steps: +1 and -1 (central differences), or +1 and
  /// 0 for a key within a step of its lower bound (forward differences: the
  /// -1 side is the nominal scenario). Every difference of the replay is
  /// (F(offset +1) - F(offset -1)) / ((offset(+1) - offset(-1)) h).
  double offset(int k, int sign) const { return sign > 0 ? 1.0 : forward_[k] ? 0.0 : -1.0; }
  /// The difference's denominator, (offset(+1) - offset(-1)) h_k.
  double span(int k) const { return (forward_[k] ? 1.0 : 2.0) * steps_[k]; }
  /// True if a run with parameter k at -h_k exists: a central key, or a
  /// forward one with backward_runs (not a key within a step of its lower bound).
  bool has_backward(int k) const { return !forward_[k] || backward_index_[k] >= 0; }
  /// That run (has_backward(k)).
  RigidRun& backward(int k) {
    return forward_[k] ? Current(runs_.size() + static_cast<std::size_t>(backward_index_[k])) : moved(k, -1);
  }

  /// Puts every run into `snapshot` (the nominal at once, each moved run at
  /// its first use through moved() or backward(): a replay step uses few of
  /// them); run (k, sign) with its discrete values moved by offset(k, sign) *
  /// h_k * columns[k].d, the backward run by -h_k * columns[k].d.
  /// tests/core/sensitivity/run_family_test.cpp holds the lazy runs to the
  /// states an eager restore gives them.
  void Restore(const SimState& snapshot, const std::vector<SensitivityColumn>& columns);

 private:
  /// Run i (runs_, then backward_runs_), put into the pending state if stale.
  RigidRun& Current(std::size_t i) {
    if (stale_[i]) Refresh(i);
    return i < runs_.size() ? *runs_[i] : *backward_runs_[i - runs_.size()];
  }
  void Refresh(std::size_t i);

  std::vector<std::unique_ptr<Scenario>> scenarios_;  ///< the runs hold references to these
  std::unique_ptr<RigidRun> nominal_;
  std::vector<std::unique_ptr<RigidRun>> runs_;
  std::vector<std::unique_ptr<RigidRun>> backward_runs_;  ///< forward keys' -h runs (backward_runs)
  std::vector<int> backward_index_;                       ///< into backward_runs_, or -1
  std::vector<double> steps_;
  std::vector<bool> forward_;
  // The last Restore's state, put into each moved run at its first use.
  SimState pending_;                        ///< the snapshot
  std::vector<DiscreteValues> pending_d_;   ///< per parameter: columns[k].d
  std::vector<int> key_of_backward_;        ///< backward_runs_[j]'s parameter
  std::vector<bool> stale_;                 ///< per run (runs_, then backward_runs_): not yet in pending_
};

}  // namespace stepsynth
