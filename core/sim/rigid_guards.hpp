// The rigid model's events as ONE table of guard/reset pairs. Each entry:
// a name, the wheel it concerns, a priority (resets of guards that fire
// together run in priority order, lowest first, until one handles the event),
// a direction, a value function, a reset, and the modes it applies in (the
// others leave it out). Adding an event is adding one GuardId and one entry.
#pragma once

#include <array>

#include "core/model/dynamics_cache.hpp"
#include "core/model/corner_phase.hpp"
#include "core/sim/integrator.hpp"
#include "core/model/rigid_model.hpp"
#include "core/sim/sim_state.hpp"

namespace stepsynth {

enum class GuardId : int {
  kRearClearanceMin,  // local minimum of the rear clearance (margin, exact)
  kRearCross,         // rear wheel centre crosses the riser line
  kFrontClearanceMin,
  kFrontCross,
  kTip,               // theta reaches the backward tip limit
  kNose,              // -theta reaches the forward limit
  kRearStep,          // rear wheel reaches the step block: top (landing), corner (landing on it) or riser face
  kFrontStep,
  kRearGround,        // rear wheel (not touching) reaches the ground
  kFrontGround,
  kRearEdge,          // rear wheel on the top rolls back past the riser line
  kFrontEdge,
  kStall,             // braking brings the driven axle to rest: the brake holds it
  kRearStopHit,       // slider reaches its rear stop
  kFrontStopHit,
  kRearLoad,          // rear load reaches zero (lift); in a rear skid: driven-phase load back to >= 0
  kFrontLoad,
  kSkidLift,          // in a skid: the skidding wheel would accelerate away once released
  kStopRelease,       // slider at a stop: the stop force would have to pull
  kThetaExtremum,     // theta' = 0: exact theta peaks
  kDeltaExtremum,     // delta' = 0: exact delta peaks
  // The wheel on the step's corner or face (ON_CORNER, core/model/corner_phase.hpp):
  kStepRollOver,      // its centre reaches the riser line (onto the top), or from the face the corner
  kStepArcStop,       // its speed along the contact tangent reaches 0: it came to rest against the step
  kStepBelowTop,      // on the corner, its centre comes down to the corner's height: it fell back
  kStepSlideStart,    // rolling: mu N - |F| reaches 0
  kStepSlipEnd,       // sliding: the slip velocity reaches 0
  // Tyre slip on the ground or the top (robot.traction = "slip", core/model/tyre_slip.hpp):
  kTyreSlipStart,     // rolling: mu N - |F| at the driven tyres reaches 0
  kTyreSlipEnd,       // slipping: the axle's speed meets the rims' (slip velocity 0)
  // Exact Coulomb rail friction (simulation.rail_friction_model = "coulomb"):
  kRailReversal,      // a sliding slider's delta' reaches 0: it sticks or slides back
  kRailBreakaway,     // a stuck slider's holding force reaches mu |N|: it slides
  kDriveTrigger,      // the current drive phase's trigger condition becomes true (trigger_guards.hpp)
  // The wheel wedged in the step's foot (core/model/foot_contact.hpp, rigid_foot_resets.cpp):
  kFootGroundLift,    // its ground load reaches 0: it slides up the face
  kFootFaceRelease,   // its face load reaches 0: back on the ground
  kFootRimReversal,   // the driven rims' speed reaches 0: the friction's sign changes
  kFaceDescent,       // a wheel on the face comes down to z = r: it lands in the foot
  // The drivetrain's motor limit (core/model/drivetrain.hpp, rigid_motor_resets.cpp):
  kMotorSaturate,     // prescribed: the torque headroom of the motors reaches 0 (the profile needs more)
  kMotorUnsaturate,   // saturated: the profile's need comes back within the limit
  // A tyre on the step's corner under its compliant force (core/model/compliant_corner.hpp,
  // rigid_compliant_resets.cpp; simulation.corner_landing = "compliant"):
  kCompliantRelease,  // its gap |centre - corner| - r rises to 0: it leaves the corner
  kCompliantRollOver, // its centre reaches the riser line: onto the top
  kCompliantBelowTop, // its centre comes down to the corner's height: onto the riser face
  kCount
};
inline constexpr int kGuardCount = static_cast<int>(GuardId::kCount);

/// What every guard value is computed from at one (t, y): the dynamics are
/// solved once per evaluation and shared.
struct GuardContext {
  const RigidModel& model;
  const SimulationOptions& options;
  const SimState& state;   ///< mode, held flag, step rim speed
  double t;
  const double* y;
  double accel;            ///< drive a(t) (0 while held)
  BothWheels wheels;
  Dynamics dynamics;       ///< of the current phase (if any contact or stop)
  Dynamics driven;         ///< in a skid: the phase without the skid
  Dynamics lifted;         ///< in a skid: the phase with the skidding wheel released
  bool has_dynamics = false;
  CornerGuardValues step;  ///< guards of the wheel on the step's corner or face (if any)
  double slip_rim_speed = 0.0;  ///< m/s, rim speed of slipping driven tyres (set by the caller)
  Dynamics unsaturated;    ///< with the motors saturated: the phase with the profile prescribed again
  const WheelKinematics& Wheel(int w) const { return w == kRearWheel ? wheels.rear : wheels.front; }
};

/// A guard that does not apply in the current mode returns this constant.
inline constexpr double kInactiveGuard = 1.0;

enum class ResetResult {
  kPass,            ///< nothing to do: the next fired guard's reset runs
  kHandled,         ///< handled; the continuous problem is unchanged
  kHandledRestart,  ///< handled; the mode or state changed: restart the integrator
};

class RigidRun;
struct GuardSpec {
  GuardId id;
  const char* name;
  int wheel;      ///< kRearWheel, kFrontWheel or -1
  int priority;   ///< unique; lower runs first
  /// The crossings that count in this mode (never kNone: `applies` says that).
  GuardDirection (*direction)(const Mode& mode);
  /// The guard's value where `applies` holds; elsewhere it means nothing
  /// (GuardValue gives kInactiveGuard there).
  double (*value)(const GuardContext& c, int wheel);
  ResetResult (RigidRun::*reset)(double t, StateVector& y, int wheel);
  /// The mode condition: false if the guard cannot fire in this mode and
  /// hold with this model (the parts of its conditions that depend on neither
  /// t, y nor the drive's progress). The run leaves such a guard out while
  /// the mode and hold last (RigidRun::Guards: value kInactiveGuard,
  /// direction GuardDirection::kNone) and evaluates `value` only where this
  /// holds, so no value function tests the mode again.
  bool (*applies)(const RigidModel& model, const Mode& mode, bool held, int wheel);
  /// True if `value` reads the contact solve of the context (dynamics,
  /// driven, lifted or step); the others need only the state, the wheels'
  /// kinematics and the mode (MakeStateGuardContext). Tested: without it a
  /// guard gives the same value from a bare context
  /// (RigidGuards.TheGuardsThatNeedNoContactSolveGiveTheSameValuesWithoutOne).
  bool needs_dynamics = false;
};

/// The table, indexed by GuardId.
const std::array<GuardSpec, kGuardCount>& RigidGuardTable();

/// The guard's value at `c`: `value` where `applies` holds in the context's
/// mode and hold, else kInactiveGuard.
double GuardValue(const GuardSpec& spec, const GuardContext& c);

/// The guards that apply in the current mode and hold (GuardSpec::applies),
/// in table order: the only ones whose `value` the run evaluates.
struct ActiveGuards {
  std::array<int, kGuardCount> index{};
  int count = 0;
};
ActiveGuards ActiveGuardsFor(const RigidModel& model, const SimState& state);

/// A context without any contact solve (has_dynamics false): enough for the
/// guards whose entry has needs_dynamics false.
GuardContext MakeStateGuardContext(const RigidModel& model, const SimulationOptions& options,
                                   const SimState& state, double t, const double* y, double accel);

/// Fills the context's dynamics for the current mode (the shared part).
/// `step_rim_speed`: the rim speed of a driven wheel sliding on the step (m/s);
/// with a cache, the current phase's solve is shared with the right-hand side.
/// `servo_ref_mps`: the speed servo's reference at t (RigidRun::ServoReference;
/// 0 without the servo), for the flat phases' solves.
GuardContext MakeGuardContext(const RigidModel& model, const SimulationOptions& options,
                              const SimState& state, double t, const double* y, double accel,
                              double step_rim_speed, DynamicsCache* cache = nullptr, double servo_ref_mps = 0.0);

}  // namespace stepsynth
