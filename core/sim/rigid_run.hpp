// One run of the rigid model as a HybridSystem: the immutable RigidModel and
// Scenario, the mutable SimState, the step functions the event loop calls,
// and the resets of the guard table (rigid_guards.hpp).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/sim/event_loop.hpp"
#include "core/sim/rigid_guards.hpp"
#include "core/model/compliant_corner.hpp"
#include "core/model/rigid_model.hpp"
#include "core/scenario/scenario.hpp"
#include "core/sim/sim_state.hpp"

namespace stepsynth {

/// The pivot of a contact set: the rear axle if the rear touches, the front if only it does.
Pivot PivotFor(const Phase& phase, Pivot current);
/// True if the pivot axle's wheel stands on the ground or the top (its Z is then fixed outright).
bool PivotOnFlat(const Mode& mode);
/// A driven wheel touching in `phase` (the rear first) and not skidding, or -1.
int RollingDrivenWheel(const RigidModel& model, const Phase& phase);

/// Drive force at zero load makes the friction requirement infinite; it is reported as this.
inline constexpr double kFrictionCap = 100.0;

// ---- the parts of the resets that are functions of the model and state ----
// rigid_resets.cpp: the consistent-contact selection's tests
/// The wheel that would skid in the drive trap of this contact set: the only
/// driven wheel among the touching ones, if releasing it leaves no drive; or -1.
int SkidWheel(const RigidModel& model, const Phase& candidate);
/// True if the contact and stop forces of `d` (dynamics of `phase`) all push.
bool LoadsConsistent(const RigidModel& model, const Phase& phase, const Dynamics& d);
/// Released wheels (touching in `candidate`, open in `p`) do not accelerate
/// into their surface; likewise a slider released from its stop; and a driven
/// wheel that must be released (`exclude_wheel`) and would fall back skids
/// instead if `allow_skid`.
bool ReleasedWheelsSeparate(const RigidModel& model, const Phase& candidate, const Phase& p, Pivot pivot,
                            const double* y, const Dynamics& d, int exclude_wheel, bool allow_skid);
/// The end-stop impulse of `p` (SolveImpact, or the step-contact solver while
/// a wheel is on the step; rigid_step_resets.cpp).
ImpactSolution StopImpact(const RigidModel& model, const Phase& p, Pivot pivot, const StateVector& y,
                          double foot_rim_speed_mps);
/// The speed the drive turns the driven rims at now (m/s, robot.traction =
/// "slip"; rigid_slip_resets.cpp): the servo's reference, 0 while held.
double RimSpeedNow(const SimState& state, const AccelerationProfile& profile, double t);
/// The exact Coulomb rail friction is on (simulation.rail_friction_model =
/// "coulomb" with a friction): the rail resets and states apply.
inline bool CoulombRail(const RigidModel& model) { return model.coulomb_rail && model.rail_friction > 0.0; }
// rigid_triggers.cpp: the phased drive's trigger
/// The trigger fired at t: disarm it (it never fires twice) and schedule the switch.
void TriggerNow(DriveProgress& drive, double t);
/// A logged contact event fires an armed contact trigger it matches.
void NoteEventForTriggers(DriveProgress& drive, double t, EventKind kind, Side side);

/// The run's record as it goes: the events (a phased drive's contact trigger
/// fires on the event it matches), the warnings and the outcome.
struct RunLog {
  SimState& state;
  Result& result;
  void Event(double t, EventKind kind, Side side, const Phase& from, const Phase& to, double energy_loss = 0.0);
  /// Ends the run with this outcome; a run already finished keeps its own.
  void Terminate(Outcome outcome, const std::string& message);
};

/// What the resets that record or end the run read and write: the model, the
/// options, the state and the log (they change no mode).
struct ResetScope {
  const RigidModel& model;
  const SimulationOptions& options;
  SimState& state;
  RunLog& log;
};
using FreeReset = ResetResult (*)(ResetScope& s, double t, StateVector& y, int wheel);

// rigid_resets.cpp
ResetResult RecordOnly(ResetScope& s, double t, StateVector& y, int wheel);
/// An exact clearance minimum: record it.
ResetResult RecordClearance(ResetScope& s, double t, StateVector& y, int wheel);
/// The wheel's centre crosses the riser line: its clearance, and the event.
ResetResult CrossRiser(ResetScope& s, double t, StateVector& y, int wheel);
ResetResult TipOver(ResetScope& s, double t, StateVector& y, int wheel);
ResetResult NoseOver(ResetScope& s, double t, StateVector& y, int wheel);
ResetResult RollOffEdge(ResetScope& s, double t, StateVector& y, int wheel);
// rigid_step_resets.cpp
/// The wheel on the step came to rest against it (its speed along the contact
/// tangent reached zero) or fell back below the corner: stopped by the step.
ResetResult StopOnStep(ResetScope& s, double t, StateVector& y, int wheel);
// rigid_triggers.cpp
/// The drive's continuous trigger crossed: it fires (if still armed).
ResetResult FireTrigger(ResetScope& s, double t, StateVector& y, int wheel);

class RigidRun final : public HybridSystem {
 public:
  explicit RigidRun(const Scenario& scenario);
  /// The whole run: initial state, the event loop with the scenario's integrator, the result.
  Result Execute() { return Execute(*this); }
  /// The same with `system` in the loop in place of this run: a system that
  /// forwards every call to it (tests/core/sim/every_guard_oracle.hpp).
  Result Execute(HybridSystem& system);

