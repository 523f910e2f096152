#include "core/sim/rigid_guards.hpp"

#include <algorithm>
#include <cmath>

#include "core/model/compliant_corner.hpp"
#include "core/model/drivetrain.hpp"
#include "core/model/tyre_slip.hpp"
#include "core/sim/rigid_run.hpp"
#include "core/sim/trigger_guards.hpp"

namespace stepsynth {
namespace {

using G = GuardId;
constexpr double kOff = kInactiveGuard;
constexpr double kTouchSlack_m = 1e-9;  ///< m, see Ground and StepContact

GuardDirection Decreasing(const Mode&) { return GuardDirection::kFalling; }
GuardDirection Increasing(const Mode&) { return GuardDirection::kRising; }
GuardDirection Both(const Mode&) { return GuardDirection::kBoth; }
/// A load guard: lift-off when the load falls to zero; in that wheel's skid,
/// the end of the skid when the driven-phase load rises back to zero.
GuardDirection LoadDirection(const Mode& m, Skid own) {
  return m.phase.skid == own ? GuardDirection::kRising : GuardDirection::kFalling;
}
GuardDirection RearLoadDirection(const Mode& m) { return LoadDirection(m, Skid::kRear); }
GuardDirection FrontLoadDirection(const Mode& m) { return LoadDirection(m, Skid::kFront); }

Skid SkidOf(int w) { return w == kRearWheel ? Skid::kRear : Skid::kFront; }
double LoadOf(const Dynamics& d, int w) { return w == kRearWheel ? d.rear_load : d.front_load; }

// ---- values: each is evaluated only where its entry's `applies` holds --------
// (GuardValue; the run's active list), so none tests the mode again. What a
// value still tests depends on t or y (a wheel before the riser, a braking
// a(t)) or on whether the context carries a contact solve.
double Load(const GuardContext& c, int w) {
  if (c.state.mode.phase.skid == SkidOf(w)) return LoadOf(c.driven, w);
  return c.has_dynamics ? LoadOf(c.dynamics, w) : kOff;
}
double SkidLift(const GuardContext& c, int) {
  return c.state.mode.phase.skid == Skid::kRear ? c.lifted.rear_vertical_accel : c.lifted.front_vertical_accel;
}
double StopRelease(const GuardContext& c, int) {
  return c.state.mode.phase.slider == SliderState::kAtRearStop ? -c.dynamics.stop_force : c.dynamics.stop_force;
}
double RearStopHit(const GuardContext& c, int) { return c.model.delta_rear_stop - c.y[kIdelta]; }
double FrontStopHit(const GuardContext& c, int) { return c.y[kIdelta] - c.model.delta_front_stop; }
double DeltaRate(const GuardContext& c, int) { return c.y[kIdeltaDot]; }
double ThetaRate(const GuardContext& c, int) { return c.y[kIthetaDot]; }
double Ground(const GuardContext& c, int w) {
  // The slack, as for StepContact: a wheel that an impact throws up starts
  // at ground height, with a clearance from the pivot change that round-off
  // can leave on the landing side (-7e-18 m); with the slack the guard starts
  // positive, so a hop inside one Runge-Kutta step still changes its sign
  // (test RigidGuards.TheRearWheelsHopAfterTheFrontLandsOnTheCornerIsSeenByEveryIntegrator).
  // It lands after 1 nm of penetration, and SetMode puts it back on the ground.
  return c.Wheel(w).z - c.model.wheel_radius + kTouchSlack_m;
}
double StepContact(const GuardContext& c, int w) {
  // The slack: a wheel that has just left the step's corner or face starts
  // this guard at exactly 0, and CVODE deactivates a guard that is 0 at a
  // restart until it moves away from 0, so a wheel moving back into the
  // block from there gave no sign change and passed through the riser
  // unseen. With the slack it meets the step after 1 nm of penetration.
  const WheelKinematics& k = c.Wheel(w);
  return c.model.step.GapToStep(k.x, k.z) + kTouchSlack_m;
}
/// The ON_CORNER guards: the wheel on the step (the table's `wheel` is unused).
template <CornerGuard G>
double StepGuard(const GuardContext& c, int) { return c.step.value[G]; }
template <CornerGuard G>
GuardDirection StepDirection(const Mode&) { return DirectionOfSign(CornerGuardValues::kDirection[G]); }
double Edge(const GuardContext& c, int w) { return c.Wheel(w).x - c.model.step.riser_x_m; }
bool BeforeRiser(const GuardContext& c, int w) { return c.Wheel(w).x < c.model.step.riser_x_m; }
/// The clearance's rate, whose increasing zero is an exact clearance minimum.
/// Off for a wheel on the corner (HasStepAndNotOnCorner): its centre is held
/// at distance r from the corner, so its clearance is 0 throughout and the
/// rate is round-off noise around 0, which the root finder takes for minima;
/// two exact zeros in a row stop CVODE ("cvRcheck2: Root found at and very
/// near t", CV_ILL_INPUT). The contact's clearance is recorded at its landing
/// and at every step.
double ClearanceMin(const GuardContext& c, int w) {
  const WheelKinematics& k = c.Wheel(w);
  return BeforeRiser(c, w) ? c.model.step.ClearanceRate(k.x, k.z, k.vx, k.vz) : kOff;
}
double Cross(const GuardContext& c, int w) {
  return BeforeRiser(c, w) ? c.Wheel(w).x - c.model.step.riser_x_m : kOff;
}
double Tip(const GuardContext& c, int) { return c.options.tip_limit_rad - c.y[kItheta]; }
double Nose(const GuardContext& c, int) { return c.options.nose_limit_rad + c.y[kItheta]; }
/// A brake stops the driven axle but does not drive it backwards.
double Stall(const GuardContext& c, int) { return c.accel < 0.0 ? c.y[kIxDot] : kOff; }

/// Tyre slip (core/model/tyre_slip.hpp): while rolling, the friction left at the
/// driven tyres; while slipping, the slip velocity (axle minus rims), whose
/// zero is approached from above in a forward slip and from below in a
/// backward one.
double TyreSlipStart(const GuardContext& c, int) {
  return c.has_dynamics ? TractionReserve(c.model, c.state.mode.phase, c.dynamics) : kOff;
}
double TyreSlipEnd(const GuardContext& c, int) {
  return DrivenAxleSpeed(c.model, c.state.mode.phase, c.state.mode.pivot, c.y) - c.slip_rim_speed;
}
GuardDirection TyreSlipEndDirection(const Mode& m) {
  return m.phase.slip == Slip::kBackward ? GuardDirection::kRising : GuardDirection::kFalling;
}
/// Exact Coulomb rail friction: while the slider slides (the friction's sign
/// held by the mode), its speed, whose zero is approached from above in a
/// forward slide; while it is stuck, the friction left, mu |N| - |holding force|.
GuardDirection RailReversalDirection(const Mode& m) {
  return m.phase.rail == RailSlide::kBackward ? GuardDirection::kRising : GuardDirection::kFalling;
}
double RailBreakaway(const GuardContext& c, int) {
  if (!c.has_dynamics) return kOff;
  return c.model.rail_friction * std::abs(c.dynamics.rail_normal) - std::abs(c.dynamics.stop_force);
}
/// The drive's progress (armed, the current phase's trigger kind) changes
/// inside a reset that need not restart the integrator, so its conditions
/// stay in the value and the guard applies always.
double DriveTrigger(const GuardContext& c, int) {
  return TriggerValue(c.model, c.state.drive, c.state.mode.pivot, c.y, kOff);
}

/// The motors' torque limit (core/model/drivetrain.hpp): prescribed, the
/// headroom of the torque the profile takes; saturated, the headroom of the
/// profile's need (the phase prescribed again) on the saturated side, which
/// rises through 0 when the profile is achievable again.
double MotorSaturate(const GuardContext& c, int) {
  if (!c.has_dynamics) return kOff;
  const TorqueWindow w = MotorWindow(c.model, c.state.mode.phase, c.state.mode.pivot, c.y);
  return TorqueHeadroom(w, DriveTorque(c.model, c.dynamics));
}
double MotorUnsaturate(const GuardContext& c, int) {
  if (!c.has_dynamics) return kOff;
  const TorqueWindow w = MotorWindow(c.model, c.state.mode.phase, c.state.mode.pivot, c.y);
  const double need = DriveTorque(c.model, c.unsaturated);
  return c.state.mode.phase.saturation == Saturation::kForward ? w.forward_nm - need : need - w.backward_nm;
}

/// The compliant tyre on the corner (core/model/compliant_corner.hpp): the
/// table's `wheel` is unused, the phase names the wheel.
double CompliantRelease(const GuardContext& c, int) {
  return CompliantRelease(c.model, c.state.mode.pivot, c.state.mode.phase.CompliantWheel(), c.y);
}
double CompliantRollOver(const GuardContext& c, int) {
  return CompliantRollOver(c.model, c.state.mode.pivot, c.state.mode.phase.CompliantWheel(), c.y);
}
double CompliantBelowTop(const GuardContext& c, int) {
  return CompliantBelowTop(c.model, c.state.mode.pivot, c.state.mode.phase.CompliantWheel(), c.y);
}

// ---- applies: the mode condition of each guard ------------------------------
// A function of the model, the mode and the hold (never of t, y or the drive's
// progress): the run lists the guards that apply once per mode and hold
// (ActiveGuardsFor).
using ModelRef = const RigidModel&;
using ModeRef = const Mode&;
bool Always(ModelRef, ModeRef, bool, int) { return true; }
bool HasStepAndNotOnCorner(ModelRef m, ModeRef md, bool, int w) {
  // Nor wedged in the step's foot: there its clearance is fixed too.
  const Surface f = SurfaceOf(md.phase, w);
  return m.step.HasStep() && f != Surface::kCorner && f != Surface::kFoot;
}
bool HasStepBlock(ModelRef m, ModeRef, bool, int) { return m.step.HasStep(); }
bool OffTheStep(ModelRef m, ModeRef md, bool, int w) {
  const Surface f = SurfaceOf(md.phase, w);
  // A tyre on the corner under its compliant force is already in the step
  // (its own guards, below, end that contact).
  return m.step.HasStep() && f != Surface::kTop && f != Surface::kCorner && f != Surface::kFace &&
         f != Surface::kFoot && md.phase.CompliantWheel() != w;
}
bool CompliantOnCorner(ModelRef, ModeRef md, bool, int) { return md.phase.CompliantWheel() >= 0; }
bool Airborne(ModelRef, ModeRef md, bool, int w) { return SurfaceOf(md.phase, w) == Surface::kNone; }
bool OnTop(ModelRef m, ModeRef md, bool, int w) {
  return m.step.HasStep() && SurfaceOf(md.phase, w) == Surface::kTop;
}
bool Rolling(ModelRef m, ModeRef md, bool held, int) { return !held && RollingDrivenWheel(m, md.phase) >= 0; }
bool SliderIsFree(ModelRef, ModeRef md, bool, int) { return md.phase.slider == SliderState::kFree; }
/// A wheel wedged in the step's foot has two loads, each with its own guard.
bool Loaded(ModelRef, ModeRef md, bool, int w) {
  const Surface f = SurfaceOf(md.phase, w);
  return md.phase.skid == SkidOf(w) || (f != Surface::kNone && f != Surface::kFoot);
}
bool Skidding(ModelRef, ModeRef md, bool, int) { return md.phase.skid != Skid::kNone; }
bool AtAStop(ModelRef, ModeRef md, bool, int) {
  return md.phase.slider == SliderState::kAtRearStop || md.phase.slider == SliderState::kAtFrontStop;
}
bool NotBothDown(ModelRef, ModeRef md, bool, int) { return md.phase.ContactCount() < 2; }
bool OnTheStep(ModelRef, ModeRef md, bool, int) { return md.phase.StepContactWheel() >= 0; }
bool InTheFoot(ModelRef, ModeRef md, bool, int) { return md.phase.FootWheel() >= 0; }
bool OnTheFace(ModelRef, ModeRef md, bool, int) {
  return md.phase.rear == Surface::kFace || md.phase.front == Surface::kFace;
}
/// MakeGuardContext solves the dynamics in these modes (has_dynamics).
bool SolvesDynamics(const Phase& ph) {
  return ph.StepContactWheel() >= 0 || ph.ContactCount() > 0 || ph.slider != SliderState::kFree;
}
bool MaySlip(ModelRef m, ModeRef md, bool held, int) {
  const Phase& ph = md.phase;
  return ph.slip == Slip::kNone && !held && SolvesDynamics(ph) && TyreSlipApplies(m, ph);
}
bool Slipping(ModelRef m, ModeRef md, bool, int) {
  return md.phase.slip != Slip::kNone && TyreSlipApplies(m, md.phase);
}
bool RailSliding(ModelRef, ModeRef md, bool, int) {
  return md.phase.slider == SliderState::kFree && md.phase.rail != RailSlide::kSmoothed;
}
bool RailStuck(ModelRef, ModeRef md, bool, int) { return md.phase.slider == SliderState::kStuck; }
/// The brake hold is not the motor: while it holds, no motor limit applies.
bool MaySaturate(ModelRef m, ModeRef md, bool held, int) {
  return !held && md.phase.saturation == Saturation::kNone && SaturationApplies(m, md.phase);
}
bool MotorSaturated(ModelRef m, ModeRef md, bool held, int) {
  return !held && md.phase.saturation != Saturation::kNone && SaturationApplies(m, md.phase);
}

using R = RigidRun;
constexpr int kNoWheel = -1;
constexpr bool kNeedsDynamics = true;  ///< GuardSpec::needs_dynamics
const std::array<GuardSpec, kGuardCount> kTable = {{
    {G::kRearClearanceMin, "rear_clearance_min", kRearWheel, 0, Increasing, ClearanceMin,
     &R::Free<RecordClearance>, HasStepAndNotOnCorner},
    {G::kRearCross, "rear_cross", kRearWheel, 1, Increasing, Cross, &R::Free<CrossRiser>, HasStepBlock},
    {G::kFrontClearanceMin, "front_clearance_min", kFrontWheel, 2, Increasing, ClearanceMin,
     &R::Free<RecordClearance>, HasStepAndNotOnCorner},
    {G::kFrontCross, "front_cross", kFrontWheel, 3, Increasing, Cross, &R::Free<CrossRiser>, HasStepBlock},
    {G::kTip, "tip", kNoWheel, 4, Decreasing, Tip, &R::Free<TipOver>, Always},
    {G::kNose, "nose", kNoWheel, 5, Decreasing, Nose, &R::Free<NoseOver>, Always},
    {G::kRearStep, "rear_step", kRearWheel, 6, Decreasing, StepContact, &R::MeetStep, OffTheStep},
    {G::kFrontStep, "front_step", kFrontWheel, 7, Decreasing, StepContact, &R::MeetStep, OffTheStep},
    {G::kRearGround, "rear_ground", kRearWheel, 8, Decreasing, Ground, &R::LandOnGround, Airborne},
    {G::kFrontGround, "front_ground", kFrontWheel, 9, Decreasing, Ground, &R::LandOnGround, Airborne},
    {G::kRearEdge, "rear_edge", kRearWheel, 10, Decreasing, Edge, &R::Free<RollOffEdge>, OnTop},
    {G::kFrontEdge, "front_edge", kFrontWheel, 11, Decreasing, Edge, &R::Free<RollOffEdge>, OnTop},
    {G::kStall, "stall", kNoWheel, 12, Decreasing, Stall, &R::BrakeHold, Rolling},
    {G::kRearStopHit, "rear_stop_hit", kRearWheel, 13, Decreasing, RearStopHit, &R::HitStop, SliderIsFree},
    {G::kFrontStopHit, "front_stop_hit", kFrontWheel, 14, Decreasing, FrontStopHit, &R::HitStop, SliderIsFree},
    {G::kRearLoad, "rear_load", kRearWheel, 15, RearLoadDirection, Load, &R::LoadZero, Loaded, kNeedsDynamics},
    {G::kFrontLoad, "front_load", kFrontWheel, 16, FrontLoadDirection, Load, &R::LoadZero, Loaded, kNeedsDynamics},
    {G::kSkidLift, "skid_lift", kNoWheel, 17, Increasing, SkidLift, &R::SkidLift, Skidding, kNeedsDynamics},
    {G::kStopRelease, "stop_release", kNoWheel, 18, Decreasing, StopRelease, &R::ReleaseStop, AtAStop, kNeedsDynamics},
    {G::kThetaExtremum, "theta_extremum", kNoWheel, 19, Both, ThetaRate, &R::Free<RecordOnly>, NotBothDown},
    {G::kDeltaExtremum, "delta_extremum", kNoWheel, 20, Both, DeltaRate, &R::Free<RecordOnly>, SliderIsFree},
    {G::kStepRollOver, "step_roll_over", kNoWheel, 21, StepDirection<kCornerRollOver>,
     StepGuard<kCornerRollOver>, &R::RollOverStep, OnTheStep, kNeedsDynamics},
    {G::kStepArcStop, "step_arc_stop", kNoWheel, 22, StepDirection<kCornerArcStop>, StepGuard<kCornerArcStop>,
     &R::Free<StopOnStep>, OnTheStep, kNeedsDynamics},
    {G::kStepBelowTop, "step_below_top", kNoWheel, 23, StepDirection<kCornerBelowTop>,
     StepGuard<kCornerBelowTop>, &R::Free<StopOnStep>, OnTheStep, kNeedsDynamics},
    {G::kStepSlideStart, "step_slide_start", kNoWheel, 24, StepDirection<kCornerSlideStart>,
     StepGuard<kCornerSlideStart>, &R::StartStepSlide, OnTheStep, kNeedsDynamics},
    {G::kStepSlipEnd, "step_slip_end", kNoWheel, 25, StepDirection<kCornerSlipEnd>, StepGuard<kCornerSlipEnd>,
     &R::EndStepSlide, OnTheStep, kNeedsDynamics},
    {G::kTyreSlipStart, "tyre_slip_start", kNoWheel, 26, Decreasing, TyreSlipStart, &R::StartTyreSlip, MaySlip,
     kNeedsDynamics},
    {G::kTyreSlipEnd, "tyre_slip_end", kNoWheel, 27, TyreSlipEndDirection, TyreSlipEnd, &R::EndTyreSlip, Slipping},
    // After delta_extremum, which records the peak at the same root.
    {G::kRailReversal, "rail_reversal", kNoWheel, 28, RailReversalDirection, DeltaRate,
     &R::ReverseRail, RailSliding},
    {G::kRailBreakaway, "rail_breakaway", kNoWheel, 29, Decreasing, RailBreakaway, &R::BreakAwayRail, RailStuck,
     kNeedsDynamics},
    // Last: a landing at the same instant is reset first; the trigger then fires at the restart.
    {G::kDriveTrigger, "drive_trigger", kNoWheel, 90, Increasing, DriveTrigger, &R::Free<FireTrigger>, Always},
    // The wheel wedged in the step's foot (core/model/foot_contact.hpp, rigid_foot_resets.cpp).
    {G::kFootGroundLift, "foot_ground_lift", kNoWheel, 30, StepDirection<kFootGroundLift>,
     StepGuard<kFootGroundLift>, &R::LiftOutOfFoot, InTheFoot, kNeedsDynamics},
    {G::kFootFaceRelease, "foot_face_release", kNoWheel, 31, StepDirection<kFootFaceRelease>,
     StepGuard<kFootFaceRelease>, &R::LeaveFace, InTheFoot, kNeedsDynamics},
    {G::kFootRimReversal, "foot_rim_reversal", kNoWheel, 32, StepDirection<kFootRimReversal>,
     StepGuard<kFootRimReversal>, &R::ReverseFootRims, InTheFoot, kNeedsDynamics},
    {G::kFaceDescent, "face_descent", kNoWheel, 33, StepDirection<kFaceDescent>, StepGuard<kFaceDescent>,
     &R::DescendIntoFoot, OnTheFace, kNeedsDynamics},
    // The drivetrain's motor limit (core/model/drivetrain.hpp, rigid_motor_resets.cpp).
    {G::kMotorSaturate, "motor_saturate", kNoWheel, 34, Decreasing, MotorSaturate, &R::SaturateMotors,
     MaySaturate, kNeedsDynamics},
    {G::kMotorUnsaturate, "motor_unsaturate", kNoWheel, 35, Increasing, MotorUnsaturate, &R::UnsaturateMotors,
     MotorSaturated, kNeedsDynamics},
    // The compliant tyre on the corner (core/model/compliant_corner.hpp, rigid_compliant_resets.cpp).
    {G::kCompliantRelease, "compliant_release", kNoWheel, 36, Increasing, CompliantRelease,
     &R::ReleaseCompliantCorner, CompliantOnCorner},
    {G::kCompliantRollOver, "compliant_roll_over", kNoWheel, 37, Increasing, CompliantRollOver,
     &R::CompliantOntoTop, CompliantOnCorner},
    {G::kCompliantBelowTop, "compliant_below_top", kNoWheel, 38, Decreasing, CompliantBelowTop,
     &R::CompliantOntoFace, CompliantOnCorner},
}};

}  // namespace

const std::array<GuardSpec, kGuardCount>& RigidGuardTable() { return kTable; }

double GuardValue(const GuardSpec& spec, const GuardContext& c) {
  return spec.applies(c.model, c.state.mode, c.state.held, spec.wheel) ? spec.value(c, spec.wheel) : kOff;
}

ActiveGuards ActiveGuardsFor(const RigidModel& model, const SimState& state) {
  ActiveGuards a;
  for (const GuardSpec& spec : kTable)
    if (spec.applies(model, state.mode, state.held, spec.wheel)) a.index[a.count++] = static_cast<int>(spec.id);
  return a;
}

GuardContext MakeStateGuardContext(const RigidModel& model, const SimulationOptions& options,
                                   const SimState& state, double t, const double* y, double accel) {
  return GuardContext{model, options, state, t, y, accel, ComputeWheels(model, state.mode.pivot, y), {}, {}, {},
                      false, {}, 0.0, {}};
}

GuardContext MakeGuardContext(const RigidModel& model, const SimulationOptions& options,
                              const SimState& state, double t, const double* y, double accel,
                              double step_rim_speed, DynamicsCache* cache, double servo_ref_mps) {
  GuardContext c = MakeStateGuardContext(model, options, state, t, y, accel);
  const Phase& ph = state.mode.phase;
  if (ph.StepContactWheel() >= 0) {
    // One multiplier solve gives the dynamics and the ON_CORNER guards.
    const StepContactDynamics sd =
        SolveStepContactDynamics(model, ph, state.mode.pivot, accel, y, StepContactOptionsFor(model));
    c.dynamics = AsDynamics(sd);
    c.has_dynamics = true;
    c.step = EvaluateCornerGuards(model, ph, state.mode.pivot, y, sd, step_rim_speed, model.tire_friction);
  } else if (ph.ContactCount() > 0 || ph.slider != SliderState::kFree) {
    c.dynamics = cache ? cache->Solve(model, ph, state.mode.pivot, accel, y, servo_ref_mps)
                       : SolveDynamics(model, ph, state.mode.pivot, accel, y, servo_ref_mps);
    c.has_dynamics = true;
  }
  if (ph.saturation != Saturation::kNone && ph.StepContactWheel() < 0) {
    Phase prescribed = ph;
    prescribed.saturation = Saturation::kNone;
    c.unsaturated = SolveDynamics(model, prescribed, state.mode.pivot, accel, y);
  }
  if (ph.skid != Skid::kNone) {
    const int w = ph.skid == Skid::kRear ? kRearWheel : kFrontWheel;
    Phase driven = ph;
    driven.skid = Skid::kNone;
    c.driven = SolveDynamics(model, driven, state.mode.pivot, accel, y, servo_ref_mps);
    Phase lifted = driven;
    SurfaceOf(lifted, w) = Surface::kNone;
    StateVector yl;
    std::copy(y, y + kStateSize, yl.begin());
    const Pivot pl = PivotFor(lifted, state.mode.pivot);
    ChangePivot(model, state.mode.pivot, pl, yl.data());
    c.lifted = SolveDynamics(model, lifted, pl, accel, yl.data(), servo_ref_mps);
  }
  return c;
}

}  // namespace stepsynth
