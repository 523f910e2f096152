// The phased drive profile in the rigid model's run (profile.phases): which phase
// drives, when its trigger fires, and the exact switch after the delay.
// A continuous trigger is the guard GuardId::kDriveTrigger (root finding);
// a contact trigger fires on the contact event itself; the switch (crossing
// + delay) is an exact stop time of the integrator, applied at the restart.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <fmt/format.h>

#include "core/model/rest_criterion.hpp"
#include "core/sim/rigid_run.hpp"
#include "core/sim/trigger_guards.hpp"

namespace stepsynth {
namespace {
/// Stop times are returned exactly by the integrators; this absorbs round-off.
constexpr double kTimeTolerance = 1e-12;

bool ContactMatches(TriggerKind trigger, EventKind kind, Side side) {
  // Every impact of a wheel is a jump in pitch rate for the IMU: on the
  // ground, the top, the step's corner or its riser face.
  const bool touchdown = kind == EventKind::kLandingGround || kind == EventKind::kLandingTop ||
                         kind == EventKind::kLandingCorner || kind == EventKind::kLandingFace;
  const bool unloading = kind == EventKind::kLiftoff || kind == EventKind::kSkidStart;
  switch (trigger) {
    case TriggerKind::kFrontTouchdown: return touchdown && side == Side::kFront;
    case TriggerKind::kRearTouchdown: return touchdown && side == Side::kRear;
    case TriggerKind::kFrontLiftoff: return unloading && side == Side::kFront;
    case TriggerKind::kRearLiftoff: return unloading && side == Side::kRear;
    default: return false;
  }
}
}  // namespace

double RigidRun::PlannedAccel(double t) const {
  return state_.drive.Active() ? state_.drive.Acceleration(t) : profile_.Acceleration(t, &scratch_.accel_segment);
}

bool RigidRun::PlannedDriveFinished(double t) const {
  return state_.drive.Active() ? state_.drive.FinishedAt(t) : DriveFinished(profile_, t);
}

double RigidRun::StepRimSpeed(double t) const {
  const DriveProgress& d = state_.drive;
  if (!d.Active()) return state_.step_rim.At(profile_, t);
  // The rim speed is re-based at every phase switch (AdvanceDrivePhases), so
  // its start lies inside the current phase: integrate the current level only.
  const AccelerationProfile& level = d.Current().level;
  const double from = std::max(state_.step_rim.start_time_s, d.start_t);
  return state_.step_rim.start_speed_mps + level.VelocityChange(t - d.start_t) - level.VelocityChange(from - d.start_t);
}

void RigidRun::EnterDrivePhase(int index, double t, const StateVector& y) {
  DriveProgress& d = state_.drive;
  d.index = index;
  d.start_t = t;
  d.start_x = RearAxleX(model_, state_.mode.pivot, y.data());
  d.switch_at.reset();
  const std::optional<Trigger>& until = d.Current().until;
  d.armed = until && until->kind != TriggerKind::kElapsed;
  if (until && until->kind == TriggerKind::kElapsed) d.switch_at = t + until->threshold + until->delay_s;
}

void TriggerNow(DriveProgress& d, double t) {
  d.armed = false;
  d.switch_at = t + d.Current().until->delay_s;
  d.needs_restart = true;
}

ResetResult FireTrigger(ResetScope& s, double t, StateVector&, int) {
  if (!s.state.drive.armed) return ResetResult::kPass;
  TriggerNow(s.state.drive, t);
  return ResetResult::kHandledRestart;
}

void NoteEventForTriggers(DriveProgress& d, double t, EventKind kind, Side side) {
  if (d.Active() && d.armed && ContactMatches(d.Current().until->kind, kind, side)) TriggerNow(d, t);
}

/// At every restart: a condition that already holds (value >= 0) fires now; a switch or a
/// time-out that is due moves to the next phase (repeatedly: a zero-delay
/// trigger true at its phase start passes straight through). A switch that
/// changes the loads re-selects the consistent contact set.
void RigidRun::AdvanceDrivePhases(double t, StateVector& y) {
  DriveProgress& d = state_.drive;
  if (!d.Active()) return;
  state_.t = t;
  while (true) {
    // Inclusive, like a controller's `range <= threshold`: a guard exactly at
    // zero at a restart is not reported by the integrator, so it is caught here.
    if (d.armed && TriggerValue(model_, d, state_.mode.pivot, y.data(), -1.0) >= 0.0) TriggerNow(d, t);
    const DrivePhase& p = d.Current();
    std::string reason;
    if (d.switch_at && t >= *d.switch_at - kTimeTolerance) {
      reason = ToString(p.until->kind);
    } else if (p.timeout_s < std::numeric_limits<double>::infinity() &&
               t >= d.start_t + p.timeout_s - kTimeTolerance) {
      reason = "timeout";
    } else {
      break;
    }
    const std::string detail = fmt::format("{} -> {} ({})", p.name, (*d.phases)[d.index + 1].name, reason);
    const Phase before = state_.mode.phase;
    state_.step_rim = RimSpeed{t, StepRimSpeed(t)};
    EnterDrivePhase(d.index + 1, t, y);
    Phase candidate = before;
    candidate.skid = Skid::kNone;
    if (!state_.held) SelectConsistentMode(y, candidate, -1, true);
    log_.Event(t, EventKind::kTrigger, Side::kNone, before, state_.mode.phase);
    result_.events.back().detail = detail;
  }
  d.needs_restart = false;
}

}  // namespace stepsynth