  const RigidModel& model() const { return model_; }
  const Scenario& scenario() const { return sc_; }
  const SimState& state() const { return state_; }
  // ---- hooks of the sensitivity replay (core/sensitivity/) ------------------
  /// The initial state and mode (what Execute starts from), without running.
  void Initialise() { SetInitialState(); }
  /// Puts the run into `state` (a snapshot of this or of another run of the
  /// same model family): the step functions then continue from it. The
  /// phased drive is re-pointed at this run's own scenario.
  void RestoreState(const SimState& state) {
    state_ = state;
    state_.drive.phases = &sc_.drive_phases;
    scratch_.active_valid = false;
  }
  /// RestoreState, then `edit(state)` on the run's own copy (the replay's
  /// moved discrete values): one copy of the state instead of two.
  template <class Edit>
  void RestoreState(const SimState& state, Edit&& edit) {
    RestoreState(state);
    edit(state_);
  }
  /// The guards' context at (t, y) in the current mode: with the contact
  /// solve (through the run's cache) if `solve`, else without one
  /// (MakeStateGuardContext); with the drive's a(t) and the rim speeds.
  GuardContext ContextAt(double t, const double* y, bool solve) const;
  /// The guards that apply in the current mode and hold, listed anew when
  /// either changes (ActiveGuardsFor): the ones Guards evaluates.
  const ActiveGuards& CurrentActiveGuards() const;
  /// Guard `guard`'s value at (t, y) in the current mode, as Guards gives it
  /// (kInactiveGuard where it does not apply), with a contact solve only if
  /// it reads one (GuardSpec::needs_dynamics, as GuardsOf) and without
  /// Guards' notes of the friction, the drive and the torque headroom: for
  /// the sensitivities' event times (core/sensitivity/), which read one
  /// guard at a time on moved states. tests/core/sim/every_guard_oracle.hpp
  /// holds it to Guards bit for bit at every guard evaluation of its runs.
  double GuardValue(int guard, double t, const double* y) const;
  /// m/s^2: the drive acceleration Rhs reads at t (0 while the drive holds,
  /// else the planned profile's, drive phases included).
  double DriveAccelAt(double t) const { return DriveAccel(t); }
  /// True if, in the current mode, Rhs reads time, the profile and the
  /// discrete state only through DriveAccelAt(t): no wheel on the step's
  /// corner or face (their rim speeds) and no slipping tyres (the slip rim's
  /// speed). Then Rhs(t, y) = RhsAtAccel(t, DriveAccelAt(t), y), and the
  /// sensitivities' chain rule through the drive acceleration holds
  /// (core/sensitivity/trajectory_sensitivity.cpp; TrajectorySensitivity.TheDriveAccelerationsChainRuleColumnIsThePerKeyColumnItReplaces).
  /// With the speed servo (drivetrain.servo_time_constant) never: its torque
  /// reads time through the reference speed ServoReference(t).
  bool RhsReadsTimeOnlyThroughAccel() const {
    return !model_.drivetrain.servo && state_.mode.phase.StepContactWheel() < 0 &&
           state_.mode.phase.slip == Slip::kNone;
  }
  /// m/s: the speed servo's reference at t (0 without the servo), as
  /// MuJoCo's runner commands it (mujoco/mujoco_run.cpp, Command): the start
  /// speed plus the profile's velocity change, which braking brings to 0 and
  /// never below (a running clamp: w(t) - min(0, min over [0, t] of w),
  /// w = start speed + VelocityChange). A function of time alone
  /// (rigid_motor_resets.cpp).
  double ServoReference(double t) const;
  /// Rhs with the drive acceleration `accel_mps2` in place of DriveAccelAt(t).
  int RhsAtAccel(double t, double accel_mps2, const double* y, double* ydot);

