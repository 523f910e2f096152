// The one event loop of the simulator, shared by the rigid and thesis models:
// integrate to the next stop or guard root, sample the trajectory from the
// integrator's dense output, apply resets, restart, and enforce the run's
// budgets (events, steps, wall-clock time). The model's discrete part is a
// HybridSystem; the method is an Integrator.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "core/sim/integrator.hpp"
#include "core/sim/result.hpp"
#include "core/scenario/scenario.hpp"

namespace stepsynth {

/// The discrete part of a hybrid model, over its own run state (SimState).
class HybridSystem : public OdeSystem {
 public:
  /// Guard directions in the current mode (after every reset).
  virtual GuardDirections Directions() const = 0;
  /// Where the current integration segment must end (profile knot, end of run).
  virtual double NextStop(double t) const = 0;
  /// Before every (re)start at (t, y): may update the mode and y.
  virtual void BeforeRestart(double t, double* y) = 0;
  /// After every accepted step (also one that ends at a root, before its resets).
  virtual void AfterStep(double t, const double* y, StepStatus status) = 0;
  /// Applies the resets of the fired guards at (t, y); true if the continuous
  /// problem changed (the integrator must restart).
  virtual bool HandleRoots(double t, double* y, const std::vector<int>& fired) = 0;
  /// At a stop time: true if the integrator must restart (a profile knot).
  virtual bool HandleStop(double t, double* y) = 0;
  /// After a reset that restarts the integrator, at the new (t, y).
  virtual void AfterReset(double t, const double* y) = 0;
  /// One trajectory sample at (t, y).
  virtual void Sample(double t, const double* y) = 0;
  /// True once the run has ended (outcome decided and nothing left to record).
  virtual bool Done() const = 0;
  /// Where the outcome, events and warnings go.
  virtual Result& result() = 0;
};

/// The budgets of one run (scenario.simulation): an exhausted one ends the
/// run as Outcome::kSolverFailure with a message naming it.
struct LoopLimits {
  int max_events = 1000;        ///< events (guard roots) before a Zeno stop
  long max_steps = 1000000;     ///< integrator steps, summed over restarts
  double max_wall_time_s = 0;   ///< wall-clock seconds; 0 = no limit
  double sample_rate_hz = 0;    ///< trajectory samples per second; 0 = none
  bool stiff_hint = true;       ///< the budget message suggests method = "bdf"
};

/// Counts steps and watches the clock against LoopLimits.
class RunBudget {
 public:
  explicit RunBudget(const LoopLimits& limits);
  /// One more step at time t: an empty string while within budget, else the
  /// failure message (naming the budget and what to try).
  std::string Spend(double t);

 private:
  std::string Hint() const;
  LoopLimits limits_;
  std::chrono::steady_clock::time_point start_;
  long steps_ = 0;
};

/// Refuses, before anything is allocated, a run whose trajectory would hold
/// more than options.max_samples samples (duration * sample_rate): throws
/// std::invalid_argument naming simulation.sample_rate, simulation.duration
/// and the cap.
void CheckSampleBudget(const SimulationOptions& options);

/// Runs from (t, y) until system.Done() or a budget is exhausted; t and y
/// end at the last accepted state. The state vector has y.size() entries.
void RunEventLoop(HybridSystem& system, Integrator& integrator, const LoopLimits& limits,
                  double& t, std::vector<double>& y);

}  // namespace stepsynth
