// One RAII owner of everything CVODE needs (context, memory, vector, nonlinear
// and linear solvers), with root finding. Restarts keep running totals of the
// counters that CVodeReInit zeroes. A guard left exactly at zero after a root
// (CVODE: "Root found at and very near t") is handled by one restart at that
// root (counted in SolverStats::restarts and close_root_restarts()).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/sim/integrator.hpp"
#include "core/sim/result.hpp"
#include "core/scenario/scenario.hpp"

namespace stepsynth {

struct CvodeOptions {
  CvodeMethod method = CvodeMethod::kAdams;  ///< Adams + fixed point (non-stiff) or BDF + Newton/dense
  double rtol = 1e-8;
  double atol = 1e-10;
  double max_step = 0.05;                    ///< s
  long max_steps_per_call = 100000;          ///< internal steps before CVODE gives up
};

/// CVODE in one-step mode (CV_ONE_STEP): every Step is one internal step, so
/// the event loop's step budget, not CVODE's mxstep, bounds a run.
class CvodeIntegrator final : public Integrator {
 public:
  using StepStatus = stepsynth::StepStatus;

  CvodeIntegrator(int state_size, int guard_count, OdeSystem* system, const CvodeOptions& options);
  ~CvodeIntegrator() override;
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  /// (Re)starts at (t, y): CVodeInit the first time, CVodeReInit after.
  void Restart(double t, const double* y);
  /// Integrator: Restart, SetGuardDirections and SetStopTime in one.
  void Restart(double t, const double* y, const GuardDirections& directions, double t_stop) override;
  /// Direction of each guard: +1 only increasing crossings, -1 only
  /// decreasing, 0 both. Must be called after every Restart (CVODE resets them).
  void SetGuardDirections(const GuardDirections& directions);
  void SetStopTime(double t_stop);
  /// One internal step towards t_stop: writes the new (t, y).
  StepStatus Step(double* t, double* y) override;
  /// Dense output at t inside the last step.
  void Interpolate(double t, double* y) const override;
  /// Which guards fired at the last kRoot (+1 increasing, -1 decreasing, 0 not).
  std::vector<int> FiredGuards() const override;
  /// The message of the last failure.
  const std::string& error() const override { return error_; }
  /// Totals since construction (summed over restarts).
  SolverStats Stats() const override;
  /// Restarts made for close roots (RestartAtCloseRoots), part of Stats().restarts.
  long close_root_restarts() const;

 private:
  void Accumulate();
  /// After CV_ILL_INPUT: true (and restarted at the last state handed out,
  /// same directions and stop time) if cvRcheck2 found close roots.
  bool RestartAtCloseRoots();
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string error_;
};

}  // namespace stepsynth
