// The resets of a wheel wedged in the step's foot (core/model/foot_contact.hpp;
// docs/model.md section 9, "The wheel wedged in the step's foot"): the
// impacts into the foot (entry (a), a wheel rolling on the ground into the
// riser and not sent up it; entry (b), a wheel sliding down the face to the
// ground) and of the other wheel landing while one is wedged; the contact
// selection with the wedged wheel's two contacts; the guards' resets
// (ground load 0: up the face; face load 0: back on the ground; the rims'
// speed changing sign); and `*_blocked` for a wheel wedged at rest or at the
// end of the run.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/model/foot_contact.hpp"
#include "core/model/rest_criterion.hpp"
#include "core/sim/bounded_list.hpp"
#include "core/sim/rigid_run.hpp"

namespace stepsynth {
namespace {

/// The slide of a wheel on the face (or the sign of a wedged wheel's
/// friction, the same encoding: its axle at rest) for rims at `rim_mps` and
/// an axle moving up the face at `arc_mps`: the contact point slips backward
/// (down) while the rims outrun the axle.
CornerSlip FaceSlideFor(const RigidModel& model, const Phase& p, int wheel, double arc_mps, double rim_mps,
                        double rim_accel) {
  if (!model.Driven(wheel == kRearWheel)) return CornerSlip::kStick;
  const double slip = arc_mps - rim_mps;
  if (slip < 0.0) return CornerSlip::kSlideBackward;
  if (slip > 0.0) return CornerSlip::kSlideForward;
  return FootSlipFor(model, p, 0.0, rim_accel);
}

}  // namespace

bool RigidRun::LandInFoot(double t, StateVector& y, int wheel, Surface surface, double rim_speed_mps,
                          EventKind kind) {
  const Phase before = state_.mode.phase;
  const Pivot pivot = state_.mode.pivot;
  const double e_before = MechanicalEnergy(model_, pivot, y.data());
  Phase all = before;
  all.skid = Skid::kNone;
  all.slip = Slip::kNone;
  SurfaceOf(all, wheel) = surface;
  const Pivot pa = PivotFor(all, pivot);
  StateVector ya = y;
  ChangePivot(model_, pivot, pa, ya.data());
  const FootImpact imp = SolveFootImpact(model_, all, pa, ya, rim_speed_mps, sc_.simulation.zeno_velocity_mps);
  if (!imp.consistent) {
    result_.AddWarning(WarningKind::kInconsistentImpact, t,
                       fmt::format("no consistent frictional impulse for the {} wheel landing on the {} in {}",
                                   WheelName(wheel), surface == Surface::kFoot ? "step's foot" : "flat", before.Name()));
    return false;
  }
  y = imp.y;
  ChangePivot(model_, pa, pivot, y.data());
  state_.step_rim = RimSpeed{t, rim_speed_mps};
  Phase closed = imp.closed;
  closed.corner_slip = FootSlipFor(model_, closed, rim_speed_mps, DriveAccel(t));
  if (closed.FootWheel() < 0) {
    // A wheel on the face slides at the rims' speed (or rolls, at it); on
    // the ground or in the air nothing slides.
    const int sw = closed.StepContactWheel();
    const BothWheels wh = ComputeWheels(model_, pivot, y.data());
    const double arc = sw == kRearWheel ? wh.rear.vz : wh.front.vz;
    closed.corner_slip = sw >= 0 ? FaceSlideFor(model_, closed, sw, arc, rim_speed_mps, DriveAccel(t))
                                 : CornerSlip::kStick;
  }
  SelectConsistentMode(y, closed, -1, true);
  const double e_after = MechanicalEnergy(model_, state_.mode.pivot, y.data());
  // The impact's work on the body by the tyres' friction: the slip part of
  // the motor's work is lost with the impact.
  const Eigen::Vector4d qd_before(ya[4], ya[5], ya[6], ya[7]);
  const Eigen::Vector4d qd_after(imp.y[4], imp.y[5], imp.y[6], imp.y[7]);
  const double drive_work = imp.friction_impulse.dot(0.5 * (qd_before + qd_after));
  y[kIdriveWork] += drive_work;
  state_.impact_loss += e_before + drive_work - e_after;
  log_.Event(t, kind, SideOf(wheel), before, state_.mode.phase, e_before + drive_work - e_after);
  return true;
}

double RigidRun::StepWheelRimSpeed(double t, const StateVector& y) const {
  if (state_.held) return 0.0;
  const Phase& ph = state_.mode.phase;
  const BothWheels wh = ComputeWheels(model_, state_.mode.pivot, y.data());
  // A driven wheel rolling on the ground or the top turns its rims at its axle's speed.
  for (int w = 0; w < 2; ++w) {
    const Surface s = SurfaceOf(ph, w);
    if ((s == Surface::kGround || s == Surface::kTop) && model_.Driven(w == kRearWheel) && ph.skid == Skid::kNone &&
        ph.slip == Slip::kNone)
      return w == kRearWheel ? wh.rear.vx : wh.front.vx;
  }
  // A driven wheel rolling up (or down) the face, at its speed along it.
  const int sw = ph.StepContactWheel();
  if (sw >= 0 && ph.FootWheel() < 0 && SurfaceOf(ph, sw) == Surface::kFace && ph.corner_slip == CornerSlip::kStick &&
      model_.Driven(sw == kRearWheel))
    return sw == kRearWheel ? wh.rear.vz : wh.front.vz;
  return StepRimSpeed(t);
}

bool RigidRun::SelectFootMode(StateVector& y, const Phase& candidate, int exclude_wheel) {
  const double tol_force = 1e-9 * model_.total_mass * kGravity;
  const double tol_accel = 1e-9 * kGravity;
  const int fw = candidate.FootWheel();
  const int ow = 1 - fw;
  const double a = DriveAccel(state_.t);
  const double rim = StepRimSpeed(state_.t);
  BoundedList<Surface, 4> foot_options{Surface::kFoot, Surface::kFace, Surface::kGround, Surface::kNone};
  if (fw == exclude_wheel) foot_options = {Surface::kNone};
  BoundedList<Surface, 2> other_options{SurfaceOf(candidate, ow)};
  if (SurfaceOf(candidate, ow) != Surface::kNone) other_options.push_back(Surface::kNone);
  if (ow == exclude_wheel) other_options = {Surface::kNone};
  BoundedList<SliderState, 2> slider_options{candidate.slider};
  if (candidate.slider == SliderState::kAtRearStop || candidate.slider == SliderState::kAtFrontStop)
    slider_options.push_back(SliderState::kFree);
  BoundedList<Phase, 16> options;  // other x foot x slider
  for (Surface so : other_options)
    for (Surface sf : foot_options)
      for (SliderState ss : slider_options) {
        Phase p;
        SurfaceOf(p, fw) = sf;
        SurfaceOf(p, ow) = so;
        p.slider = ss;
        if (ss == candidate.slider) p.rail = candidate.rail;
        p.compliant = candidate.compliant;
        if (sf == Surface::kFoot) p.corner_slip = candidate.corner_slip;
        if (sf == Surface::kFace) p.corner_slip = FaceSlideFor(model_, p, fw, 0.0, rim, a);
        options.push_back(p);
      }
  const Phase before = state_.mode.phase;
  for (const Phase& p : options) {
    StateVector yp = y;
    const Pivot pp = PivotFor(p, state_.mode.pivot);
    ChangePivot(model_, state_.mode.pivot, pp, yp.data());
    // The accelerations and forces of `p`: the wedged wheel's two loads
    // must push, like every other contact's.
    Eigen::Vector4d qdd;
    bool consistent = true;
    if (p.FootWheel() >= 0) {
      StepContactOptions o = StepContactOptionsFor(model_);
      const StepContactDynamics sd = SolveStepContactDynamics(model_, p, pp, a, yp.data(), o);
      consistent = sd.ok && sd.foot_ground_load >= -tol_force && sd.foot_face_load >= -tol_force &&
                   (SurfaceOf(p, ow) == Surface::kNone || sd.load[ow] >= -tol_force) &&
                   !(p.slider == SliderState::kAtRearStop && sd.stop_force > tol_force) &&
                   !(p.slider == SliderState::kAtFrontStop && sd.stop_force < -tol_force);
      qdd = sd.qdd;
    } else {
      const Dynamics d = SolvePhaseDynamics(model_, p, pp, a, yp.data(), SolveOptionsFor(p, state_.t));
      consistent = LoadsConsistent(model_, p, d);
      qdd = d.qdd;
    }
    if (!consistent) continue;
    // Released contacts must not accelerate into their surface, unless they
    // already separate (an impact left them moving away).
    auto released_moves_in = [&](int w, Surface s) {
      const AxlePoint ax = ComputeAxlePoint(model_, pp, w, yp.data());
      const StepContactFrame f = SurfaceFrame(model_.step, s, ax.position.x(), ax.position.y());
      if (f.normal_x * ax.velocity.x() + f.normal_z * ax.velocity.y() > 1e-9) return false;
      return GapAcceleration(model_, s, pp, w, yp.data(), qdd) < -tol_accel;
    };
    const Surface sf = SurfaceOf(p, fw);
    if (sf != Surface::kFoot && sf != Surface::kGround && fw != exclude_wheel &&
        released_moves_in(fw, Surface::kGround))
      continue;
    if (sf != Surface::kFoot && sf != Surface::kFace && fw != exclude_wheel && released_moves_in(fw, Surface::kFace))
      continue;
    if (SurfaceOf(candidate, ow) != Surface::kNone && SurfaceOf(p, ow) == Surface::kNone && ow != exclude_wheel &&
        released_moves_in(ow, SurfaceOf(candidate, ow)))
      continue;
    if (candidate.slider == SliderState::kAtRearStop && p.slider == SliderState::kFree && qdd(3) > tol_accel)
      continue;
    if (candidate.slider == SliderState::kAtFrontStop && p.slider == SliderState::kFree && qdd(3) < -tol_accel)
      continue;
    SetMode(y, Mode{p, pp});
    return !(state_.mode.phase == before);
  }
  SetMode(y, Mode{options.front(), PivotFor(options.front(), state_.mode.pivot)});
  log_.Event(state_.t, EventKind::kInconsistentContact, Side::kNone, before, state_.mode.phase);
  result_.AddWarning(WarningKind::kNoConsistentContactSet, state_.t,
                     fmt::format("no contact set of {} is consistent; kept {}", candidate.Name(),
                                 state_.mode.phase.Name()));
  return !(state_.mode.phase == before);
}

/// The ground's load on the wedged wheel reached 0: the wheel rises up the
/// face, its tyres sliding at the rims' speed (the face slide of section 9).
ResetResult RigidRun::LiftOutOfFoot(double t, StateVector& y, int) {
  const Phase before = state_.mode.phase;
  const int w = before.FootWheel();
  if (w < 0) return ResetResult::kPass;
  Phase p = before;
  SurfaceOf(p, w) = Surface::kFace;
  p.corner_slip = FaceSlideFor(model_, p, w, 0.0, StepRimSpeed(t), DriveAccel(t));
  SelectConsistentMode(y, p, -1, true);
  log_.Event(t, EventKind::kFootToFace, SideOf(w), before, state_.mode.phase);
  return ResetResult::kHandledRestart;
}

/// The face's load on the wedged wheel reached 0: it leaves the face and
/// stands (or rolls back) on the ground.
ResetResult RigidRun::LeaveFace(double t, StateVector& y, int) {
  const Phase before = state_.mode.phase;
  const int w = before.FootWheel();
  if (w < 0) return ResetResult::kPass;
  Phase p = before;
  SurfaceOf(p, w) = Surface::kGround;
  p.corner_slip = CornerSlip::kStick;
  SelectConsistentMode(y, p, -1, true);
  log_.Event(t, EventKind::kFootToGround, SideOf(w), before, state_.mode.phase);
  return ResetResult::kHandledRestart;
}

/// The rims' speed reached 0 while wedged: the friction turns round (or
/// starts, from rims at rest), the way the profile now turns them.
ResetResult RigidRun::ReverseFootRims(double t, StateVector& y, int) {
  const Phase before = state_.mode.phase;
  const int w = before.FootWheel();
  if (w < 0) return ResetResult::kPass;
  Phase p = before;
  const double rim = StepRimSpeed(t);
  p.corner_slip = FootSlipFor(model_, p, std::abs(rim) > 1e-9 ? rim : 0.0, DriveAccel(t));
  if (p == before) return ResetResult::kHandled;
  SelectConsistentMode(y, p, -1, true);
  log_.Event(t, EventKind::kFootRimReversal, SideOf(w), before, state_.mode.phase);
  return ResetResult::kHandledRestart;
}

/// A wheel on the face came down to the ground's height: it lands in the
/// step's foot (entry (b), a plastic impact on the ground, its rims turning on).
ResetResult RigidRun::DescendIntoFoot(double t, StateVector& y, int) {
  const Phase ph = state_.mode.phase;
  const int w = ph.StepContactWheel();
  if (w < 0 || SurfaceOf(ph, w) != Surface::kFace) return ResetResult::kPass;
  if (LandInFoot(t, y, w, Surface::kFoot, StepWheelRimSpeed(t, y), EventKind::kWedged))
    return ResetResult::kHandledRestart;
  log_.Terminate(w == kRearWheel ? Outcome::kRearBlocked : Outcome::kFrontBlocked,
            fmt::format("the {} wheel slid down the riser face to the ground at t = {:.3f} s (no consistent impulse)",
                        WheelName(w), t));
  return ResetResult::kHandled;
}

void RigidRun::CheckWedgedAtRest(double t, const StateVector& y) {
  const int w = state_.mode.phase.FootWheel();
  if (w < 0 || state_.finished) {
    state_.wedge_rest_since.reset();
    return;
  }
  StateVector yr = y;
  ChangePivot(model_, state_.mode.pivot, Pivot::kRear, yr.data());
  const bool drive_done = PlannedDriveFinished(t) || (state_.held && !DriveAheadAfter(t));
  if (!WedgedAtRest(sc_, drive_done, yr[kItheta], yr[kIthetaDot], yr[kIdelta], yr[kIdeltaDot])) {
    state_.wedge_rest_since.reset();
    return;
  }
  if (!state_.wedge_rest_since) state_.wedge_rest_since = t;
  if (t < *state_.wedge_rest_since + sc_.simulation.settle_time_s - 1e-12) return;
  log_.Terminate(w == kRearWheel ? Outcome::kRearBlocked : Outcome::kFrontBlocked,
            fmt::format("the {} wheel is wedged in the step's foot, the robot at rest there from t = {:.3f} s with "
                        "the drive done",
                        WheelName(w), *state_.wedge_rest_since));
}

bool RigidRun::FinishWedged() {
  const int w = state_.mode.phase.FootWheel();
  if (w < 0) return false;
  result_.outcome = w == kRearWheel ? Outcome::kRearBlocked : Outcome::kFrontBlocked;
  result_.message = fmt::format("the {} wheel was still wedged in the step's foot when the run ended at t = {:.3f} s",
                                WheelName(w), state_.t);
  return true;
}

}  // namespace stepsynth
