// Test-only reference for the rigid run's guards: a HybridSystem that
// forwards every call to a RigidRun but evaluates EVERY guard of the table at
// each guard evaluation, from the run's current mode and hold, and gives the
// integrator every guard's direction (so every guard is scanned). The run
// itself evaluates only the guards of its kept active list
// (RigidRun::CurrentActiveGuards); the oracle counts every evaluation where
// the two disagree, so a stale list or a mode condition that reads more than
// the mode and hold shows up as a mismatch, and a run through it must end
// bit for bit where the run alone does. It also reads each guard alone
// through RigidRun::GuardValue and counts where that differs from Guards.
#pragma once

#include <cmath>
#include <cstring>
#include <vector>

#include "core/sim/rigid_run.hpp"

namespace stepsynth::testing {

class EveryGuardOracle final : public HybridSystem {
 public:
  explicit EveryGuardOracle(RigidRun& run) : run_(run) {}

  int Rhs(double t, const double* y, double* ydot) override { return run_.Rhs(t, y, ydot); }
  int Guards(double t, const double* y, double* g) override {
    const int rc = run_.Guards(t, y, g);
    const GuardContext c = run_.ContextAt(t, y, true);
    for (const GuardSpec& spec : RigidGuardTable()) {
      const int i = static_cast<int>(spec.id);
      const double every = GuardValue(spec, c);
      ++evaluations_;
      if (!SameBits(every, g[i])) ++mismatches_;
      // One guard alone, as the sensitivities read it (RigidRun::GuardValue).
      if (!SameBits(run_.GuardValue(i, t, y), g[i])) ++single_mismatches_;
    }
    return rc;
  }
  int GuardsOf(double t, const double* y, const std::vector<int>& which, double* g) override {
    return run_.GuardsOf(t, y, which, g);
  }
  /// Every guard's direction in the current mode: none is left out of the scans.
  GuardDirections Directions() const override {
    GuardDirections dir(kGuardCount, GuardDirection::kNone);
    for (const GuardSpec& spec : RigidGuardTable()) dir[static_cast<int>(spec.id)] = spec.direction(run_.state().mode);
    return dir;
  }
  double NextStop(double t) const override { return run_.NextStop(t); }
  void BeforeRestart(double t, double* y) override { run_.BeforeRestart(t, y); }
  void AfterStep(double t, const double* y, StepStatus status) override { run_.AfterStep(t, y, status); }
  bool HandleRoots(double t, double* y, const std::vector<int>& fired) override {
    return run_.HandleRoots(t, y, fired);
  }
  bool HandleStop(double t, double* y) override { return run_.HandleStop(t, y); }
  void AfterReset(double t, const double* y) override { run_.AfterReset(t, y); }
  void Sample(double t, const double* y) override { run_.Sample(t, y); }
  bool Done() const override { return run_.Done(); }
  Result& result() override { return run_.result(); }

  long evaluations() const { return evaluations_; }
  /// Guard values where the run's active list and every guard's own mode condition disagree.
  long mismatches() const { return mismatches_; }
  /// Guard values where RigidRun::GuardValue (one guard, a contact solve only
  /// if it reads one, no notes) and the run's Guards disagree.
  long single_mismatches() const { return single_mismatches_; }

 private:
  static bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
  RigidRun& run_;
  long evaluations_ = 0;
  long mismatches_ = 0;
  long single_mismatches_ = 0;
};

}  // namespace stepsynth::testing
