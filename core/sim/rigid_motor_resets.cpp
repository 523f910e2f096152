// The motor-limit entries of the rigid model's guard table (a drivetrain
// with a stall torque or a current limit, core/model/drivetrain.hpp,
// docs/model.md section 10): when the profile needs more torque than the
// motors give at the wheels' speed, the driven axle is no longer prescribed
// and the motors pass their limit torque (Phase::saturation), until the
// profile's need comes back within the limit. After every other reset and at
// every restart the saturation is settled again from the need there.
// With the speed servo (drivetrain.servo_time_constant) there are no
// saturation events: the servo's torque is clipped to the motors' window in
// the solve (ServoTorqueWithinMotors), and its reference speed is here.
#include <algorithm>
#include <cmath>
#include <iterator>
#include <utility>

#include "core/model/drivetrain.hpp"
#include "core/sim/rigid_run.hpp"

namespace stepsynth {
namespace {
/// A headroom within this of 0 (N m) is at the limit: the round-off of the
/// root that switched the saturation, which the restart must not undo.
double TorqueTolerance(const RigidModel& model) { return 1e-9 * model.total_mass * kGravity * model.wheel_radius; }

/// The side a need outside the window saturates on.
Saturation SideOf(const TorqueWindow& w, double need_nm) {
  return w.forward_nm - need_nm <= need_nm - w.backward_nm ? Saturation::kForward : Saturation::kBackward;
}
}  // namespace

double RigidRun::ServoReference(double t) const {
  if (servo_minimum_.empty()) return 0.0;
  const double w = sc_.start_speed_mps + profile_.VelocityChange(t);
  // The last listed time at or before t (the first is 0).
  auto it = std::upper_bound(servo_minimum_.begin(), servo_minimum_.end(), t,
                             [](double ts, const std::pair<double, double>& e) { return ts < e.first; });
  const double least = it == servo_minimum_.begin() ? w : std::min(w, std::prev(it)->second);
  return least < 0.0 ? w - least : w;
}

StepContactOptions RigidRun::SolveOptionsFor(const Phase& p, double t) const {
  StepContactOptions o = StepContactOptionsFor(model_);
  if (model_.drivetrain.servo && p.StepContactWheel() < 0) o.rim_speed_mps = ServoReference(t);
  return o;
}

void RigidRun::NoteTorqueHeadroom(double t, const GuardContext& c) {
  const Phase& ph = state_.mode.phase;
  if (model_.drivetrain.servo) {
    // The servo's torque before the motors' clip: negative headroom where it is clipped.
    if (!model_.drivetrain.torque_limited || !c.has_dynamics || !ServoApplies(model_, ph)) return;
    const double want = ServoTorque(model_, ph, state_.mode.pivot, c.y, ServoReference(t));
    state_.torque_seen.emplace_back(t, TorqueHeadroom(MotorWindow(model_, ph, state_.mode.pivot, c.y), want));
    return;
  }
  if (!model_.drivetrain.torque_limited || !c.has_dynamics || state_.held || !SaturationApplies(model_, ph)) return;
  const double need = DriveTorque(model_, ph.saturation != Saturation::kNone ? c.unsaturated : c.dynamics);
  state_.torque_seen.emplace_back(t, TorqueHeadroom(MotorWindow(model_, ph, state_.mode.pivot, c.y), need));
}

Phase RigidRun::WithMotorLimit(const Phase& p, Pivot pivot, const double* y, double accel) const {
  Phase out = p;
  out.saturation = Saturation::kNone;
  if (!model_.drivetrain.torque_limited || state_.held || !SaturationApplies(model_, out)) return out;
  const Dynamics d = SolveDynamics(model_, out, pivot, accel, y);
  const TorqueWindow w = MotorWindow(model_, out, pivot, y);
  const double need = DriveTorque(model_, d), tol = TorqueTolerance(model_);
  if (TorqueHeadroom(w, need) < -tol) {
    out.saturation = SideOf(w, need);
  } else if (p.saturation != Saturation::kNone) {
    // Still at the limit (its end is the guard's), unless clearly within it.
    const double own = p.saturation == Saturation::kForward ? w.forward_nm - need : need - w.backward_nm;
    if (own <= tol) out.saturation = p.saturation;
  }
  return out;
}

void RigidRun::NoteMotorChange(double t, const Phase& before, const Phase& after) {
  if (after.saturation == before.saturation) return;
  if (after.saturation != Saturation::kNone && before.saturation == Saturation::kNone) {
    result_.AddWarning(WarningKind::kMotorSaturated, t,
                       "the profile needs more torque than the motors give at the wheels' speed: the drive "
                       "saturates and the axle falls behind the profile (torque_margin < 0)");
  }
  log_.Event(t, after.saturation == Saturation::kNone ? EventKind::kMotorUnsaturated : EventKind::kMotorSaturated,
             Side::kNone, before, after);
}

void RigidRun::SettleMotors(double t, const StateVector& y) {
  if (!model_.drivetrain.torque_limited) return;
  const Phase before = state_.mode.phase;
  state_.mode.phase = WithMotorLimit(before, state_.mode.pivot, y.data(), DriveAccel(t));
  NoteMotorChange(t, before, state_.mode.phase);
}

ResetResult RigidRun::SaturateMotors(double t, StateVector& y, int) {
  const Phase before = state_.mode.phase;
  const Dynamics d = SolveDynamics(model_, before, state_.mode.pivot, DriveAccel(t), y.data());
  const TorqueWindow w = MotorWindow(model_, before, state_.mode.pivot, y.data());
  state_.mode.phase.saturation = SideOf(w, DriveTorque(model_, d));
  NoteMotorChange(t, before, state_.mode.phase);
  return ResetResult::kHandledRestart;
}

ResetResult RigidRun::UnsaturateMotors(double t, StateVector&, int) {
  const Phase before = state_.mode.phase;
  state_.mode.phase.saturation = Saturation::kNone;
  NoteMotorChange(t, before, state_.mode.phase);
  return ResetResult::kHandledRestart;
}

}  // namespace stepsynth
