// A one-entry memo of SolveDynamics (rigid_model.hpp), which is a pure
// function of (phase, pivot, drive acceleration, q, dq/dt). An embedded
// Runge-Kutta step evaluates the guards at the very state of its last stage
// (FSAL), and the guards need the same contact solve as the right-hand side:
// with this memo the solve is done once (issue 13, docs/performance.md).
#pragma once

#include <algorithm>

#include "core/model/rigid_model.hpp"

namespace stepsynth {

class DynamicsCache {
 public:
  /// SolveDynamics(model, phase, pivot, accel, y), reusing the last result if
  /// every argument is the same (the model is fixed per cache).
  const Dynamics& Solve(const RigidModel& model, const Phase& phase, Pivot pivot, double accel,
                        const double* y) {
    // The horizontal position first: it differs between the stages of a step.
    if (!(valid_ && y[0] == y_[0] && accel == accel_ && pivot == pivot_ && phase == phase_ &&
          std::equal(y + 1, y + kCoordinates, y_ + 1))) {
      SolveDynamics(model, phase, pivot, accel, y, dynamics_);
      phase_ = phase, pivot_ = pivot, accel_ = accel;
      for (int i = 0; i < kCoordinates; ++i) y_[i] = y[i];  // a loop the compiler unrolls, not a memcpy call
      valid_ = enabled_;
      ++solves_;
    } else {
      ++hits_;
    }
    return dynamics_;
  }
  /// false: every call solves (the pre-issue-13 hot path, for the baseline benchmark).
  void Enable(bool on) { enabled_ = on, valid_ = false; }
  long solves() const { return solves_; }
  long hits() const { return hits_; }

 private:
  static constexpr int kCoordinates = 8;  // q and dq/dt; the integrals do not enter
  bool enabled_ = true;
  bool valid_ = false;
  Phase phase_;
  Pivot pivot_ = Pivot::kRear;
  double accel_ = 0.0;
  double y_[kCoordinates] = {};
  Dynamics dynamics_;
  long solves_ = 0, hits_ = 0;
};

}  // namespace stepsynth