  // ---- OdeSystem / HybridSystem (rigid_run.cpp) ---------------------------
  int Rhs(double t, const double* y, double* ydot) override;
  int Guards(double t, const double* y, double* g) override;
  /// Without a contact solve when none of `which` needs one (GuardSpec::needs_dynamics).
  int GuardsOf(double t, const double* y, const std::vector<int>& which, double* g) override;
  GuardDirections Directions() const override;
  double NextStop(double t) const override;
  void BeforeRestart(double t, double* y) override;
  void AfterStep(double t, const double* y, StepStatus status) override;
  bool HandleRoots(double t, double* y, const std::vector<int>& fired) override;
  bool HandleStop(double t, double* y) override;
  void AfterReset(double t, const double* y) override;
  void Sample(double t, const double* y) override;
  bool Done() const override { return state_.finished || state_.stopped || !result_.margins_known; }
  Result& result() override { return result_; }

  // ---- resets of the guard table that change the mode (rigid_resets.cpp) ----
  /// A reset that is a free function of (model, options, state, log), for the table.
  template <FreeReset F>
  ResetResult Free(double t, StateVector& y, int wheel) {
    ResetScope s{model_, sc_.simulation, state_, log_};
    return F(s, t, y, wheel);
  }
  ResetResult MeetStep(double t, StateVector& y, int wheel);
  ResetResult LandOnGround(double t, StateVector& y, int wheel);
  ResetResult BrakeHold(double t, StateVector& y, int wheel);
  ResetResult HitStop(double t, StateVector& y, int wheel);
  ResetResult LoadZero(double t, StateVector& y, int wheel);
  ResetResult SkidLift(double t, StateVector& y, int wheel);
  ResetResult ReleaseStop(double t, StateVector& y, int wheel);
  // the wheel on the step's corner or face (rigid_step_resets.cpp)
  ResetResult RollOverStep(double t, StateVector& y, int wheel);
  ResetResult StartStepSlide(double t, StateVector& y, int wheel);
  ResetResult EndStepSlide(double t, StateVector& y, int wheel);
  // the wheel wedged in the step's foot (rigid_foot_resets.cpp)
  ResetResult LiftOutOfFoot(double t, StateVector& y, int wheel);
  ResetResult LeaveFace(double t, StateVector& y, int wheel);
  ResetResult ReverseFootRims(double t, StateVector& y, int wheel);
  ResetResult DescendIntoFoot(double t, StateVector& y, int wheel);
  // tyre slip on the ground or the top (rigid_slip_resets.cpp)
  ResetResult StartTyreSlip(double t, StateVector& y, int wheel);
  ResetResult EndTyreSlip(double t, StateVector& y, int wheel);
  // exact Coulomb rail friction (rigid_rail_resets.cpp)
  ResetResult ReverseRail(double t, StateVector& y, int wheel);
  ResetResult BreakAwayRail(double t, StateVector& y, int wheel);
  // the drivetrain's motor limit (rigid_motor_resets.cpp)
  ResetResult SaturateMotors(double t, StateVector& y, int wheel);
  ResetResult UnsaturateMotors(double t, StateVector& y, int wheel);
  // the compliant tyre on the step's corner (rigid_compliant_resets.cpp)
  ResetResult ReleaseCompliantCorner(double t, StateVector& y, int wheel);
  ResetResult CompliantOntoTop(double t, StateVector& y, int wheel);
  ResetResult CompliantOntoFace(double t, StateVector& y, int wheel);
  /// The wheel the compliant tyre carried (-1: none), its contact ended: the
  /// mode without it (SetMode), which each of the three resets then continues.
  int EndCompliantContact(StateVector& y);

