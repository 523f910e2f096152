// A one-entry memo of SolveDynamics (rigid_model.hpp), which is a pure
// function of (phase, pivot, drive acceleration, q, dq/dt), and the
// SolveWorkspace its solves keep the phase's set-up in: the run's scratch for
// the contact solve. An embedded Runge-Kutta step evaluates the guards at the
// very state of its last stage (FSAL), and the guards need the same contact
// solve as the right-hand side: with this memo the solve is done once.
// One cache serves one model (one run).
#pragma once

#include <algorithm>

#include "core/model/phase_equations.hpp"
#include "core/model/rigid_model.hpp"

namespace stepsynth {

class DynamicsCache {
 public:
  /// SolveDynamics(model, phase, pivot, accel, y, rim_speed_mps), reusing the
  /// last result if every argument is the same (the model is fixed per
  /// cache). The rim speed is the speed servo's reference (0 without it).
  const Dynamics& Solve(const RigidModel& model, const Phase& phase, Pivot pivot, double accel,
                        const double* y, double rim_speed_mps = 0.0) {
    // The horizontal position first: it differs between the stages of a step.
    if (!(valid_ && y[0] == y_[0] && accel == accel_ && rim_speed_mps == rim_ && pivot == pivot_ &&
          phase == phase_ && std::equal(y + 1, y + kCoordinates, y_ + 1))) {
      SolveDynamics(model, phase, pivot, accel, y, rim_speed_mps, workspace_, dynamics_);
      phase_ = phase, pivot_ = pivot, accel_ = accel, rim_ = rim_speed_mps;
      for (int i = 0; i < kCoordinates; ++i) y_[i] = y[i];  // a loop the compiler unrolls, not a memcpy call
      valid_ = true;
      ++solves_;
    } else {
      ++hits_;
    }
    return dynamics_;
  }
  /// The workspace of the cache's solves, for the run's other solves of its
  /// phases (samples): they keep its set-up, and leave the cached result alone.
  SolveWorkspace& workspace() { return workspace_; }
  long solves() const { return solves_; }
  long hits() const { return hits_; }

 private:
  static constexpr int kCoordinates = 8;  // q and dq/dt; the integrals do not enter
  bool valid_ = false;
  Phase phase_;
  Pivot pivot_ = Pivot::kRear;
  double accel_ = 0.0;
  double rim_ = 0.0;
  double y_[kCoordinates] = {};
  Dynamics dynamics_;
  SolveWorkspace workspace_;  ///< the phase set-up SolveDynamics keeps between solves
  long solves_ = 0, hits_ = 0;
};

}  // namespace stepsynth
