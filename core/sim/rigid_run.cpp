// The step functions of the rigid model's run (rigid_run.hpp): right-hand
// side, guards, restarts, tracking, samples, the initial state and the end.
#include "core/sim/rigid_run.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <fmt/format.h>

#include "core/model/compliant_corner.hpp"
#include "core/model/drivetrain.hpp"
#include "core/sim/integrator_factory.hpp"
#include "core/model/rest_criterion.hpp"

namespace stepsynth {

Pivot PivotFor(const Phase& phase, Pivot current) {
  if (phase.RearTouches()) return Pivot::kRear;
  if (phase.FrontTouches()) return Pivot::kFront;
  return current;
}

int RollingDrivenWheel(const RigidModel& model, const Phase& phase) {
  // Wedged in the step's foot, every axle is at rest and the driven tyres slide.
  if (phase.skid != Skid::kNone || phase.FootWheel() >= 0) return -1;
  for (int w = 0; w < 2; ++w)
    if (SurfaceOf(phase, w) != Surface::kNone && model.Driven(w == kRearWheel)) return w;
  return -1;
}

RigidRun::RigidRun(const Scenario& scenario) : sc_(scenario), model_(scenario), profile_(scenario.profile) {
  state_.drive.phases = &sc_.drive_phases;
  if (model_.drivetrain.servo) {
    // Where w = v0 + VelocityChange can have its least values: t = 0, the
    // knots, and the zeros of a inside a knot interval (a is linear there).
    std::vector<double> times{0.0};
    const auto& knots = profile_.knots();
    for (std::size_t i = 0; i < knots.size(); ++i) {
      if (knots[i].time_s > 0.0) times.push_back(knots[i].time_s);
      if (i + 1 == knots.size()) break;
      const double a0 = knots[i].accel_mps2, a1 = knots[i + 1].accel_mps2;
      if (a0 * a1 < 0.0) {
        const double tz = knots[i].time_s + a0 / (a0 - a1) * (knots[i + 1].time_s - knots[i].time_s);
        if (tz > 0.0) times.push_back(tz);
      }
    }
    std::sort(times.begin(), times.end());
    double least = std::numeric_limits<double>::infinity();
    for (double ts : times) {
      least = std::min(least, sc_.start_speed_mps + profile_.VelocityChange(ts));
      servo_minimum_.emplace_back(ts, least);
    }
  }
}

bool PivotOnFlat(const Mode& mode) {
  const Surface s = mode.pivot == Pivot::kRear ? mode.phase.rear : mode.phase.front;
  return s == Surface::kGround || s == Surface::kTop;
}

int RigidRun::Rhs(double t, const double* y, double* ydot) { return RhsAtAccel(t, DriveAccel(t), y, ydot); }

int RigidRun::RhsAtAccel(double t, double accel, const double* y, double* ydot) {
  const Mode& m = state_.mode;
  // Slipping tyres: the drive's power follows from the rims' speed (not cached).
  // The cached solve is read in place, and the others go to a member (no
  // Dynamics is copied or zeroed per call).
  const Dynamics* solved = &scratch_.uncached;
  if (m.phase.StepContactWheel() >= 0) {
    StepContactOptions o = StepContactOptionsFor(model_);
    // The rims' speed splits the motor's power from the slip loss (wedged in
    // the foot; with robot.traction = "slip", of any slipping driven tyre).
    if (m.phase.FootWheel() >= 0 || model_.tyre_slip) o.rim_speed_mps = StepSlideRimSpeed(t);
    scratch_.uncached = SolvePhaseDynamics(model_, m.phase, m.pivot, accel, y, o);
  } else if (m.phase.slip != Slip::kNone)
    scratch_.uncached = SolveDynamics(model_, m.phase, m.pivot, accel, y, state_.slip_rim.At(profile_, t));
  else
    solved = &scratch_.dynamics.Solve(model_, m.phase, m.pivot, accel, y, ServoReference(t));
  const Dynamics& d = *solved;
  if (!d.ok) return 1;
  for (int i = 0; i < 4; ++i) ydot[i] = y[4 + i];
  for (int i = 0; i < 4; ++i) ydot[4 + i] = d.qdd(i);
  // Coordinates a flat contact fixes outright stay exact; a wheel on the
  // step's corner constrains them only through the multiplier solve.
  if (PivotOnFlat(m)) ydot[kIz] = ydot[kIzDot] = 0.0;
  if (m.phase.ContactCount() == 2 && m.phase.StepContactWheel() < 0) ydot[kItheta] = ydot[kIthetaDot] = 0.0;
  if (m.phase.slider != SliderState::kFree) ydot[kIdelta] = ydot[kIdeltaDot] = 0.0;
  if (const int fw = m.phase.FootWheel(); fw >= 0) {
    // Wedged: the wedged axle is at rest; with both wheels touching, every axle.
    const bool locked = m.phase.ContactCount() == 2;
    if (locked || (fw == kRearWheel) == (m.pivot == Pivot::kRear)) ydot[kIx] = ydot[kIz] = ydot[kIxDot] = ydot[kIzDot] = 0.0;
    if (locked) ydot[kItheta] = ydot[kIthetaDot] = 0.0;
  }
  ydot[kIdriveWork] = d.drive_power;
  ydot[kIdissipated] = d.dissipation_power;
  return 0;
}

GuardContext RigidRun::ContextAt(double t, const double* y, bool solve) const {
  const double accel = DriveAccel(t);
  // The rim speed matters only to a driven wheel on the step's corner or face.
  const double step_rim = solve && state_.mode.phase.StepContactWheel() >= 0 ? StepSlideRimSpeed(t) : 0.0;
  GuardContext c = solve ? MakeGuardContext(model_, sc_.simulation, state_, t, y, accel, step_rim, &scratch_.dynamics,
                                            ServoReference(t))
                         : MakeStateGuardContext(model_, sc_.simulation, state_, t, y, accel);
  if (state_.mode.phase.slip != Slip::kNone) c.slip_rim_speed = state_.slip_rim.At(profile_, t);
  return c;
}

int RigidRun::Guards(double t, const double* y, double* g) {
  const GuardContext c = ContextAt(t, y, true);
  // The integrator evaluates the guards at every step's end (and at points
  // inside steps while locating roots): note the friction requirement here
  // rather than solving the dynamics once more per step; AfterStep keeps the
  // evaluations up to the accepted time.
  if (c.has_dynamics) state_.friction_seen.emplace_back(t, c.dynamics.friction_required);
  NoteTorqueHeadroom(t, c);  // drivetrain torque limit only
  const int tyre_wheel = state_.mode.phase.CompliantWheel();
  const bool driven_tyre = tyre_wheel >= 0 && model_.Driven(tyre_wheel == kRearWheel);
  if (c.has_dynamics || driven_tyre) {
    const double r = model_.wheel_radius;
    double rear = c.has_dynamics ? r * c.dynamics.rear_traction : 0.0;
    double front = c.has_dynamics ? r * c.dynamics.front_traction : 0.0;
    // A driven wheel on its compliant tyre: its motor's torque is the tyre's.
    if (driven_tyre) (tyre_wheel == kRearWheel ? rear : front) += r * CornerTyre(t, y).tangential_n;
    // Wheel speeds relative to the body as WheelSpeed gives them, from the context's kinematics.
    state_.drive_seen.push_back(
        {t, rear, front, c.wheels.rear.vx / r + y[kIthetaDot], c.wheels.front.vx / r + y[kIthetaDot]});
  }
  // The others do not apply in this mode and hold: their value is off.
  const auto& table = RigidGuardTable();
  std::fill_n(g, kGuardCount, kInactiveGuard);
  const ActiveGuards& active = CurrentActiveGuards();
  for (int k = 0; k < active.count; ++k) {
    const GuardSpec& spec = table[active.index[k]];
    g[active.index[k]] = spec.value(c, spec.wheel);
  }
  return 0;
}

const ActiveGuards& RigidRun::CurrentActiveGuards() const {
  Scratch& s = scratch_;
  if (!(s.active_valid && s.active_held == state_.held && s.active_phase == state_.mode.phase)) {
    s.active = ActiveGuardsFor(model_, state_);
    s.active_phase = state_.mode.phase, s.active_held = state_.held, s.active_valid = true;
  }
  return s.active;
}

double RigidRun::GuardValue(int guard, double t, const double* y) const {
  const ActiveGuards& active = CurrentActiveGuards();
  bool applies = false;
  for (int k = 0; k < active.count && !applies; ++k) applies = active.index[k] == guard;
  if (!applies) return kInactiveGuard;
  const GuardSpec& spec = RigidGuardTable()[guard];
  return spec.value(ContextAt(t, y, spec.needs_dynamics), spec.wheel);
}

int RigidRun::GuardsOf(double t, const double* y, const std::vector<int>& which, double* g) {
  const auto& table = RigidGuardTable();
  for (int i : which)
    if (table[i].needs_dynamics) return Guards(t, y, g);
  // No contact solve, so no friction requirement is noted here: the root
  // search's inner points add nothing to the step ends' and the roots'.
  // `which` holds guards the integrator scans, so guards that apply.
  const GuardContext c = ContextAt(t, y, false);
  for (int i : which) g[i] = table[i].value(c, table[i].wheel);
  return 0;
}

GuardDirections RigidRun::Directions() const {
  GuardDirections dir(kGuardCount, GuardDirection::kNone);
  const ActiveGuards& active = CurrentActiveGuards();
  for (int k = 0; k < active.count; ++k) {
    const GuardSpec& spec = RigidGuardTable()[active.index[k]];
    dir[active.index[k]] = spec.direction(state_.mode);
  }
  return dir;
}

double RigidRun::NextStop(double t) const {
  const double stop = std::min(sc_.simulation.duration_s, state_.drive.NextStop(t));
  for (double k : profile_.BreakpointsBetween(t, stop)) {
    if (k > t + 1e-12) return std::min(stop, k);
  }
  return stop;
}

void RigidRun::BeforeRestart(double t, double* y) {
  std::copy(y, y + kStateSize, state_.y.begin());
  AdvanceDrivePhases(t, state_.y);
  UpdateHold(t, state_.y);
  SettleTyreSlip(t, state_.y, RimSpeedNow(state_, profile_, t));  // a profile knot can change the friction need
  SettleRail(t, state_.y);  // likewise the force that holds a stuck slider
  SettleMotors(t, state_.y);  // and the torque the motors must give (drivetrain torque limit only)
  std::copy(state_.y.begin(), state_.y.end(), y);
}

void RigidRun::CommitFriction(double t) {
  for (const auto& [ts, required] : state_.friction_seen) {
    if (ts > t + 1e-12) continue;  // past the root that ended the step
    if (required > kFrictionCap) {
      result_.AddWarning(WarningKind::kFrictionCapped, ts,
                         fmt::format("drive force at (near) zero load: friction requirement {:.3g} "
                                     "reported as {}",
                                     required, kFrictionCap));
    }
    state_.friction_max = std::max(state_.friction_max, std::min(required, kFrictionCap));
  }
  state_.friction_seen.clear();
  for (const auto& [ts, headroom] : state_.torque_seen)
    if (ts <= t + 1e-12) state_.torque_headroom_min = std::min(state_.torque_headroom_min, headroom);
  state_.torque_seen.clear();
  Peaks& pk = result_.peaks;
  for (const SimState::DriveSeen& d : state_.drive_seen) {
    if (d.t > t + 1e-12) continue;
    pk.rear_torque_max_nm = std::max(pk.rear_torque_max_nm, std::abs(d.rear_torque));
    pk.front_torque_max_nm = std::max(pk.front_torque_max_nm, std::abs(d.front_torque));
    pk.rear_wheel_speed_max_radps = std::max(pk.rear_wheel_speed_max_radps, std::abs(d.rear_speed));
    pk.front_wheel_speed_max_radps = std::max(pk.front_wheel_speed_max_radps, std::abs(d.front_speed));
    pk.drive_power_max_w = std::max(pk.drive_power_max_w, d.rear_torque * d.rear_speed + d.front_torque * d.front_speed);
  }
  state_.drive_seen.clear();
}

void RigidRun::AfterStep(double t, const double* y, StepStatus) {
  CommitFriction(t);
  std::copy(y, y + kStateSize, state_.y.begin());
  state_.t = t;
  Track(t, state_.y);
  if (AtRestLongEnough(t, state_.y)) state_.stopped = true;
  CheckHaltedBeforeStep(t, state_.y);
  CheckWedgedAtRest(t, state_.y);
}

void RigidRun::CheckHaltedBeforeStep(double t, const StateVector& y) {
  const Phase& ph = state_.mode.phase;
  const SimulationOptions& o = sc_.simulation;
  StateVector yr = y;
  ChangePivot(model_, state_.mode.pivot, Pivot::kRear, yr.data());
  // Both wheels rolling on the ground with no drive left: the driven
  // axle's acceleration is the profile's, 0, so its speed stays what it is
  // whatever the slider does (and with both wheels down the pitch is fixed).
  // A robot at rest or rolling away from the step never reaches it again: it
  // has stalled (test RigidRun.ARobotRollingBackFromTheStepWithNoDriveLeftHasStalled).
  // Only on the ground: a robot rolling back in STRADDLE rolls its front
  // wheel off the top's edge, `fell_back`.
  const bool flat = ph.rear == Surface::kGround && ph.front == Surface::kGround && ph.skid == Skid::kNone &&
                    ph.slip == Slip::kNone;
  const bool halted = !state_.top_time && model_.step.HasStep() && flat &&
                      (PlannedDriveFinished(t) || (state_.held && !DriveAheadAfter(t))) && yr[kIxDot] <= 0.0;
  if (!halted) {
    state_.halt_since.reset();
    return;
  }
  if (!state_.halt_since) state_.halt_since = t;
  if (t < *state_.halt_since + o.settle_time_s - 1e-12) return;
  const BothWheels wh = ComputeWheels(model_, state_.mode.pivot, y.data());
  const WheelKinematics* wk[2] = {&wh.rear, &wh.front};
  for (int w = 0; w < 2; ++w) {
    if (wk[w]->x >= model_.step.riser_x_m || model_.step.GapToStep(wk[w]->x, wk[w]->z) > 1e-6) continue;
    log_.Terminate(w == kRearWheel ? Outcome::kRearBlocked : Outcome::kFrontBlocked,
                   fmt::format("the drive finished and the robot is at rest from t = {:.3f} s with its {} wheel "
                               "against the riser",
                               *state_.halt_since, WheelName(w)));
    return;
  }
  log_.Terminate(Outcome::kStalled,
                 fmt::format("the drive finished and from t = {:.3f} s the robot {} before the step",
                             *state_.halt_since, yr[kIxDot] < 0.0 ? "rolls back, away from it," : "is at rest"));
}

bool RigidRun::AtRestLongEnough(double t, const StateVector& y) {
  if (!state_.top_time) return false;
  StateVector yr = y;
  ChangePivot(model_, state_.mode.pivot, Pivot::kRear, yr.data());
  const bool drive_done = PlannedDriveFinished(t) || (state_.held && !DriveAheadAfter(t));
  const RestQuery query{state_.mode.phase, drive_done, yr[kItheta], yr[kIthetaDot], yr[kIdelta], yr[kIdeltaDot]};
  if (!CheckAtRest(sc_, query, false).at_rest) {
    state_.rest_since.reset();
    state_.rest_unmet = query;
    return false;
  }
  if (!state_.rest_since) state_.rest_since = t;
  return t >= *state_.rest_since + sc_.simulation.settle_time_s - 1e-12;
}

namespace {
/// The guard table in priority order.
const std::vector<const GuardSpec*>& ByPriority() {
  static const std::vector<const GuardSpec*> order = [] {
    std::vector<const GuardSpec*> o;
    for (const GuardSpec& s : RigidGuardTable()) o.push_back(&s);
    std::sort(o.begin(), o.end(), [](auto* a, auto* b) { return a->priority < b->priority; });
    return o;
  }();
  return order;
}
}  // namespace

bool RigidRun::HandleRoots(double t, double* y, const std::vector<int>& fired) {
  state_.t = t;
  std::copy(y, y + kStateSize, state_.y.begin());
  const double rim_before = RimSpeedNow(state_, profile_, t);  // an impact can change the axle's speed, not the rims'
  bool restart = false;
  for (const GuardSpec* spec : ByPriority()) {
    if (!fired[static_cast<int>(spec->id)]) continue;
    const ResetResult r = (this->*(spec->reset))(t, state_.y, spec->wheel);
    if (r == ResetResult::kPass) continue;
    restart = r == ResetResult::kHandledRestart;
    break;
  }
  // A trigger whose root came with another event that was reset first fires
  // now; one that fired inside a reset (a contact event) changes the stop times.
  if (fired[static_cast<int>(GuardId::kDriveTrigger)] && state_.drive.armed) TriggerNow(state_.drive, t);
  restart = std::exchange(state_.drive.needs_restart, false) || restart;
  if (restart && !state_.finished) SettleTyreSlip(t, state_.y, rim_before);
  if (restart && !state_.finished) SettleMotors(t, state_.y);
  std::copy(state_.y.begin(), state_.y.end(), y);
  return restart;
}

bool RigidRun::HandleStop(double t, double*) {
  const SimulationOptions& o = sc_.simulation;
  if (t >= o.duration_s - 1e-12) {
    state_.stopped = true;
    return false;
  }
  return true;  // a profile knot: a(t) has a kink
}

void RigidRun::AfterReset(double t, const double* y) {
  std::copy(y, y + kStateSize, state_.y.begin());
  Track(t, state_.y);
  result_.trajectory.push_back(MakeSample(t, state_.y));
}

void RigidRun::Sample(double t, const double* y) {
  StateVector ys;
  std::copy(y, y + kStateSize, ys.begin());
  result_.trajectory.push_back(MakeSample(t, ys));
}

bool RigidRun::DriveAheadAfter(double t) const {
  if (state_.drive.Active()) return state_.drive.DrivesAheadFrom();
  for (const auto& k : profile_.knots())
    if (k.time_s >= t && k.accel_mps2 > 0.0) return true;
  return !profile_.knots().empty() && profile_.knots().back().accel_mps2 > 0.0;
}

/// Releases the brake hold when the profile drives forward again or no driven wheel touches.
void RigidRun::UpdateHold(double t, StateVector& y) {
  // A brake stops the driven axle but does not drive it backwards: a driven
  // pivot on the step top that an impact left at rest or rolling back while
  // the profile brakes is held at once (the stall guard sees only a forward
  // speed falling through 0); without this, the braking profile drove the
  // front off the top's edge (`fell_back`) in 4 of the 0.5 g design's
  // sampled wedge runs that MuJoCo climbs (docs/physics-crosscheck.md). On
  // the ground the rule is not applied: it would change runs that roll back
  // and stall (RigidRun.ARobotRollingBackFromTheStepWithNoDriveLeftHasStalled).
  const Surface pivot_surface = state_.mode.pivot == Pivot::kRear ? state_.mode.phase.rear : state_.mode.phase.front;
  if (!state_.held && !state_.finished && PlannedAccel(t) < 0.0 && pivot_surface == Surface::kTop &&
      RollingDrivenWheel(model_, state_.mode.phase) >= 0 && y[kIxDot] <= 0.0 &&
      model_.Driven(state_.mode.pivot == Pivot::kRear)) {
    state_.held = true;
    log_.Event(t, EventKind::kBrakeHold, Side::kNone, state_.mode.phase, state_.mode.phase);
  }
  if (!state_.held) return;
  const Phase& ph = state_.mode.phase;
  if (PlannedAccel(t) > 0.0 || RollingDrivenWheel(model_, ph) < 0) {
    state_.held = false;
    state_.slip_rim = RimSpeed{t, 0.0};  // the rims start again from rest
    log_.Event(t, EventKind::kBrakeRelease, Side::kNone, ph, ph);
  } else if (ph.ContactCount() > 0 && PivotOnFlat(state_.mode)) {
    // The pivot's X' is a free coordinate only on a flat surface. On the
    // step's corner or face its velocity is tied to that contact: zeroing X'
    // there would drive the wheel into the corner at the tangent's slope
    // times its speed, and near the corner's height (where the corner's force
    // and the held tyre's become collinear and grow without bound) the drift
    // makes the bookkept drive work diverge. A step contact of the other
    // wheel depends on X' too, so it is re-projected. The energy the held
    // brake takes out (or puts in) by that is its work: booked as drive work,
    // so E - W + D stays constant (an axle that an impact left moving while
    // held, e.g. the front on the top after the rear's face landing, issue 26).
    const double e_before = MechanicalEnergy(model_, state_.mode.pivot, y.data());
    y[kIxDot] = 0.0;
    ProjectOntoStepContact(model_, ph, state_.mode.pivot, y.data());
    y[kIdriveWork] += MechanicalEnergy(model_, state_.mode.pivot, y.data()) - e_before;
  }
}

void RigidRun::SetMode(StateVector& y, const Mode& next) {
  ChangePivot(model_, state_.mode.pivot, next.pivot, y.data());
  state_.mode = next;
  const Phase& ph = next.phase;
  // Make the constrained coordinates exact so no guard drifts.
  if (ph.ContactCount() > 0 && PivotOnFlat(next)) {
    const Surface s = next.pivot == Pivot::kRear ? ph.rear : ph.front;
    y[kIz] = model_.wheel_radius + (s == Surface::kTop ? model_.step.height_m : 0.0);
    y[kIzDot] = 0.0;
  }
  ProjectOntoStepContact(model_, ph, next.pivot, y.data());
  if (ph.ContactCount() == 2 && ph.StepContactWheel() < 0) {
    y[kItheta] = ph.front == ph.rear ? 0.0 : std::asin(model_.step.height_m / model_.wheelbase);
    y[kIthetaDot] = 0.0;
  }
  if (ph.slider == SliderState::kAtRearStop) y[kIdelta] = model_.delta_rear_stop, y[kIdeltaDot] = 0.0;
  if (ph.slider == SliderState::kAtFrontStop) y[kIdelta] = model_.delta_front_stop, y[kIdeltaDot] = 0.0;
  if (ph.slider == SliderState::kLocked) y[kIdeltaDot] = 0.0;
  if (ph.ContactCount() == 2 && ph.rear == Surface::kTop && !state_.top_time) state_.top_time = state_.t;
  SettleRail(state_.t, y);
  // The compliant tyre's force enters the flat phases' solve only
  // (phase_dynamics.cpp); a wheel on the step's corner, face or foot beside it
  // would need it in the multiplier solve too. Never met on a step up (the
  // wheelbase exceeds 2 r): a failure, not a silent wrong force.
  if (ph.compliant != CompliantCorner::kNone && ph.StepContactWheel() >= 0)
    log_.Terminate(Outcome::kSolverFailure,
                   fmt::format("simulation.corner_landing = \"compliant\": a wheel on the step ({}) while the "
                               "other's tyre is on the corner is not modelled",
                               ph.Name()));
}

void RunLog::Event(double t, EventKind kind, Side side, const Phase& from, const Phase& to, double energy_loss) {
  result.events.push_back(stepsynth::Event{t, kind, side, from, to, energy_loss, {}});
  NoteEventForTriggers(state.drive, t, kind, side);
}

void RunLog::Terminate(Outcome outcome, const std::string& message) {
  if (state.finished) return;
  result.outcome = outcome, result.message = message;
  state.finished = true;
}

void RigidRun::Track(double t, const StateVector& y) {
  RunTracker& tr = state_.tracker;
  tr.Pose(t, y[kItheta], y[kIdelta]);
  tr.Travel(std::min(model_.delta_rear_stop - y[kIdelta], y[kIdelta] - model_.delta_front_stop));
  if (!model_.step.HasStep()) return;
  const BothWheels wh = ComputeWheels(model_, state_.mode.pivot, y.data());
  const WheelKinematics* wk[2] = {&wh.rear, &wh.front};
  for (int w = 0; w < 2; ++w)
    if (wk[w]->x <= model_.step.riser_x_m) tr.Clearance(w, model_.step.Clearance(wk[w]->x, wk[w]->z));
  const Phase& ph = state_.mode.phase;
  if (ph.front == Surface::kTop && !ph.RearTouches() && wh.rear.z - model_.wheel_radius > model_.step.height_m)
    state_.rear_rose_above_top = true;
}

CompliantCornerForce RigidRun::CornerTyre(double t, const double* y) const {
  const Mode& m = state_.mode;
  if (m.phase.CompliantWheel() < 0) return CompliantCornerForce{};
  return CompliantCornerContact(model_, m.phase, m.pivot, y, model_.drivetrain.servo ? ServoReference(t) : 0.0);
}

Sample RigidRun::MakeSample(double t, const StateVector& y) const {
  const Mode& m = state_.mode;
  StateVector yr = y;
  ChangePivot(model_, m.pivot, Pivot::kRear, yr.data());
  const double a = DriveAccel(t);
  const Dynamics d =
      SolvePhaseDynamics(model_, m.phase, m.pivot, a, y.data(), SolveOptionsFor(m.phase, t),
                         &scratch_.dynamics.workspace());
  const BothWheels wh = ComputeWheels(model_, m.pivot, y.data());
  constexpr double kInf = RunTracker::kInf;
  stepsynth::Sample s;
  s.t_s = t;
  s.x_m = yr[kIx], s.z_m = yr[kIz], s.theta_rad = yr[kItheta], s.theta_dot_radps = yr[kIthetaDot];
  s.delta_m = yr[kIdelta], s.delta_dot_mps = yr[kIdeltaDot], s.speed_mps = yr[kIxDot];
  s.drive_accel_mps2 = a;
  s.phase = m.phase;
  s.rear_load_n = d.rear_load, s.front_load_n = d.front_load;
  const int tyre_wheel = m.phase.CompliantWheel();
  const CompliantCornerForce tyre = CornerTyre(t, y.data());
  s.traction_n = d.traction;
  s.friction_required = std::min(d.friction_required, kFrictionCap);
  s.front_clearance_m = model_.step.HasStep() ? model_.step.Clearance(wh.front.x, wh.front.z) : kInf;
  s.rear_clearance_m = model_.step.HasStep() ? model_.step.Clearance(wh.rear.x, wh.rear.z) : kInf;
  s.energy_j = MechanicalEnergy(model_, m.pivot, y.data());
  s.drive_work_j = y[kIdriveWork];
  s.dissipated_j = y[kIdissipated] + state_.impact_loss;
  s.rear_torque_nm = model_.wheel_radius * d.rear_traction;
  s.front_torque_nm = model_.wheel_radius * d.front_traction;
  // A tyre on the corner under the compliant force: its load is that force
  // (the contact solve has the wheel in the air), and a driven wheel's motor
  // torque is r F_t.
  if (tyre_wheel >= 0) {
    (tyre_wheel == kRearWheel ? s.rear_load_n : s.front_load_n) = tyre.normal_n;
    if (model_.Driven(tyre_wheel == kRearWheel))
      (tyre_wheel == kRearWheel ? s.rear_torque_nm : s.front_torque_nm) += model_.wheel_radius * tyre.tangential_n;
  }
  s.rear_wheel_speed_radps = WheelSpeed(model_, m.pivot, y.data(), kRearWheel);
  s.front_wheel_speed_radps = WheelSpeed(model_, m.pivot, y.data(), kFrontWheel);
  return s;
}

void RigidRun::SetInitialState() {
  StateVector& y = state_.y;
  const InitialState& ini = sc_.initial;
  Phase phase;
  phase.slider = sc_.slider.locked ? SliderState::kLocked : SliderState::kFree;
  if (!sc_.slider.locked) {
    // On a stop only when not leaving it (moving into it is rejected by
    // CheckInitial): a slider moving off the stop starts free.
    if (ini.delta_m >= model_.delta_rear_stop && ini.delta_dot_mps >= 0.0) phase.slider = SliderState::kAtRearStop;
    if (ini.delta_m <= model_.delta_front_stop && ini.delta_dot_mps <= 0.0) phase.slider = SliderState::kAtFrontStop;
  }
  Pivot pivot = Pivot::kRear;
  if (ini.theta_rad == 0.0 && ini.theta_dot_radps == 0.0) {
    phase.rear = phase.front = Surface::kGround;
  } else if (ini.theta_rad > 0.0 || (ini.theta_rad == 0.0 && ini.theta_dot_radps > 0.0)) {
    phase.rear = Surface::kGround, phase.front = Surface::kNone;
  } else {
    phase.rear = Surface::kNone, phase.front = Surface::kGround;
    pivot = Pivot::kFront;
  }
  y[kIx] = pivot == Pivot::kRear ? 0.0 : model_.wheelbase * std::cos(ini.theta_rad);
  y[kIz] = model_.wheel_radius;
  y[kItheta] = ini.theta_rad;
  y[kIdelta] = ini.delta_m;
  y[kIxDot] = sc_.start_speed_mps;
  y[kIthetaDot] = ini.theta_dot_radps;
  y[kIdeltaDot] = ini.delta_dot_mps;
  state_.mode = Mode{phase, pivot};
  state_.slip_rim = RimSpeed{0.0, sc_.start_speed_mps};
  SetMode(y, state_.mode);
  state_.tracker.Pose(0.0, y[kItheta], y[kIdelta]);
  // A motor that cannot give the profile's start: saturated before the
  // contacts are chosen (at its limit the front need not lift; a drivetrain
  // torque limit only).
  SettleMotors(0.0, y);
  // A start that is already inconsistent (e.g. a wheelie at t = 0).
  const Phase start = state_.mode.phase;
  SelectConsistentMode(y, start, -1, true);
  if (!(state_.mode.phase == start))
    log_.Event(0.0, EventKind::kInitialContact, Side::kNone, start, state_.mode.phase);
  if (state_.drive.Active()) EnterDrivePhase(0, 0.0, y);
  Track(0.0, y);
}

void RigidRun::Finish() {
  const double t = state_.t;
  CommitFriction(t);
  const StateVector& y = state_.y;
  result_.end_time_s = t;
  if (!state_.finished && result_.margins_known) {
    state_.finished = true;
    const BothWheels wh = ComputeWheels(model_, state_.mode.pivot, y.data());
    const bool over = wh.rear.x >= model_.step.riser_x_m && wh.front.x >= model_.step.riser_x_m;
    const auto& top = state_.top_time;
    const auto& rest = state_.rest_since;
    if (top && over && rest && t >= *rest + sc_.simulation.settle_time_s - 1e-9) {
      result_.outcome = Outcome::kClimbed;
      result_.rest_time_s = *rest;
      result_.message = fmt::format("at rest on the step top from t = {:.3f} s (on the top since t = {:.3f} s)",
                                    *rest, *top);
    } else if (top && over) {
      result_.outcome = Outcome::kTimeout;
      result_.message = fmt::format(
          "on the step top since t = {:.3f} s but not at rest when the run ended at {:.3f} s ({})", *top, t,
          state_.rest_unmet ? CheckAtRest(sc_, *state_.rest_unmet).unmet : "not both wheels on the step top");
    } else if (FinishWedged()) {
    } else if (state_.held) {
      result_.outcome = Outcome::kStalled, result_.message = "the brake holds the robot at rest before the step";
    } else if (state_.mode.phase.ContactCount() == 0) {
      result_.outcome = Outcome::kAirborne, result_.message = "no wheel touches at the end of the run";
    } else {
      result_.outcome = Outcome::kTimeout, result_.message = "the run ended without climbing or failing";
    }
  }
  if (result_.trajectory.empty() || result_.trajectory.back().t_s < t) result_.trajectory.push_back(MakeSample(t, y));
  state_.tracker.WriteMargins(sc_.simulation, result_.margins);
  const Peaks drive_peaks = result_.peaks;  // the motors' peaks, kept by CommitFriction
  result_.peaks = state_.tracker.peaks;
  result_.peaks.friction_required_max = state_.friction_max;
  result_.peaks.rear_torque_max_nm = drive_peaks.rear_torque_max_nm;
  result_.peaks.front_torque_max_nm = drive_peaks.front_torque_max_nm;
  result_.peaks.rear_wheel_speed_max_radps = drive_peaks.rear_wheel_speed_max_radps;
  result_.peaks.front_wheel_speed_max_radps = drive_peaks.front_wheel_speed_max_radps;
  result_.peaks.drive_power_max_w = drive_peaks.drive_power_max_w;
  result_.margins.traction_margin = sc_.robot.tire_friction - state_.friction_max;
  if (model_.drivetrain.torque_limited) result_.margins.torque_margin_nm = state_.torque_headroom_min;
}

Result RigidRun::Execute(HybridSystem& system) {
  SetInitialState();
  const SimulationOptions& o = sc_.simulation;
  LoopLimits limits{o.max_events, o.max_steps, o.max_wall_time_s, o.sample_rate_hz,
                    o.integrator != IntegratorKind::kEuler};
  std::vector<double> y(state_.y.begin(), state_.y.end());
  double t = 0.0;
  const std::unique_ptr<Integrator> integrator = MakeIntegrator(o, kStateSize, kGuardCount, &system);
  RunEventLoop(system, *integrator, limits, t, y);
  result_.solver = integrator->Stats();
  state_.t = t;
  std::copy(y.begin(), y.end(), state_.y.begin());
  Finish();
  return result_;
}

}  // namespace stepsynth