 private:
  // rigid_resets.cpp
  bool Land(double t, StateVector& y, int wheel, Surface surface, EventKind kind);
  bool LandFrictional(double t, StateVector& y, int wheel, const Phase& all, int rolling, EventKind kind,
                      double e_before);
  bool Lift(double t, StateVector& y, int wheel);
  /// After a landing of `wheel` on `surface` and the consistent-set choice:
  /// a wheel the choice released (a plastic impact leaves it touching,
  /// airborne) is put on the surface exactly instead of at the located
  /// root's 1 nm inside it, positions only, so that its landing guard starts
  /// at +slack again and a push back into the surface is seen (rigid_resets.cpp).
  void PlaceReleasedWheel(StateVector& y, int wheel, const Phase& landing);
  // rigid_step_resets.cpp: a wheel meeting the step's corner or riser face
  bool LandOnStepReset(double t, StateVector& y, int wheel, Surface surface);
  // rigid_compliant_resets.cpp: with simulation.corner_landing = "compliant",
  // a wheel meeting the corner from the air starts the tyre's contact there
  // instead of the impact (true if it did).
  bool BeginCompliantLanding(double t, StateVector& y, int wheel);
  // rigid_foot_resets.cpp: the wheel wedged in the step's foot
  /// The plastic impact of `wheel` into the foot (entry (a): rolling into the
  /// riser on the ground; entry (b): sliding down the face to the ground), or
  /// of the other wheel landing while one is wedged (`wheel` then lands on
  /// `surface`). The rims turn at `rim_speed_mps`. False if no consistent impulse.
  bool LandInFoot(double t, StateVector& y, int wheel, Surface surface, double rim_speed_mps, EventKind kind);
  /// The rims' speed of the drive while a wheel is wedged or on the face: the
  /// sliding rims' (StepRimSpeed), or a rolling face wheel's own speed up it.
  double StepWheelRimSpeed(double t, const StateVector& y) const;
  /// SelectConsistentMode for a candidate with a wedged wheel: its two
  /// contacts are released one by one (foot -> face, foot -> ground).
  bool SelectFootMode(StateVector& y, const Phase& candidate, int exclude_wheel);
  /// Wedged with the drive done and pitch and slider at rest for settle_time:
  /// `*_blocked` (AfterStep); at the end of the run, wedged: `*_blocked` too.
  void CheckWedgedAtRest(double t, const StateVector& y);
  bool FinishWedged();
  bool SelectConsistentMode(StateVector& y, const Phase& candidate, int exclude_wheel, bool allow_skid);
  // rigid_slip_resets.cpp
  /// After a reset or at a restart: the tyre slip the current contact set
  /// takes, from the rims' speed before the reset (`rim_speed_mps`) and, if
  /// there is no slip velocity, from the rolling phase's friction need.
  void SettleTyreSlip(double t, const StateVector& y, double rim_speed_mps);
  /// The part of SettleTyreSlip for a driven wheel on the step's corner or
  /// face (robot.traction = "slip"): sliding in the direction of its slip
  /// velocity against the servo's rims, if it has one.
  void SettleStepSlide(double t, const StateVector& y, double rim_speed_mps);
  // rigid_motor_resets.cpp (a drivetrain torque limit; a no-op otherwise)
  /// After a reset or at a restart: the saturation the current mode takes,
  /// from the torque the profile needs there (a knot can raise it at once, a
  /// contact change can end the phases where the limit applies).
  void SettleMotors(double t, const StateVector& y);
  /// `p` with the saturation its own need takes at (pivot, y) under the drive
  /// a (SettleMotors' rule; the contact selection's candidates use it too).
  Phase WithMotorLimit(const Phase& p, Pivot pivot, const double* y, double accel) const;
  /// Logs a change of saturation (and warns once per saturation).
  void NoteMotorChange(double t, const Phase& before, const Phase& after);
  /// The guard evaluation's torque headroom at (t, c), for torque_margin.
  void NoteTorqueHeadroom(double t, const GuardContext& c);
  /// The contact solve's options for `p` at t: StepContactOptionsFor, with
  /// the speed servo's reference as the rim speed of a flat phase (the one
  /// SolvePhaseDynamics passes to SolveDynamics there; 0 without the servo).
  StepContactOptions SolveOptionsFor(const Phase& p, double t) const;
  // rigid_rail_resets.cpp (simulation.rail_friction_model = "coulomb"; no-ops otherwise)
  /// After every mode change: a free or stuck slider's rail state from its
  /// speed (sliding with the sign of delta', or, at rest on the rail with no
  /// direction chosen, RailAtRest); a slider at a stop or locked has none.
  void SettleRail(double t, StateVector& y);
  /// `p` with the slider at rest on the rail (delta' = 0): stuck if the force
  /// that holds it stays within mu |N| (and `allow_stick`), else sliding the
  /// way the rest of the forces push it; with the drive's a(t) at `t`.
  Phase RailAtRest(const Phase& p, Pivot pivot, const StateVector& y, bool allow_stick, double t) const;

