// What a simulation returns: outcome, event log, margins, peaks, solver
// statistics, warnings and the sampled trajectory. A plain value; see result_io.hpp for
// JSON and CSV.
#pragma once

#include <limits>

#include <optional>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include "core/model/phase.hpp"
#include "core/scenario/enum_names.hpp"
#include "io/units.hpp"

namespace stepsynth {

/// Terminal outcomes of MODEL.md. Every run ends in exactly one.
enum class Outcome {
  kClimbed,
  kFlippedBackward,
  kFlippedForward,
  kFrontBlocked,
  kRearBlocked,
  kStalled,
  kFellBack,
  kAirborne,   ///< lost all contact and did not land within the run (reported, not a crash)
  kTimeout,
  kSolverFailure,
};
STEPSYNTH_ENUM_NAMES(Outcome, "climbed", "flipped_backward", "flipped_forward", "front_blocked", "rear_blocked",
                     "stalled", "fell_back", "airborne", "timeout", "solver_failure")
bool IsSuccess(Outcome o);

/// What happened at an event. The text form (ToString(const Event&), e.g.
/// "front_liftoff") is built only at the JSON/CSV/report edge.
enum class EventKind {
  kLiftoff,              ///< a wheel leaves its surface ("<side>_liftoff")
  kTouchdown,            ///< thesis model: a tire touches again ("<side>_touchdown")
  kLandingGround,        ///< impact on the ground ("<side>_landing_ground")
  kLandingTop,           ///< impact on the step top ("<side>_landing_top")
  kBlocked,              ///< a wheel met the riser or corner ("<side>_blocked")
  kOverRiser,            ///< a wheel centre crossed the riser line ("<side>_over_riser")
  kOffEdge,              ///< a wheel rolled back off the top ("<side>_off_edge")
  kSkidStart,            ///< zero-load skid of a driven wheel begins ("<side>_skid_start")
  kSkidEnd,              ///< ... and ends ("<side>_skid_end")
  kStopImpact,           ///< the slider hit an end stop ("<side>_stop_impact")
  kSliderRelease,        ///< the slider left its stop ("slider_release")
  kBrakeHold,            ///< the brake holds the driven axle at rest ("brake_hold")
  kBrakeRelease,         ///< ... released ("brake_release")
  kTipLimit,             ///< "tip_limit"
  kNoseLimit,            ///< "nose_limit"
  kInitialContact,       ///< the start was inconsistent; contacts re-selected ("initial_contact")
  kInconsistentContact,  ///< no consistent contact set ("inconsistent_contact")
  kPopUpStart,           ///< thesis model ("pop_up_start")
  kPopUpComplete,        ///< thesis model ("pop_up_complete")
  kLandingCorner,        ///< impact on the step's corner ("<side>_landing_corner")
  kLandingFace,          ///< impact on the riser face that sends the wheel up it ("<side>_landing_face")
  kRolledOver,           ///< a wheel on the corner rolled onto the top ("<side>_rolled_over")
  kFaceToCorner,         ///< a wheel on the face reached the corner ("<side>_face_to_corner")
  kStoppedOnStep,        ///< a wheel on the corner or face came to rest against it ("<side>_stopped_on_step")
  kFellOffCorner,        ///< a wheel on the corner fell back below its height ("<side>_fell_off_corner")
  kStepSlideStart,       ///< the wheel on the step starts to slide ("<side>_step_slide_start")
  kStepSlideEnd,         ///< ... rolls again ("<side>_step_slide_end")
  kSlipStart,            ///< the driven tyres on the ground or top start to slide ("<side>_slip_start")
  kSlipEnd,              ///< ... roll again ("<side>_slip_end")
  kTrigger,              ///< a drive phase ended on its trigger or time-out ("trigger"; detail: the phases)
  // The wheel wedged in the step's foot (core/model/foot_contact.hpp):
  kWedged,               ///< a wheel came down or rolled into the step's foot ("<side>_wedged")
  kFootToFace,           ///< its ground load reached 0: it rises up the face ("<side>_foot_to_face")
  kFootToGround,         ///< its face load reached 0: back on the ground ("<side>_foot_to_ground")
  kFootRimReversal,      ///< the driven rims' speed changed sign while wedged ("<side>_foot_rim_reversal")
  // The drivetrain's motors (core/model/drivetrain.hpp, docs/model.md section 10):
  kMotorSaturated,       ///< the profile needs more torque than the motors give ("motor_saturated")
  kMotorUnsaturated,     ///< ... the profile is achievable again ("motor_unsaturated")
  /// The compliant tyre (simulation.corner_landing = "compliant") left the corner ("<side>_corner_release")
  kCornerRelease,
};
STEPSYNTH_ENUM_NAMES(EventKind, "liftoff", "touchdown", "landing_ground", "landing_top", "blocked", "over_riser",
                     "off_edge", "skid_start", "skid_end", "stop_impact", "slider_release", "brake_hold",
                     "brake_release", "tip_limit", "nose_limit", "initial_contact", "inconsistent_contact",
                     "pop_up_start", "pop_up_complete", "landing_corner", "landing_face", "rolled_over",
                     "face_to_corner", "stopped_on_step", "fell_off_corner", "step_slide_start", "step_slide_end",
                     "slip_start", "slip_end", "trigger", "wedged", "foot_to_face", "foot_to_ground",
                     "foot_rim_reversal", "motor_saturated", "motor_unsaturated", "corner_release")
/// Which wheel (or which end stop, for kStopImpact) an event concerns.
enum class Side { kNone, kRear, kFront };
STEPSYNTH_ENUM_NAMES(Side, "", "rear", "front")

struct Event {
  double t_s = 0.0;
  EventKind kind = EventKind::kLiftoff;
  Side side = Side::kNone;     ///< the wheel / stop, kNone for events of the whole robot
  Phase from;                  ///< phase before
  Phase to;                    ///< phase after
  double energy_loss_j = 0.0;  ///< mechanical energy removed by the reset (impacts)
  std::string detail;          ///< kTrigger: "<from phase> -> <to phase> (<trigger kind or timeout>)"; else empty
  bool Is(EventKind k, Side s) const { return kind == k && side == s; }
};
/// The JSON/CSV/report name, e.g. "front_liftoff", "rear_stop_impact", "tip_limit".
std::string ToString(const Event& event);

/// Conditions a run met that make its numbers less trustworthy than usual.
/// Counted per kind; written in the JSON `warnings` array and the text reports.
enum class WarningKind {
  kInconsistentImpact,     ///< no consistent impulse: frictional law -> complementarity law; complementarity law -> all touching contacts closed
  kNoConsistentContactSet, ///< no consistent contact set: the largest admissible kept
  kFrictionCapped,         ///< drive force at zero load: the friction requirement reported as 100
  kZenoStop,               ///< a rocking sequence of shrinking impacts ended by closing both contacts
  kEventLimit,             ///< more than simulation.max_events events (chattering, Zeno)
  kBudgetExhausted,        ///< simulation.max_steps or simulation.max_wall_time_s ran out
  kTractionExceeded,       ///< `climbed`, but the drive needs more friction than robot.tire_friction (traction_margin < 0)
  kMotorSaturated,         ///< the motors could not give the torque the profile needs (drivetrain limits)
};
STEPSYNTH_ENUM_NAMES(WarningKind, "inconsistent_impact", "no_consistent_contact_set", "friction_capped", "zeno_stop",
                     "event_limit", "budget_exhausted", "traction_exceeded", "motor_saturated")

struct Warning {
  WarningKind kind = WarningKind::kInconsistentImpact;
  long count = 0;            ///< how many times it happened
  double first_time_s = 0.0; ///< when it first happened
  std::string message;       ///< the first occurrence, in words
};

/// Signed, SI, negative when violated (MODEL.md, "Margins").
struct Margins {
  double climb_margin_m = 0.0;     ///< min(front_clearance, rear_clearance)
  double front_clearance_m = 0.0;  ///< least distance front wheel circle to the step corner/riser
  double rear_clearance_m = 0.0;   ///< same for the rear wheel
  double tip_margin_rad = 0.0;     ///< tip_limit - theta_max
  double nose_margin_rad = 0.0;    ///< nose_limit + theta_min
  double travel_margin_m = 0.0;    ///< rail left before the end stops (negative: see docs)
  double traction_margin = 0.0;    ///< tire_friction - peak required friction
  /// N m at the wheels: the least, over the run, of the motors' torque left
  /// over the profile's need, min(forward limit - need, need - backward
  /// limit), all driven axles together; negative while saturated. Only with a
  /// drivetrain torque limit (docs/model.md section 10); unset otherwise.
  std::optional<double> torque_margin_nm;
};

/// Every margin NaN (unknown): the margins of a run that did not happen
/// (a model that failed to load); null in the JSON, "unknown" in reports.
inline Margins UnknownMargins() {
  const double n = std::numeric_limits<double>::quiet_NaN();
  return {n, n, n, n, n, n, n, std::nullopt};
}

struct Peaks {
  double theta_max_rad = 0.0;
  double theta_max_time_s = 0.0;
  double theta_min_rad = 0.0;
  double theta_min_time_s = 0.0;
  double delta_max_m = 0.0;
  double delta_min_m = 0.0;
  double friction_required_max = 0.0;  ///< peak |traction| / load on driven wheels
  /// Over the samples: peak |drive torque| of each axle at the wheel (N m),
  /// peak |wheel speed| relative to the body (rad/s) and peak drive power (W).
  double rear_torque_max_nm = 0.0;
  double front_torque_max_nm = 0.0;
  double rear_wheel_speed_max_radps = 0.0;
  double front_wheel_speed_max_radps = 0.0;
  double drive_power_max_w = 0.0;
};

struct SolverStats {
  long steps = 0;        ///< internal integrator steps, summed over restarts
  long rhs_evals = 0;    ///< right-hand-side evaluations (incl. those inside root finding)
  long root_evals = 0;   ///< root (guard) function evaluations
  long restarts = 0;     ///< CVodeReInit calls (events and profile knots)
  long error_test_failures = 0;
  long nonlinear_failures = 0;
};

/// One trajectory sample.
struct Sample {
  double t_s = 0.0;
  double x_m = 0.0;            ///< rear axle world x
  double z_m = 0.0;            ///< rear axle world z
  double theta_rad = 0.0;
  double theta_dot_radps = 0.0;
  double delta_m = 0.0;
  double delta_dot_mps = 0.0;
  double speed_mps = 0.0;      ///< rear axle horizontal speed
  double drive_accel_mps2 = 0.0;  ///< profile a(t)
  Phase phase;                 ///< written as Phase::Name() ("BOTH_DOWN", ...)
  double rear_load_n = 0.0;    ///< normal force on the rear wheels (0 when off)
  double front_load_n = 0.0;
  double traction_n = 0.0;     ///< total horizontal force of the driven wheels on the ground
  double friction_required = 0.0;
  double front_clearance_m = 0.0;  ///< instantaneous clearance to corner/riser
  double rear_clearance_m = 0.0;
  double energy_j = 0.0;       ///< total mechanical energy (kinetic + gravity + spring)
  double drive_work_j = 0.0;   ///< work done by the drive since t = 0
  double dissipated_j = 0.0;   ///< damper + rail friction + impacts since t = 0
  double rear_torque_nm = 0.0;   ///< drive torque of the rear axle at the wheel, r F_rear (+ forward)
  double front_torque_nm = 0.0;
  double rear_wheel_speed_radps = 0.0;   ///< rear wheels' speed relative to the body, v_x / r + theta' (+ forward)
  double front_wheel_speed_radps = 0.0;
};

struct Result {
  Outcome outcome = Outcome::kTimeout;
  std::string message;         ///< why it ended, in words
  double end_time_s = 0.0;
  std::vector<Event> events;
  Margins margins;
  /// False when the run failed (solver failure, exhausted budget): the margins
  /// then say nothing; reports print "unknown" and the JSON writes null.
  bool margins_known = true;
  Peaks peaks;
  SolverStats solver;
  std::vector<Sample> trajectory;
  /// `climbed`: the time the robot came to rest on the step top (the start
  /// of the at-rest interval held for simulation.settle_time).
  std::optional<double> rest_time_s;
  std::vector<Warning> warnings;  ///< one entry per kind that occurred, in order of first occurrence

