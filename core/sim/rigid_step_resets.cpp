// The resets of the ON_CORNER entries of the guard table (rigid_guards.hpp):
// a wheel landing on the step's corner or riser face, rolling over onto the
// top, coming to rest against the step, and starting or ending a slide on it.
// docs/model.md section 9 is the reference.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/model/corner_phase.hpp"
#include "core/model/foot_contact.hpp"
#include "core/sim/rigid_run.hpp"

namespace stepsynth {

/// The impact on the corner (centre above it) or the face (below it). On the
/// face it counts only if it sends the wheel up the face (a driven wheel
/// rolling into it keeps its rim speed, now up the face, as far as friction
/// allows); otherwise the caller declares the wheel blocked.
bool RigidRun::LandOnStepReset(double t, StateVector& y, int wheel, Surface surface) {
  if (surface == Surface::kCorner && BeginCompliantLanding(t, y, wheel)) return true;
  const Phase before = state_.mode.phase;
  const Pivot pivot = state_.mode.pivot;
  const int rolling = RollingDrivenWheel(model_, before);
  const BothWheels wh = ComputeWheels(model_, pivot, y.data());
  const WheelKinematics& k = wheel == kRearWheel ? wh.rear : wh.front;
  // A driven wheel rolling on the ground into the face spins at its rolling
  // speed; with robot.traction = "slip" the rolling driven wheel's rims turn
  // at the speed servo's reference, whichever wheel lands.
  const bool rolls_in = rolling == wheel && surface == Surface::kFace;
  const double rim = model_.tyre_slip && rolling >= 0 ? RimSpeedNow(state_, profile_, t)
                     : rolls_in                       ? k.vx
                                                      : std::numeric_limits<double>::quiet_NaN();
  const double e_before = MechanicalEnergy(model_, pivot, y.data());
  // simulation.corner_landing_drive = "held": a driven wheel landing from the
  // air turns at the drive's rim speed (the servo's reference with "slip",
  // else the rolling driven axle's speed; unknown with no wheel rolling).
  double landing_rim = std::numeric_limits<double>::quiet_NaN();
  if (model_.corner_landing_held && model_.Driven(wheel == kRearWheel) && rolling != wheel) {
    if (model_.tyre_slip) {
      landing_rim = RimSpeedNow(state_, profile_, t);
    } else if (rolling >= 0) {
      landing_rim = (rolling == kRearWheel ? wh.rear : wh.front).vx;
    }
  }
  const CornerLanding l = LandOnStep(model_, before, pivot, y.data(), wheel, surface, rolling, model_.tire_friction,
                                     rim, sc_.simulation.zeno_velocity_mps, landing_rim);
  if (!l.ok) return false;
  if (surface == Surface::kFace && (!l.consistent || SurfaceOf(l.phase, wheel) != Surface::kFace)) return false;
  StateVector ya = l.y_after;
  ChangePivot(model_, l.pivot, pivot, ya.data());
  y = ya;
  if (l.phase.corner_slip != CornerSlip::kStick)
    state_.step_rim = RimSpeed{t, l.landing_held ? landing_rim
                                  : rolls_in     ? k.vx
                                                 : StepSlipVelocity(model_, l.phase, pivot, y.data(), 0.0)};
  if (!l.consistent) {
    result_.AddWarning(WarningKind::kInconsistentImpact, t,
                       fmt::format("no complementary impulse for the {} wheel meeting the step's {} in {}: all "
                                   "touching contacts closed",
                                   WheelName(wheel), surface == Surface::kCorner ? "corner" : "face", before.Name()));
  }
  state_.tracker.Clearance(wheel, model_.step.TouchMargin(k.x, k.z, k.vx, k.vz));
  // A wheel that rebounds off the corner (simulation.corner_restitution)
  // leaves it: the contact sets are chosen without it.
  SelectConsistentMode(y, l.phase, l.bounced ? wheel : -1, !l.bounced);
  // From the located root a released wheel's step guard started at 0 or
  // below, and a push back into the step went through it unseen.
  PlaceReleasedWheel(y, wheel, l.phase);
  const double e_after = MechanicalEnergy(model_, state_.mode.pivot, y.data());
  y[kIdriveWork] += l.drive_work;
  state_.impact_loss += e_before + l.drive_work - e_after;
  log_.Event(t, surface == Surface::kCorner ? EventKind::kLandingCorner : EventKind::kLandingFace, SideOf(wheel),
           before, state_.mode.phase, e_before + l.drive_work - e_after);
  return true;
}

/// `foot_rim_speed_mps`: the driven rims' speed while a wheel is wedged in the step's foot.
ImpactSolution StopImpact(const RigidModel& model, const Phase& p, Pivot pivot, const StateVector& y,
                          double foot_rim_speed_mps) {
  if (p.FootWheel() >= 0) return FootStopImpact(model, p, pivot, y, foot_rim_speed_mps);
  const int drive = RollingDrivenWheel(model, p);
  if (p.StepContactWheel() < 0) return SolveImpact(model, p, pivot, y.data(), drive);
  const StepImpactSolution s = SolveStepImpact(model, p, pivot, y.data(), drive, model.tire_friction);
  ImpactSolution out;
  out.ok = s.ok;
  out.qd_after = s.qd_after;
  out.stop_impulse = s.stop_impulse;
  out.drive_impulse = s.drive_impulse;
  out.drive_direction = s.drive_direction;
  out.drive_work = s.drive_work;
  return out;
}

/// On the corner the centre reached the riser line: the wheel rolls onto the
/// top (no impulse: the tangent is horizontal there). On the face it reached
/// the corner's height: it goes on rolling (or sliding) on the corner.
ResetResult RigidRun::RollOverStep(double t, StateVector& y, int) {
  const Phase before = state_.mode.phase;
  const int w = before.StepContactWheel();
  if (w < 0) return ResetResult::kPass;
  const bool on_corner = SurfaceOf(before, w) == Surface::kCorner;
  Phase p = before;
  if (on_corner) {
    p = RollOntoTop(before);
  } else {
    SurfaceOf(p, w) = Surface::kCorner;
  }
  SetMode(y, Mode{p, PivotFor(p, state_.mode.pivot)});
  SelectConsistentMode(y, state_.mode.phase, -1, true);
  log_.Event(t, on_corner ? EventKind::kRolledOver : EventKind::kFaceToCorner, SideOf(w), before, state_.mode.phase);
  return ResetResult::kHandledRestart;
}

ResetResult StopOnStep(ResetScope& s, double t, StateVector& y, int) {
  const Phase& ph = s.state.mode.phase;
  const int w = ph.StepContactWheel();
  if (w < 0) return ResetResult::kPass;
  const BothWheels wh = ComputeWheels(s.model, s.state.mode.pivot, y.data());
  const WheelKinematics& k = w == kRearWheel ? wh.rear : wh.front;
  const bool below = k.z <= s.model.step.height_m + 1e-12 && SurfaceOf(ph, w) == Surface::kCorner;
  if (SurfaceOf(ph, w) == Surface::kFace) {
    // On the face the wheel is not stopped: friction still acts, and it slides
    // back down (or is lifted later); at the ground it lands in the step's
    // foot (guard face_descent, rigid_foot_resets.cpp).
    s.log.Event(t, EventKind::kStoppedOnStep, SideOf(w), ph, ph);
    return ResetResult::kHandled;
  }
  s.log.Event(t, below ? EventKind::kFellOffCorner : EventKind::kStoppedOnStep, SideOf(w), ph, ph);
  s.log.Terminate(w == kRearWheel ? Outcome::kRearBlocked : Outcome::kFrontBlocked,
                  fmt::format("the {} wheel {} the step's {} at t = {:.3f} s", WheelName(w),
                              below ? "fell back off" : "came to rest against",
                              SurfaceOf(ph, w) == Surface::kCorner ? "corner" : "riser face", t));
  return ResetResult::kHandled;
}

/// Rolling needs more friction than mu N: the driven wheel on the step
/// slides, its motor still holding the rim speed it had.
ResetResult RigidRun::StartStepSlide(double t, StateVector& y, int) {
  const Phase before = state_.mode.phase;
  const int w = before.StepContactWheel();
  if (w < 0) return ResetResult::kPass;
  const StepContactDynamics sd = SolveStepContactDynamics(model_, before, state_.mode.pivot, DriveAccel(t), y.data(),
                                                          StepContactOptionsFor(model_));
  Phase p = before;
  p.corner_slip = SlideFor(sd, w);
  state_.step_rim = RimSpeed{t, StepSlipVelocity(model_, before, state_.mode.pivot, y.data(), 0.0)};
  SetMode(y, Mode{p, state_.mode.pivot});
  log_.Event(t, EventKind::kStepSlideStart, SideOf(w), before, state_.mode.phase);
  return ResetResult::kHandledRestart;
}

/// The slip stopped: the wheel rolls again (if friction then suffices; if
/// not, the slide-start guard fires at once the other way). With
/// robot.traction = "slip" (the rims at the speed servo's reference, as the
/// flat tyres' EndTyreSlip) a wheel that rolling would ask more than mu N of
/// slides the other way at once.
ResetResult RigidRun::EndStepSlide(double t, StateVector& y, int) {
  const Phase before = state_.mode.phase;
  const int w = before.StepContactWheel();
  if (w < 0) return ResetResult::kPass;
  Phase p = before;
  p.corner_slip = CornerSlip::kStick;
  if (model_.tyre_slip) {
    const StepContactDynamics sd =
        SolveStepContactDynamics(model_, p, state_.mode.pivot, DriveAccel(t), y.data(), StepContactOptionsFor(model_));
    const double tol_force = 1e-9 * model_.total_mass * kGravity;
    if (sd.ok && sd.drive_wheel == w && model_.tire_friction * sd.load[w] - std::abs(sd.tangential[w]) < -tol_force) {
      p.corner_slip = SlideFor(sd, w);
      if (p.corner_slip == before.corner_slip) return ResetResult::kHandled;  // crossed only numerically
    }
  }
  SetMode(y, Mode{p, state_.mode.pivot});
  log_.Event(t, EventKind::kStepSlideEnd, SideOf(w), before, state_.mode.phase);
  return ResetResult::kHandledRestart;
}

}  // namespace stepsynth
