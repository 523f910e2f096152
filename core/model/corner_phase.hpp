// The ON_CORNER part of the rigid model's hybrid automaton (docs/model.md,
// section 9): the guards of a wheel on the step's corner, and the resets of
// landing on it, rolling over onto the top and starting or ending a slide.
// Independent of the event loop: pure functions of (model, phase, state).
#pragma once

#include <array>

#include "core/model/corner_contact.hpp"
#include "core/scenario/profile.hpp"
#include "core/model/rigid_model.hpp"

namespace stepsynth {

/// The simulator's step-contact options: the tyres' mu, and a Baumgarte rate
/// of 50 1/s (a drift of the corner constraint decays in about 0.1 s, far
/// slower than CVODE's steps and far faster than the motion).
StepContactOptions StepContactOptionsFor(const RigidModel& model);

/// The dynamics of any phase in SolveDynamics's terms: phases with a wheel on
/// the corner or face go through the multiplier solver (their loads along the
/// contact normals, the vertical accelerations being each wheel's normal
/// accelerations), the others through SolveDynamics unchanged.
/// With `workspace`, the flat phases' solve keeps its set-up there (SolveDynamics).
Dynamics SolvePhaseDynamics(const RigidModel& model, const Phase& phase, Pivot pivot, double accel, const double* y,
                            const StepContactOptions& options, SolveWorkspace* workspace = nullptr);
/// The multiplier solver's answer in SolveDynamics's terms (as above).
Dynamics AsDynamics(const StepContactDynamics& s);

/// gap'' of a wheel relative to `surface` (its acceleration along that
/// surface's normal, with the corner's curvature term) for accelerations qdd:
/// negative means a released wheel would move into the surface.
double GapAcceleration(const RigidModel& model, Surface surface, Pivot pivot, int wheel, const double* y,
                       const Eigen::Vector4d& qdd);

/// Snaps the state onto the phase's step contact (position and velocity), so
/// that no drift enters a new phase: the step wheel's centre at distance r
/// from the corner with no normal velocity, and a flat contact of the other
/// wheel kept exact. Flat-only phases are left alone.
void ProjectOntoStepContact(const RigidModel& model, const Phase& phase, Pivot pivot, double* y);

/// Root functions of a wheel on the step, each with its direction (-1: fires
/// decreasing, +1 increasing). Inactive ones are 1 (never fire).
enum CornerGuard : int {
  kCornerRollOver,    // the centre reaches the riser line moving forward: onto the top
  kCornerArcStop,     // the centre's speed along the arc reaches 0: it came to rest against the step
  kCornerBelowTop,    // the centre comes down to the corner's height: it fell back to the face
  kCornerSlideStart,  // sticking: mu N - |F| reaches 0
  kCornerSlipEnd,     // sliding: the slip velocity reaches 0
  // The wheel wedged in the step's foot (foot_contact.hpp), and the face's way into it:
  kFootGroundLift,    // the ground's load on the wedged wheel reaches 0: it rises up the face
  kFootFaceRelease,   // the face's load reaches 0: it leaves the face, back on the ground
  kFootRimReversal,   // the driven rims' speed reaches 0 (changes sign, or starts from rest)
  kFaceDescent,       // on the face, the centre comes down to z = r: it lands in the foot
  kCornerGuardCount
};
struct CornerGuardValues {
  std::array<double, kCornerGuardCount> value{1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
  static constexpr std::array<int, kCornerGuardCount> kDirection{+1, -1, -1, -1, -1, -1, -1, -1, -1};
};

/// The rim speed of a driven wheel that slides on the step: its
/// speed-controlled motor keeps following the profile from the moment the
/// slide started (m/s along the contact tangent).
struct RimSpeed {
  double start_time_s = 0.0;
  double start_speed_mps = 0.0;
  double At(const AccelerationProfile& profile, double t) const {
    return start_speed_mps + profile.VelocityChange(t) - profile.VelocityChange(start_time_s);
  }
};

/// Slip velocity of the step wheel's contact point (m/s along the tangent,
/// positive forward): its axle's arc speed minus the rim speed.
double StepSlipVelocity(const RigidModel& model, const Phase& phase, Pivot pivot, const double* y, double rim_speed);

CornerGuardValues EvaluateCornerGuards(const RigidModel& model, const Phase& phase, Pivot pivot, const double* y,
                                       const StepContactDynamics& d, double rim_speed, double tire_friction);

/// The slide a sticking step wheel enters when |F| exceeds mu N: against the
/// direction of the force it lacks (a wheel pushed forward slips backward).
CornerSlip SlideFor(const StepContactDynamics& d, int step_wheel);

/// Rolling over: the step wheel's corner contact becomes a top contact
/// (continuous: the tangent is horizontal at the riser line).
Phase RollOntoTop(const Phase& phase);

/// A wheel meeting the step, on its corner (coming down with its centre
/// above the corner) or on its riser face (`surface`): the impulse (plastic, friction at the
/// corner wheel) over the contacts that stay closed. Tries every touching
/// contact closed, then the landing wheel alone (the other thrown up), then
/// the other alone; a set is consistent if its normal impulses push and its
/// open wheels separate. `consistent` is false if none is (then all closed).
struct CornerLanding {
  Phase phase;                 ///< contacts closed after the impulse (corner_slip set if it slid)
  Pivot pivot = Pivot::kRear;  ///< pivot frame of `y_after`
  StateVector y_after{};
  double drive_work = 0.0;     ///< J, of the held drive's impulse
  bool slid = false;
  bool consistent = true;
  bool ok = true;
  /// The landing wheel rebounds off the corner (restitution > 0): it leaves
  /// at `rebound_mps` along the corner's normal, so the caller releases it.
  bool bounced = false;
  double rebound_mps = 0.0;
  /// The landing wheel held its rims' speed (landing_rim_mps) in the impact.
  bool landing_held = false;
};
/// `rim_speed_mps` as in SolveStepImpact (NaN: the axle's own tangent speed),
/// for the rolling driven wheel `drive_wheel` wherever it stands (the caller
/// passes one only for the wheel rolling into the face, or with
/// robot.traction = "slip" the speed servo's).
/// On the face a wheel that was on the ground leaves it (one surface per
/// wheel): the set is consistent only if the impulse sends it up (a driven
/// wheel climbing the face at its rim speed, or thrown up by friction); one
/// arriving from the air may slide either way (down to the step's foot).
/// `landing_rim_mps` (finite only with simulation.corner_landing_drive =
/// "held", for a driven landing wheel): in a trial set without the rolling
/// driven wheel, the landing wheel on the corner holds this rim speed along
/// its tangent as far as friction allows (the held wheel of SolveStepImpact).
/// On the corner with model.corner_restitution = e > 0 the landing wheel's
/// contact leaves at e times its approach speed along the corner's normal
/// (the other contacts stay plastic), unless that rebound is slower than
/// `min_rebound_mps` (simulation.zeno_velocity): then the landing is plastic.
CornerLanding LandOnStep(const RigidModel& model, const Phase& before, Pivot pivot, const double* y, int wheel,
                         Surface surface, int drive_wheel, double tire_friction,
                         double rim_speed_mps = std::numeric_limits<double>::quiet_NaN(),
                         double min_rebound_mps = 0.0,
                         double landing_rim_mps = std::numeric_limits<double>::quiet_NaN());

}  // namespace stepsynth