  /// Counts one occurrence of `kind` at t (the message is kept from the first).
  void AddWarning(WarningKind kind, double t_s, std::string message);
  /// The count of `kind` (0 if it never occurred).
  long WarningCount(WarningKind kind) const;
  /// Ends the result as a failure: outcome kSolverFailure, margins unknown.
  void Fail(std::string why);

  bool Climbed() const { return outcome == Outcome::kClimbed; }
  /// One paragraph: outcome, every margin flagged OK / VIOLATED / unknown, how
  /// each wheel crossed the step, the peaks, the solver's counters and the
  /// warnings; lengths in `units` (mm or inches: io/unit_system.hpp), every
  /// number with its unit. What `stepsynth simulate` prints.
  std::string BriefReport(UnitSystem units = UnitSystem::kSi) const;
  /// BriefReport plus every event and peak.
  std::string FullReport(UnitSystem units = UnitSystem::kSi) const;
};

/// run() (a simulation returning its Result), with an exception from it
/// turned into a failed Result carrying its message; out of memory is never
/// a result (it propagates: the CLI exits 1). Both model families end a run
/// that threw this way.
template <class Run>
Result ResultOrFailure(Run&& run) {
  try {
    return run();
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    Result r;
    r.Fail(e.what());
    return r;
  }
}

}  // namespace stepsynth
