// The resets of the rigid model's guard table (rigid_guards.hpp): impacts,
// lift-offs, the consistent-contact selection after every event, and the
// terminal events. docs/model.md section 4 is the reference.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include <fmt/format.h>

#include "core/model/corner_phase.hpp"
#include "core/model/impact.hpp"
#include "core/model/tyre_slip.hpp"
#include "core/sim/bounded_list.hpp"
#include "core/sim/rigid_run.hpp"

namespace stepsynth {
namespace {
constexpr double kDeg = 180.0 / std::numbers::pi;
}  // namespace

int SkidWheel(const RigidModel& model, const Phase& candidate) {
  const bool touch[2] = {candidate.RearTouches(), candidate.FrontTouches()};
  const bool driven[2] = {touch[kRearWheel] && model.rear_driven, touch[kFrontWheel] && model.front_driven};
  if (driven[kRearWheel] && driven[kFrontWheel]) return -1;  // the other axle keeps driving
  if (driven[kRearWheel]) return kRearWheel;
  if (driven[kFrontWheel]) return kFrontWheel;
  return -1;
}

bool LoadsConsistent(const RigidModel& model, const Phase& phase, const Dynamics& d) {
  if (!d.ok) return false;
  const double tol_force = 1e-9 * model.total_mass * kGravity;
  if (phase.RearTouches() && phase.skid != Skid::kRear && d.rear_load < -tol_force) return false;
  if (phase.FrontTouches() && phase.skid != Skid::kFront && d.front_load < -tol_force) return false;
  if (phase.slider == SliderState::kAtRearStop && d.stop_force > tol_force) return false;
  if (phase.slider == SliderState::kAtFrontStop && d.stop_force < -tol_force) return false;
  return true;
}

bool ReleasedWheelsSeparate(const RigidModel& model, const Phase& candidate, const Phase& p, Pivot pivot,
                            const double* y, const Dynamics& d, int exclude_wheel, bool allow_skid) {
  const double tol_accel = 1e-9 * kGravity;
  const bool touch[2] = {candidate.RearTouches(), candidate.FrontTouches()};
  // Acceleration away from the surface the wheel touched in `candidate`
  // (vertical on flat ground; along the contact normal on the corner or face).
  auto vertical = [&](int w) { return GapAcceleration(model, SurfaceOf(candidate, w), pivot, w, y, d.qdd); };
  for (int w = 0; w < 2; ++w)
    if (touch[w] && SurfaceOf(p, w) == Surface::kNone && w != exclude_wheel && vertical(w) < -tol_accel) return false;
  if (candidate.slider == SliderState::kAtRearStop && p.slider == SliderState::kFree && d.qdd(3) > tol_accel) return false;
  if (candidate.slider == SliderState::kAtFrontStop && p.slider == SliderState::kFree && d.qdd(3) < -tol_accel) return false;
  // Releasing the driven wheel removes its drive and it would fall back: skid instead.
  if (exclude_wheel >= 0 && touch[exclude_wheel] && vertical(exclude_wheel) < -tol_accel && allow_skid &&
      SkidWheel(model, candidate) == exclude_wheel)
    return false;
  return true;
}

/// Picks, among the contact sets that keep only touching wheels (those of
/// `candidate`), the largest one whose loads are all non-negative and whose
/// released wheels accelerate away; likewise for a slider at a stop. A wheel
/// in `exclude_wheel` must be released (it just lifted). If no set is
/// consistent and exactly one driven wheel is involved, that wheel skids at
/// zero load (the Filippov sliding mode). Returns true if the mode changed.
bool RigidRun::SelectConsistentMode(StateVector& y, const Phase& candidate, int exclude_wheel, bool allow_skid) {
  if (candidate.FootWheel() >= 0) return SelectFootMode(y, candidate, exclude_wheel);  // rigid_foot_resets.cpp
  const double a = DriveAccel(state_.t);
  BoundedList<Phase, 8> options;  // 4 contact subsets x 2 slider states
  const bool touch[2] = {candidate.RearTouches(), candidate.FrontTouches()};
  BoundedList<SliderState, 2> slider_options{candidate.slider};
  if (candidate.slider == SliderState::kAtRearStop || candidate.slider == SliderState::kAtFrontStop)
    slider_options.push_back(SliderState::kFree);
  for (int mask : {3, 1, 2, 0}) {  // contact subsets, largest first
    bool valid = true;
    for (int w = 0; w < 2; ++w) {
      const bool in = mask & (1 << w);
      if (in && (!touch[w] || w == exclude_wheel)) valid = false;
    }
    if (!valid) continue;
    for (SliderState ss : slider_options) {
      Phase p;
      p.rear = (mask & 1) ? candidate.rear : Surface::kNone;
      p.front = (mask & 2) ? candidate.front : Surface::kNone;
      p.slider = ss;
      if (p.StepContactWheel() >= 0) p.corner_slip = candidate.corner_slip;
      p.compliant = candidate.compliant;  // a tyre on the corner under its force is no rigid contact
      if (ss == candidate.slider) p.rail = candidate.rail;  // the rail friction's sign, while it slides
      // The driven tyres' slip (robot.traction = "slip") is part of the
      // dynamics a set is judged by: a set judged rolling, with the slip
      // then settled by SettleTyreSlip, could release a wheel that the
      // slipping drive pushes straight back down (a chatter of landings).
      if (TyreSlipApplies(model_, p)) p.slip = candidate.slip;
      options.push_back(p);
    }
  }
  const Phase before = state_.mode.phase;
  for (const Phase& option : options) {
    StateVector yp = y;
    const Pivot pp = PivotFor(option, state_.mode.pivot);
    ChangePivot(model_, state_.mode.pivot, pp, yp.data());
    // With a drivetrain torque limit each set is judged with the motors at
    // their limit where its need exceeds it (rigid_motor_resets.cpp).
    Phase p = option;
    if (model_.drivetrain.torque_limited) {
      p.saturation = before.saturation;
      p = WithMotorLimit(p, pp, yp.data(), a);
    }
    const Dynamics d = SolvePhaseDynamics(model_, p, pp, a, yp.data(), SolveOptionsFor(p, state_.t));
    if (!LoadsConsistent(model_, p, d) ||
        !ReleasedWheelsSeparate(model_, candidate, p, pp, yp.data(), d, exclude_wheel, allow_skid))
      continue;
    SetMode(y, Mode{p, pp});
    NoteMotorChange(state_.t, before, state_.mode.phase);
    return !(state_.mode.phase == before);
  }
  // No consistent set: a driven wheel at zero load that can neither push nor
  // lift (the rear-drive braking trap) skids.
  if (allow_skid && SkidWheel(model_, candidate) >= 0 && candidate.StepContactWheel() < 0) {
    Phase p = candidate;
    p.skid = SkidWheel(model_, candidate) == kRearWheel ? Skid::kRear : Skid::kFront;
    SetMode(y, Mode{p, PivotFor(p, state_.mode.pivot)});
    return !(state_.mode.phase == before);
  }
  // Fall back to the largest admissible set (reported as an event and a warning).
  if (!options.empty()) {
    SetMode(y, Mode{options.front(), PivotFor(options.front(), state_.mode.pivot)});
    log_.Event(state_.t, EventKind::kInconsistentContact, Side::kNone, before, state_.mode.phase);
    result_.AddWarning(WarningKind::kNoConsistentContactSet, state_.t,
                       fmt::format("no contact set of {} is consistent; kept {}", candidate.Name(),
                                   state_.mode.phase.Name()));
  }
  return !(state_.mode.phase == before);
}

namespace {

/// An impulse with the contacts of a trial set closed.
struct ImpactTrial {
  ImpactSolution impulse;
  StateVector y{};
  bool valid = false;  ///< every closed contact pushes, every open touching wheel separates
};

ImpactTrial TryImpact(const RigidModel& model, Pivot pivot, const Phase& all, const Phase& p,
                      const StateVector& y, int rolling_driven) {
  constexpr double tol = 1e-9;
  ImpactTrial tr;
  tr.y = y;
  const Pivot pp = PivotFor(p, pivot);
  ChangePivot(model, pivot, pp, tr.y.data());
  const int drive_wheel =
      rolling_driven >= 0 && SurfaceOf(p, rolling_driven) != Surface::kNone ? rolling_driven : -1;
  tr.impulse = SolveImpact(model, p, pp, tr.y.data(), drive_wheel);
  if (!tr.impulse.ok) return tr;
  for (int i = 0; i < 4; ++i) tr.y[4 + i] = tr.impulse.qd_after(i);
  ChangePivot(model, pp, pivot, tr.y.data());
  tr.valid = true;
  if (p.RearTouches() && tr.impulse.rear_impulse < -tol) tr.valid = false;
  if (p.FrontTouches() && tr.impulse.front_impulse < -tol) tr.valid = false;
  for (int w = 0; w < 2; ++w) {
    if (SurfaceOf(all, w) != Surface::kNone && SurfaceOf(p, w) == Surface::kNone) {
      const double v = w == kRearWheel ? tr.impulse.rear_vertical_velocity : tr.impulse.front_vertical_velocity;
      if (v < -tol) tr.valid = false;
    }
  }
  return tr;
}

}  // namespace

bool RigidRun::Land(double t, StateVector& y, int wheel, Surface surface, EventKind kind) {
  const Phase before = state_.mode.phase;
  // The other wheel lands while one is wedged in the step's foot or on the
  // riser face: that wheel's contacts in their own frames (rigid_foot_resets.cpp).
  if (const int sw = before.StepContactWheel(); sw >= 0 && SurfaceOf(before, sw) != Surface::kCorner)
    return LandInFoot(t, y, wheel, surface, StepWheelRimSpeed(t, y), kind);
  const Pivot pivot = state_.mode.pivot;
  const double e_before = MechanicalEnergy(model_, pivot, y.data());
  Phase all = before;
  all.skid = Skid::kNone;
  SurfaceOf(all, wheel) = surface;
  const bool simple = sc_.simulation.impact == ImpactModel::kSimple;
  // The driven wheel that was already rolling keeps its speed through the impact.
  const int rolling = RollingDrivenWheel(model_, before);
  if (sc_.simulation.impact == ImpactModel::kFrictional) {
    if (LandFrictional(t, y, wheel, all, rolling, kind, e_before)) return true;
    result_.AddWarning(WarningKind::kInconsistentImpact, t,
                       fmt::format("no consistent frictional impulse for the {} landing in {}: the "
                                   "complementarity law was used",
                                   WheelName(wheel), before.Name()));
  }
  // Every touching contact closed first (also the thesis's simple rule), then
  // the landing wheel alone (a hard landing throws the other wheel up), then
  // the other wheel alone (its impulse lifts the landing wheel clear).
  const ImpactTrial closed_all = TryImpact(model_, pivot, all, all, y, rolling);
  const ImpactTrial* chosen = (simple || closed_all.valid) ? &closed_all : nullptr;
  ImpactTrial landing_alone, other_alone;
  if (!chosen && all.ContactCount() == 2) {
    Phase p = all;
    SurfaceOf(p, 1 - wheel) = Surface::kNone;
    landing_alone = TryImpact(model_, pivot, all, p, y, rolling);
    if (landing_alone.valid) {
      // The other wheel is thrown up. If only slowly, a rocking sequence of
      // ever smaller impacts would follow (Zeno): end it with both closed.
      const double v = wheel == kRearWheel ? landing_alone.impulse.front_vertical_velocity
                                           : landing_alone.impulse.rear_vertical_velocity;
      const bool zeno = v < sc_.simulation.zeno_velocity_mps && closed_all.impulse.ok;
      if (zeno) {
        result_.AddWarning(WarningKind::kZenoStop, t,
                           fmt::format("a landing would throw the other wheel up at {:.3g} m/s, below "
                                       "simulation.zeno_velocity = {} m/s: both contacts closed",
                                       v, sc_.simulation.zeno_velocity_mps));
      }
      chosen = zeno ? &closed_all : &landing_alone;
    } else {
      Phase q = all;
      SurfaceOf(q, wheel) = Surface::kNone;
      other_alone = TryImpact(model_, pivot, all, q, y, rolling);
      if (other_alone.valid) chosen = &other_alone;
    }
  }
  if (!chosen && closed_all.impulse.ok) {  // no complementary set found: the simple rule
    chosen = &closed_all;
    result_.AddWarning(WarningKind::kInconsistentImpact, t,
                       fmt::format("no complementary impulse for the {} landing in {}: all touching "
                                   "contacts closed",
                                   WheelName(wheel), before.Name()));
  }
  if (!chosen) return false;
  y = chosen->y;
  const double drive_work = chosen->impulse.drive_work;
  // Which contacts are closed after the impulse: a wheel the impulse sends
  // upwards (the other one, or the landing one itself) is open.
  Phase closed = all;
  const BothWheels wh = ComputeWheels(model_, state_.mode.pivot, y.data());
  const double vz[2] = {wh.rear.vz, wh.front.vz};
  for (int w = 0; w < 2; ++w)
    if (SurfaceOf(closed, w) != Surface::kNone && vz[w] > 1e-9) SurfaceOf(closed, w) = Surface::kNone;
  SelectConsistentMode(y, closed, -1, true);
  PlaceReleasedWheel(y, wheel, all);
  const double e_after = MechanicalEnergy(model_, state_.mode.pivot, y.data());
  // E_after = E_before + drive impulse work - loss.
  y[kIdriveWork] += drive_work;
  state_.impact_loss += e_before + drive_work - e_after;
  log_.Event(t, kind, SideOf(wheel), before, state_.mode.phase, e_before + drive_work - e_after);
  return true;
}

/// The frictional law (core/model/impact.hpp). The drive turns the rims at the
/// commanded speed: the rolling driven axle's speed, or, with no driven wheel
/// rolling, the landing axle's own (an airborne wheel spins at its axle's
/// ground speed). False if no case is consistent (y unchanged).
bool RigidRun::LandFrictional(double t, StateVector& y, int wheel, const Phase& all, int rolling, EventKind kind,
                              double e_before) {
  const Phase before = state_.mode.phase;
  const BothWheels wb = ComputeWheels(model_, state_.mode.pivot, y.data());
  const int rim_wheel = rolling >= 0 ? rolling : wheel;
  // With robot.traction = "slip" the rims turn at the speed servo's reference.
  const double rim = model_.tyre_slip           ? RimSpeedNow(state_, profile_, t)
                     : rim_wheel == kRearWheel  ? wb.rear.vx
                                                : wb.front.vx;
  const FrictionalLanding fl =
      SolveFrictionalLanding(model_, all, state_.mode.pivot, y, rim, sc_.simulation.zeno_velocity_mps);
  if (!fl.consistent) return false;
  if (fl.zeno_closed) {
    result_.AddWarning(WarningKind::kZenoStop, t,
                       fmt::format("a landing would throw the other wheel up slower than "
                                   "simulation.zeno_velocity = {} m/s: both contacts closed",
                                   sc_.simulation.zeno_velocity_mps));
  }
  y = fl.y;
  // The sets are judged with the tyres' slip as it was (SettleTyreSlip
  // corrects it from the speeds at the restart): SolveFrictionalLanding's
  // closed set says which contacts are closed, not how the drive acts.
  Phase closed = fl.closed;
  closed.slip = before.slip;
  SelectConsistentMode(y, closed, -1, true);
  PlaceReleasedWheel(y, wheel, all);
  const double e_after = MechanicalEnergy(model_, state_.mode.pivot, y.data());
  y[kIdriveWork] += fl.drive_work_j;
  state_.impact_loss += e_before + fl.drive_work_j - e_after;
  log_.Event(t, kind, SideOf(wheel), before, state_.mode.phase, e_before + fl.drive_work_j - e_after);
  return true;
}

void RigidRun::PlaceReleasedWheel(StateVector& y, int wheel, const Phase& landing) {
  if (SurfaceOf(state_.mode.phase, wheel) != Surface::kNone) return;  // kept: SetMode placed it
  const Surface s = SurfaceOf(landing, wheel);
  const Pivot pivot = state_.mode.pivot;
  const std::array<double, 4> qd{y[4], y[5], y[6], y[7]};
  if (s == Surface::kCorner || s == Surface::kFace) {
    ProjectOntoStepContact(model_, landing, pivot, y.data());
  } else if (s == Surface::kGround || s == Surface::kTop) {
    const BothWheels wh = ComputeWheels(model_, pivot, y.data());
    const double z = wheel == kRearWheel ? wh.rear.z : wh.front.z;
    const double dz = model_.wheel_radius + (s == Surface::kTop ? model_.step.height_m : 0.0) - z;
    const bool is_pivot = (wheel == kRearWheel) == (pivot == Pivot::kRear);
    if (is_pivot || state_.mode.phase.ContactCount() == 0) {
      y[kIz] += dz;  // the body moved up with it (nothing else touches)
    } else {
      // The pivot stands: the body turns about it, d(lo sin theta) = dz.
      y[kItheta] += dz / (model_.OtherOffset(pivot) * std::cos(y[kItheta]));
    }
  }
  std::copy(qd.begin(), qd.end(), y.begin() + 4);
}

bool RigidRun::Lift(double t, StateVector& y, int wheel) {
  const Phase before = state_.mode.phase;
  Phase candidate = before;
  candidate.skid = Skid::kNone;
  SelectConsistentMode(y, candidate, wheel, true);
  const EventKind kind = state_.mode.phase.skid != Skid::kNone ? EventKind::kSkidStart : EventKind::kLiftoff;
  log_.Event(t, kind, SideOf(wheel), before, state_.mode.phase);
  return !(state_.mode.phase == before);
}

// ---- the resets of the guard table -----------------------------------------

ResetResult RecordOnly(ResetScope&, double, StateVector&, int) { return ResetResult::kPass; }

ResetResult RecordClearance(ResetScope& s, double, StateVector& y, int w) {
  const BothWheels wh = ComputeWheels(s.model, s.state.mode.pivot, y.data());
  const WheelKinematics& k = w == kRearWheel ? wh.rear : wh.front;
  s.state.tracker.Clearance(w, s.model.step.Clearance(k.x, k.z));
  return ResetResult::kPass;
}

ResetResult CrossRiser(ResetScope& s, double t, StateVector& y, int w) {
  if (RecordClearance(s, t, y, w) != ResetResult::kPass) return ResetResult::kHandled;
  const Phase& ph = s.state.mode.phase;
  s.log.Event(t, EventKind::kOverRiser, SideOf(w), ph, ph);
  return ResetResult::kPass;
}

namespace {
/// A terminal event in the current phase: logged, and the run ends with `outcome`.
ResetResult EndRun(ResetScope& s, double t, EventKind kind, Side side, Outcome outcome, const std::string& message) {
  const Phase& ph = s.state.mode.phase;
  s.log.Event(t, kind, side, ph, ph);
  s.log.Terminate(outcome, message);
  return ResetResult::kHandled;
}
}  // namespace

ResetResult TipOver(ResetScope& s, double t, StateVector&, int) {
  return EndRun(s, t, EventKind::kTipLimit, Side::kNone, Outcome::kFlippedBackward,
                fmt::format("theta reached the tip limit {:.1f} deg", s.options.tip_limit_rad * kDeg));
}

ResetResult NoseOver(ResetScope& s, double t, StateVector&, int) {
  return EndRun(s, t, EventKind::kNoseLimit, Side::kNone, Outcome::kFlippedForward,
                fmt::format("-theta reached the nose limit {:.1f} deg", s.options.nose_limit_rad * kDeg));
}

/// A wheel meets the step block: beyond the riser line it lands on the top;
/// before it, with its centre above the corner, it lands on the corner; below
/// it, it meets the riser face (docs/model.md, section 9).
ResetResult RigidRun::MeetStep(double t, StateVector& y, int w) {
  const BothWheels wh = ComputeWheels(model_, state_.mode.pivot, y.data());
  const WheelKinematics& k = w == kRearWheel ? wh.rear : wh.front;
  const StepGeometry& step = model_.step;
  if (k.x >= step.riser_x_m) {
    return Land(t, y, w, Surface::kTop, EventKind::kLandingTop) ? ResetResult::kHandledRestart
                                                                : ResetResult::kHandled;
  }
  const Surface s = k.z > step.height_m ? Surface::kCorner : Surface::kFace;
  const Phase& now = state_.mode.phase;
  // A wheel on the ground that rolls into the riser and is not sent up the
  // face is wedged in the step's foot (entry (a), rigid_foot_resets.cpp).
  const bool into_foot = s == Surface::kFace && SurfaceOf(now, w) == Surface::kGround && now.StepContactWheel() < 0;
  if (now.FootWheel() < 0 && LandOnStepReset(t, y, w, s)) return ResetResult::kHandledRestart;
  if (into_foot) {
    state_.tracker.Clearance(w, step.TouchMargin(k.x, k.z, k.vx, k.vz));
    const int rolling = RollingDrivenWheel(model_, now);
    const double rim = state_.held            ? 0.0
                       : model_.tyre_slip     ? RimSpeedNow(state_, profile_, t)
                       : rolling == kRearWheel ? wh.rear.vx
                       : rolling == kFrontWheel ? wh.front.vx
                                               : 0.0;
    if (LandInFoot(t, y, w, Surface::kFoot, rim, EventKind::kWedged)) return ResetResult::kHandledRestart;
  }
  // Stopped by the face: the robot, standing or pivoting on its other wheel,
  // cannot move on. Its clearance is the touch margin (StepGeometry::
  // TouchMargin), the same function as for a landing on the corner or the
  // face, so the margin is continuous across both borders.
  const Phase& ph = state_.mode.phase;
  log_.Event(t, EventKind::kBlocked, SideOf(w), ph, ph);
  state_.tracker.Clearance(w, step.TouchMargin(k.x, k.z, k.vx, k.vz));
  log_.Terminate(w == kRearWheel ? Outcome::kRearBlocked : Outcome::kFrontBlocked,
                 fmt::format("{} wheel met the step's {} at x = {:.4f} m, {:.1f} mm below the corner", WheelName(w),
                             s == Surface::kCorner ? "corner" : "riser", k.x, 1e3 * (step.height_m - k.z)));
  return ResetResult::kHandled;
}

ResetResult RigidRun::LandOnGround(double t, StateVector& y, int w) {
  // Coming down against the riser face: into the step's foot (rigid_foot_resets.cpp).
  if (const BothWheels wh = ComputeWheels(model_, state_.mode.pivot, y.data());
      model_.step.HasStep() && state_.mode.phase.StepContactWheel() < 0) {
    const WheelKinematics& k = w == kRearWheel ? wh.rear : wh.front;
    const double face_gap = model_.step.riser_x_m - k.x - model_.wheel_radius;
    if (k.x < model_.step.riser_x_m && face_gap < 1e-6 &&
        LandInFoot(t, y, w, Surface::kFoot, StepWheelRimSpeed(t, y), EventKind::kWedged))
      return ResetResult::kHandledRestart;
  }
  if (w == kRearWheel && state_.mode.phase.front == Surface::kTop && state_.rear_rose_above_top) {
    // The pop-up lifted the rear wheel clear of the step height and it
    // dropped back below it: the attempt is over.
    Land(t, y, w, Surface::kGround, EventKind::kLandingGround);
    log_.Terminate(Outcome::kFellBack, "the rear wheels rose above the step top but dropped back to the ground");
    return ResetResult::kHandled;
  }
  return Land(t, y, w, Surface::kGround, EventKind::kLandingGround) ? ResetResult::kHandledRestart
                                                                    : ResetResult::kHandled;
}

ResetResult RollOffEdge(ResetScope& s, double t, StateVector&, int w) {
  return EndRun(s, t, EventKind::kOffEdge, SideOf(w), Outcome::kFellBack,
                fmt::format("the {} wheel rolled back off the step's edge", WheelName(w)));
}

ResetResult RigidRun::BrakeHold(double t, StateVector& y, int) {
  state_.held = true;
  y[kIxDot] = 0.0;
  const Phase& ph = state_.mode.phase;
  log_.Event(t, EventKind::kBrakeHold, Side::kNone, ph, ph);
  // Standing on both wheels with no forward drive left in the profile: it
  // will not move again.
  if (ph.ContactCount() == 2 && !state_.top_time && !DriveAheadAfter(t)) {
    log_.Terminate(Outcome::kStalled,
                   "braking stopped the robot before it climbed, and the profile never drives again");
    return ResetResult::kHandled;
  }
  return ResetResult::kHandledRestart;
}

ResetResult RigidRun::HitStop(double t, StateVector& y, int stop) {
  const bool rear_stop = stop == kRearWheel;
  const Phase before = state_.mode.phase;
  const double e_before = MechanicalEnergy(model_, state_.mode.pivot, y.data());
  const double speed = std::abs(y[kIdeltaDot]);
  Phase p = before;
  p.slider = rear_stop ? SliderState::kAtRearStop : SliderState::kAtFrontStop;
  const ImpactSolution imp = StopImpact(model_, p, state_.mode.pivot, y, StepRimSpeed(state_.t));
  double drive_work = 0.0;
  if (imp.ok) {
    const double e = sc_.slider.stop_restitution;
    const Eigen::Vector4d before_qd(y[4], y[5], y[6], y[7]);
    for (int i = 0; i < 4; ++i) y[4 + i] += (1.0 + e) * (imp.qd_after(i) - y[4 + i]);
    // With restitution the impulses scale by (1 + e); work = impulse times
    // the mean velocity along it.
    const Eigen::Vector4d after_qd(y[4], y[5], y[6], y[7]);
    drive_work = (1.0 + e) * imp.drive_impulse * imp.drive_direction.dot(0.5 * (before_qd + after_qd));
  }
  const double overtravel = sc_.slider.stiffness_npm > 0
                                ? speed * std::sqrt(sc_.slider.mass_kg / sc_.slider.stiffness_npm)
                                : speed * 1.0;
  state_.tracker.Travel(-overtravel);
  if (sc_.slider.stop_restitution > 0.0 && std::abs(y[kIdeltaDot]) > 1e-9) {
    state_.mode.phase.slider = SliderState::kFree;
    SettleRail(t, y);  // it bounces off the stop: sliding away from it
  } else {
    SelectConsistentMode(y, p, -1, true);
  }
  const double e_after = MechanicalEnergy(model_, state_.mode.pivot, y.data());
  y[kIdriveWork] += drive_work;
  state_.impact_loss += e_before + drive_work - e_after;
  log_.Event(t, EventKind::kStopImpact, rear_stop ? Side::kRear : Side::kFront, before, state_.mode.phase,
           e_before + drive_work - e_after);
  return ResetResult::kHandledRestart;
}

/// A load reaches zero: lift-off; in that wheel's skid, the skid ends.
ResetResult RigidRun::LoadZero(double t, StateVector& y, int w) {
  const Phase before = state_.mode.phase;
  if (before.skid != Skid::kNone && (w == kRearWheel) == (before.skid == Skid::kRear)) {
    Phase p = before;
    p.skid = Skid::kNone;
    SetMode(y, Mode{p, PivotFor(p, state_.mode.pivot)});
    log_.Event(t, EventKind::kSkidEnd, SideOf(w), before, state_.mode.phase);
    return ResetResult::kHandledRestart;
  }
  return Lift(t, y, w) ? ResetResult::kHandledRestart : ResetResult::kHandled;
}

ResetResult RigidRun::SkidLift(double t, StateVector& y, int) {
  const Phase before = state_.mode.phase;
  const int w = before.skid == Skid::kRear ? kRearWheel : kFrontWheel;
  Phase p = before;
  p.skid = Skid::kNone;
  SurfaceOf(p, w) = Surface::kNone;
  SetMode(y, Mode{p, PivotFor(p, state_.mode.pivot)});
  log_.Event(t, EventKind::kLiftoff, SideOf(w), before, state_.mode.phase);
  return ResetResult::kHandledRestart;
}

ResetResult RigidRun::ReleaseStop(double t, StateVector& y, int) {
  const Phase before = state_.mode.phase;
  Phase p = before;
  p.slider = SliderState::kFree;
  SetMode(y, Mode{p, state_.mode.pivot});
  log_.Event(t, EventKind::kSliderRelease, Side::kNone, before, state_.mode.phase);
  return ResetResult::kHandledRestart;
}

}  // namespace stepsynth
