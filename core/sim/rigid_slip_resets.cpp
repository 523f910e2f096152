// The tyre-slip entries of the rigid model's guard table (robot.traction =
// "slip", core/model/tyre_slip.hpp, docs/model.md section 3): the driven tyres on
// the ground or the top start to slide when the profile needs more than
// mu N, and roll again when the axle's speed meets the rims'; so too while
// the other wheel is on the step's corner or face. The rims turn at the speed
// servo's reference (RimSpeedNow), a driven wheel on the corner or face
// included (its slide, CornerSlip, is measured against the same rims); after
// every other reset and at every restart the slip state is settled against
// it (an impact or a flight changes the axle's speed, not the rims').
#include <cmath>

#include "core/sim/rigid_run.hpp"
#include "core/model/corner_phase.hpp"
#include "core/model/tyre_slip.hpp"

namespace stepsynth {
namespace {
/// A slip velocity below this (m/s) is no slip: the integration error of a
/// rolling axle against its rims' analytic speed, or round-off of a sticking impact.
constexpr double kSlipVelocityTolerance = 1e-6;
/// The side of the driven wheel an event names (the rear first, as DrivenAxleSpeed).
Side DrivenSide(const RigidModel& model, const Phase& phase) {
  if (phase.StepContactWheel() >= 0 && FlatDrivenWheel(model, phase) >= 0)
    return FlatDrivenWheel(model, phase) == kRearWheel ? Side::kRear : Side::kFront;
  if (phase.RearTouches() && model.rear_driven) return Side::kRear;
  if (phase.FrontTouches() && model.front_driven) return Side::kFront;
  return model.rear_driven ? Side::kRear : Side::kFront;
}
}  // namespace

/// The speed servo's reference: the rims turn at the profile's speed from the
/// start speed (or from rest since the brake last let go), in the air and
/// through impacts alike; held by the brake they stand still.
double RimSpeedNow(const SimState& state, const AccelerationProfile& profile, double t) {
  return state.held ? 0.0 : state.slip_rim.At(profile, t);
}

double RigidRun::StepSlideRimSpeed(double t) const {
  if (model_.tyre_slip && state_.mode.phase.FootWheel() < 0) return RimSpeedNow(state_, profile_, t);
  return StepRimSpeed(t);
}

void RigidRun::SettleTyreSlip(double t, const StateVector& y, double rim_speed_mps) {
  Phase& ph = state_.mode.phase;
  if (!model_.tyre_slip) return;
  SettleStepSlide(t, y, rim_speed_mps);
  Slip next = Slip::kNone;
  if (TyreSlipApplies(model_, ph) && !state_.held) {
    const double slip_velocity = DrivenAxleSpeed(model_, ph, state_.mode.pivot, y.data()) - rim_speed_mps;
    next = SlipOfVelocity(slip_velocity, kSlipVelocityTolerance);
    if (next == Slip::kNone && ph.slip != Slip::kNone) {
      next = ph.slip;  // at the start of a slip its velocity is still 0; its end is the guard's
    } else if (next == Slip::kNone) {
      Phase rolling = ph;
      rolling.slip = Slip::kNone;
      const Dynamics d =
          SolvePhaseDynamics(model_, rolling, state_.mode.pivot, DriveAccel(t), y.data(), StepContactOptionsFor(model_));
      const double tol_force = 1e-9 * model_.total_mass * kGravity;
      if (TractionReserve(model_, rolling, d) < -tol_force) next = SlipFor(model_, rolling, d);
    }
  }
  if (next == ph.slip) return;
  const Phase from = ph;
  ph.slip = next;
  const EventKind kind = next == Slip::kNone ? EventKind::kSlipEnd : EventKind::kSlipStart;
  log_.Event(t, kind, DrivenSide(model_, next == Slip::kNone ? from : ph), from, ph);
}

void RigidRun::SettleStepSlide(double t, const StateVector& y, double rim_speed_mps) {
  Phase& ph = state_.mode.phase;
  const int w = ph.StepContactWheel();
  if (w < 0 || ph.FootWheel() >= 0 || ph.skid != Skid::kNone || !model_.Driven(w == kRearWheel) || state_.held)
    return;
  // An impact or a flight leaves the step wheel's axle at a speed along its
  // tangent that the rims need not have: it slides that way until they meet
  // (guard step_slip_end). Without a slip velocity the phase's own state
  // stands (a slide that starts has none yet; a rolling wheel's need is the
  // step_slide_start guard's).
  const double v = StepSlipVelocity(model_, ph, state_.mode.pivot, y.data(), rim_speed_mps);
  const Slip by_velocity = SlipOfVelocity(v, kSlipVelocityTolerance);
  if (by_velocity == Slip::kNone) return;
  const CornerSlip next = by_velocity == Slip::kForward ? CornerSlip::kSlideForward : CornerSlip::kSlideBackward;
  if (next == ph.corner_slip) return;
  const Phase before = ph;
  ph.corner_slip = next;
  log_.Event(t, EventKind::kStepSlideStart, SideOf(w), before, ph);
}

ResetResult RigidRun::StartTyreSlip(double t, StateVector& y, int) {
  const Phase before = state_.mode.phase;
  const Dynamics d =
      SolvePhaseDynamics(model_, before, state_.mode.pivot, DriveAccel(t), y.data(), StepContactOptionsFor(model_));
  state_.mode.phase.slip = SlipFor(model_, before, d);  // rolling, the axle had its rims' speed: the slip grows from zero
  log_.Event(t, EventKind::kSlipStart, DrivenSide(model_, before), before, state_.mode.phase);
  return ResetResult::kHandledRestart;
}

/// The axle caught up with its rims: they roll together again if friction
/// suffices for the profile; otherwise the slip goes on the other way.
ResetResult RigidRun::EndTyreSlip(double t, StateVector& y, int) {
  const Phase before = state_.mode.phase;
  Phase rolling = before;
  rolling.slip = Slip::kNone;
  const Dynamics d =
      SolvePhaseDynamics(model_, rolling, state_.mode.pivot, DriveAccel(t), y.data(), StepContactOptionsFor(model_));
  const double tol_force = 1e-9 * model_.total_mass * kGravity;
  const bool short_of_friction = TractionReserve(model_, rolling, d) < -tol_force;
  state_.mode.phase.slip = short_of_friction ? SlipFor(model_, rolling, d) : Slip::kNone;
  if (short_of_friction && state_.mode.phase.slip == before.slip) {
    // Friction cannot stop the slip here (its sign is that of the slip it
    // opposes): the guard crossed only numerically; keep slipping.
    return ResetResult::kHandled;
  }
  log_.Event(t, short_of_friction ? EventKind::kSlipStart : EventKind::kSlipEnd, DrivenSide(model_, before), before,
           state_.mode.phase);
  return ResetResult::kHandledRestart;
}

}  // namespace stepsynth