  // rigid_triggers.cpp: the phased profile (profile.phases)
  double PlannedAccel(double t) const;
  /// DriveFinished() of the clock-timed profile or of the phases (rest criterion).
  bool PlannedDriveFinished(double t) const;
  /// Rim speed of a driven wheel sliding on the step (m/s): state_.step_rim
  /// carried forward by the planned drive.
  double StepRimSpeed(double t) const;
  /// The rims' speed a driven wheel on the step's corner or face slides
  /// against (m/s): with robot.traction = "slip" the speed servo's
  /// (RimSpeedNow, the same as the flat driven wheel's: one reference turns
  /// every driven rim), else StepRimSpeed; wedged in the foot, StepRimSpeed
  /// (foot_contact.hpp keeps its own). rigid_slip_resets.cpp.
  double StepSlideRimSpeed(double t) const;
  void EnterDrivePhase(int index, double t, const StateVector& y);
  void AdvanceDrivePhases(double t, StateVector& y);

  // rigid_run.cpp
  void SetInitialState();
  double DriveAccel(double t) const { return state_.held ? 0.0 : PlannedAccel(t); }
  bool DriveAheadAfter(double t) const;
  /// True once the robot has been at rest on the top (rest_criterion.hpp) for settle_time.
  bool AtRestLongEnough(double t, const StateVector& y);
  /// Before the climb, both wheels rolling on the ground, the drive
  /// finished and the robot not moving toward the step (X' <= 0): it will not
  /// reach it. Held for settle_time, the run ends `stalled` (or `*_blocked`
  /// for a wheel touching the riser).
  void CheckHaltedBeforeStep(double t, const StateVector& y);
  void UpdateHold(double t, StateVector& y);
  void SetMode(StateVector& y, const Mode& next);
  void Track(double t, const StateVector& y);
  /// Takes the friction requirements of the guard evaluations at or before
  /// the accepted time t into the peak (and the capped-friction warning).
  void CommitFriction(double t);
  stepsynth::Sample MakeSample(double t, const StateVector& y) const;
  /// The tyre force of the wheel on the corner under the compliant landing
  /// (simulation.corner_landing = "compliant") at (t, y) in the current mode,
  /// with the servo's reference where a servo drives the tyre: the wheel is in
  /// the air in the mode's rigid contacts, so its load and its motor's torque
  /// (r F_t, a driven wheel's) are the tyre's. Zero without such a wheel.
  CompliantCornerForce CornerTyre(double t, const double* y) const;
  void Finish();

  const Scenario& sc_;
  const RigidModel model_;
  const AccelerationProfile& profile_;
  SimState state_;
  /// The run's lazily evaluated scratch (mjData's lazy fields): caches whose
  /// contents are functions of the model and state_, kept only to spare work.
  /// Mutable because the const step functions fill them.
  struct Scratch {
    DynamicsCache dynamics;  ///< one contact solve shared by the rhs, the guards and the samples
    Dynamics uncached;       ///< Rhs's solve of a phase the cache does not keep
    /// The guards that apply in the phase and hold they were listed for
    /// (ActiveGuardsFor): Guards evaluates only these and Directions marks
    /// the others GuardDirection::kNone. Listed anew when the phase or the
    /// hold changes.
    ActiveGuards active;
    Phase active_phase;
    bool active_held = false;
    bool active_valid = false;
    std::size_t accel_segment = 0;  ///< PlannedAccel's hint into profile_'s knots
  };
  mutable Scratch scratch_;
  /// ServoReference's running minimum of w = start speed + VelocityChange:
  /// (time, min of w over [0, time]) at t = 0, at every knot and at every
  /// zero of a(t) inside a knot interval (where w can have a minimum), in
  /// time order; empty without the servo. Fixed at construction.
  std::vector<std::pair<double, double>> servo_minimum_;
  Result result_;
  RunLog log_{state_, result_};
};

}  // namespace stepsynth
