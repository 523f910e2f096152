// Fixed-step explicit Euler behind the Integrator interface (the thesis's
// method for the rigid model). Roots are located here, once: the earliest
// direction-aware sign change of any guard within a step, by linear
// interpolation of the guard values, and the step is shortened to it.
#pragma once

#include <string>
#include <vector>

#include "core/sim/integrator.hpp"

namespace stepsynth {

class EulerIntegrator final : public Integrator {
 public:
  /// dt_s: the step, s. The system must outlive the integrator.
  EulerIntegrator(int state_size, int guard_count, OdeSystem* system, double dt_s);

  void Restart(double t, const double* y, const GuardDirections& directions, double t_stop) override;
  StepStatus Step(double* t, double* y) override;
  /// Linear between the last step's ends (Euler's own interpolant).
  void Interpolate(double t, double* y) const override;
  std::vector<int> FiredGuards() const override { return fired_; }
  const std::string& error() const override { return error_; }
  SolverStats Stats() const override { return stats_; }

 private:
  void EvaluateGuards(double t, const double* y, std::vector<double>& g);
  /// Fraction of the step at the earliest counted sign change (> 1: none); fills fired_.
  double LocateRoot(const std::vector<double>& g_new);

  int n_, guards_;
  OdeSystem* system_;
  double dt_;
  double t_ = 0.0, t_stop_ = 0.0, t_prev_ = 0.0;
  std::vector<double> y_, y_prev_, f_, g_old_, g_new_;
  GuardDirections directions_;
  std::vector<int> fired_;
  bool at_root_ = false;
  std::string error_;
  SolverStats stats_;
};

}  // namespace stepsynth
