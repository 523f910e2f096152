// One RAII owner of everything CVODE needs (context, memory, vector, nonlinear
// and linear solvers), with root finding. Restarts keep running totals of the
// counters that CVodeReInit zeroes.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "core/scenario.hpp"

namespace stepsynth {

/// The system CVODE integrates. Implementations must not throw: return 0 on
/// success, > 0 for a recoverable failure (CVODE retries a smaller step), < 0
/// to abort.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual int Rhs(double t, const double* y, double* ydot) = 0;
  virtual int Guards(double t, const double* y, double* g) = 0;
};

struct CvodeOptions {
  CvodeMethod method = CvodeMethod::kAdams;  ///< Adams + fixed point (non-stiff) or BDF + Newton/dense
  double rtol = 1e-8;
  double atol = 1e-10;
  double max_step = 0.05;                    ///< s
  long max_steps_per_call = 100000;          ///< internal steps before CVODE gives up
};

class CvodeIntegrator {
 public:
  enum class StepStatus { kStepped, kRoot, kReachedStop, kFailed };

  CvodeIntegrator(int state_size, int guard_count, OdeSystem* system, const CvodeOptions& options);
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  /// (Re)starts at (t, y): CVodeInit the first time, CVodeReInit after.
  void Restart(double t, const double* y);
  /// Direction of each guard: +1 only increasing crossings, -1 only
  /// decreasing, 0 both. Must be called after every Restart (CVODE resets them).
  void SetGuardDirections(const std::vector<int>& directions);
  void SetStopTime(double t_stop);
  /// One internal step towards t_stop: writes the new (t, y).
  StepStatus Step(double* t, double* y);
  /// Dense output at t inside the last step.
  void Interpolate(double t, double* y) const;
  /// Which guards fired at the last kRoot (+1 increasing, -1 decreasing, 0 not).
  std::vector<int> FiredGuards() const;
  /// The message of the last failure.
  const std::string& error() const { return error_; }
  /// Totals since construction (summed over restarts).
  SolverStats Stats() const;

 private:
  void Accumulate();
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string error_;
};

}  // namespace stepsynth
