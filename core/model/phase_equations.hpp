// The set-up of a contact phase's reduced equations (phase_dynamics.cpp) and
// SolveWorkspace, the scratch a run owns to keep that set-up from one solve
// to the next. The set-up depends on the state and the drive only through
// qdd_known(kX) = accel and, in a skid or a tyre slip, through theta and the
// contact directions: outside those two it holds until the phase, the pivot
// or the model's drive layout or traction arm change
// (tests/core/model/phase_dynamics_test.cpp compares a kept set-up with a
// fresh one bit for bit).
#pragma once

#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "core/model/pitch_trig.hpp"
#include "core/model/rigid_model.hpp"

namespace stepsynth {

/// The shape of a phase for the solve: which wheels touch and drive, and how
/// the axle's horizontal motion is set (prescribed by the profile, skidding
/// at zero load, or sliding under mu N).
struct PhaseCase {
  int contacts = 0;
  bool pivot_is_rear = false, pivot_touches = false, pivot_driven = false;
  bool two = false, skid = false, slipping = false, prescribed = false, slider_fixed = false;
  /// The driven axle the profile would prescribe, with its motors at their
  /// torque limit (Phase::saturation): X is free and the limit torque acts.
  bool saturated = false;
  /// The driven axle the profile would prescribe, under the speed servo
  /// (drivetrain.servo_time_constant, ServoApplies): X is free and the
  /// servo's torque acts.
  bool servo = false;
};

/// The reduced system: the known accelerations, and one equation per free
/// coordinate, each a combination (a row of `weights`) of the dynamics rows
/// in which the unknown contact forces cancel.
struct PhaseEquations {
  Eigen::Vector4d qdd_known = Eigen::Vector4d::Zero();
  int free_index[4] = {0, 0, 0, 0};
  int n = 0;  ///< free coordinates, 0..4
  Eigen::Matrix4d weights = Eigen::Matrix4d::Zero();
  Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, 3> slip_dirs;  ///< force directions while slipping
  /// The rows of `weights` as their nonzero entries, if none has more than
  /// two (every phase but the tyre slip's): the reduced system is then summed
  /// over those alone.
  struct SparseRow {
    int count = 0;
    int column[2] = {0, 0};
    double weight[2] = {0.0, 0.0};
  };
  SparseRow rows[4];
  bool sparse = false;
};

/// The case and reduced equations of (phase, pivot) at state y and drive acceleration accel.
void SetUpPhaseEquations(const RigidModel& model, const Phase& phase, Pivot pivot, double accel, const double* y,
                         PhaseCase* pc, PhaseEquations* eq);

/// Mutable scratch of SolveDynamics: the set-up of the phase it solved last,
/// and cos and sin of the last pitch (theta stays exactly constant while both
/// wheels touch, and the guards at a step's end see its last stage's state).
/// Owned by a run (through its DynamicsCache, dynamics_cache.hpp), never
/// shared between threads; `valid` is false until a set-up that can be kept
/// (not a skid or a tyre slip) has been made.
struct SolveWorkspace {
  double theta = std::numeric_limits<double>::quiet_NaN(), cos_theta = 1.0, sin_theta = 0.0;  ///< sincos(theta)
  bool valid = false;
  Phase phase;
  Pivot pivot = Pivot::kRear;
  bool rear_driven = false, front_driven = false;
  double traction_arm = 0.0;
  PhaseCase pc;
  PhaseEquations eq;
  /// cos and sin of `angle` into c and s, kept for the next call.
  void CosSin(double angle, double& c, double& s) {
    // (By value, as since it was written: an angle equal to the last one but
    // for a zero's sign takes the last one's values. A miss asks the
    // thread's last angle, which gives exactly sincos's values.)
    if (angle != theta) PitchCosSin(angle, cos_theta, sin_theta), theta = angle;
    c = cos_theta, s = sin_theta;
  }
};

}  // namespace stepsynth
