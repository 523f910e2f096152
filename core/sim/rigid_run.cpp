// The step functions of the rigid model's run (rigid_run.hpp): right-hand
// side, guards, restarts, tracking, samples, the initial state and the end.
#include "core/sim/rigid_run.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "core/sim/integrator_factory.hpp"
#include "core/model/rest_criterion.hpp"

namespace stepsynth {

Pivot PivotFor(const Phase& phase, Pivot current) {
  if (phase.RearTouches()) return Pivot::kRear;
  if (phase.FrontTouches()) return Pivot::kFront;
  return current;
}

int RollingDrivenWheel(const RigidModel& model, const Phase& phase) {
  if (phase.skid != Skid::kNone) return -1;
  for (int w = 0; w < 2; ++w)
    if (SurfaceOf(phase, w) != Surface::kNone && model.Driven(w == kRearWheel)) return w;
  return -1;
}

RigidRun::RigidRun(const Scenario& scenario) : sc_(scenario), model_(scenario), profile_(scenario.profile) {
  state_.drive.phases = &sc_.drive_phases;
}

bool PivotOnFlat(const Mode& mode) {
  const Surface s = mode.pivot == Pivot::kRear ? mode.phase.rear : mode.phase.front;
  return s == Surface::kGround || s == Surface::kTop;
}

int RigidRun::Rhs(double t, const double* y, double* ydot) {
  const Mode& m = state_.mode;
  // Slipping tyres: the drive's power follows from the rims' speed (not cached).
  // The cached solve is read in place, and the others go to a member (no
  // Dynamics is copied or zeroed per call).
  const Dynamics* solved = &scratch_.uncached;
  if (m.phase.StepContactWheel() >= 0)
    scratch_.uncached =
        SolvePhaseDynamics(model_, m.phase, m.pivot, DriveAccel(t), y, StepContactOptionsFor(model_));
  else if (m.phase.slip != Slip::kNone)
    scratch_.uncached = SolveDynamics(model_, m.phase, m.pivot, DriveAccel(t), y, state_.slip_rim.At(profile_, t));
  else
    solved = &scratch_.dynamics.Solve(model_, m.phase, m.pivot, DriveAccel(t), y);
  const Dynamics& d = *solved;
  if (!d.ok) return 1;
  for (int i = 0; i < 4; ++i) ydot[i] = y[4 + i];
  for (int i = 0; i < 4; ++i) ydot[4 + i] = d.qdd(i);
  // Coordinates a flat contact fixes outright stay exact; a wheel on the
  // step's corner constrains them only through the multiplier solve.
  if (PivotOnFlat(m)) ydot[kIz] = ydot[kIzDot] = 0.0;
  if (m.phase.ContactCount() == 2 && m.phase.StepContactWheel() < 0) ydot[kItheta] = ydot[kIthetaDot] = 0.0;
  if (m.phase.slider != SliderState::kFree) ydot[kIdelta] = ydot[kIdeltaDot] = 0.0;
  ydot[kIdriveWork] = d.drive_power;
  ydot[kIdissipated] = d.dissipation_power;
  return 0;
}

GuardContext RigidRun::ContextAt(double t, const double* y, bool solve) const {
  const double accel = DriveAccel(t);
  // The rim speed matters only to a driven wheel on the step's corner or face.
  const double step_rim = solve && state_.mode.phase.StepContactWheel() >= 0 ? StepRimSpeed(t) : 0.0;
  GuardContext c = solve ? MakeGuardContext(model_, sc_.simulation, state_, t, y, accel, step_rim, &scratch_.dynamics)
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
}

void RigidRun::AfterStep(double t, const double* y, StepStatus) {
  CommitFriction(t);
  std::copy(y, y + kStateSize, state_.y.begin());
  state_.t = t;
  Track(t, state_.y);
  if (AtRestLongEnough(t, state_.y)) state_.stopped = true;
  CheckHaltedBeforeStep(t, state_.y);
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
    // wheel depends on X' too, so it is re-projected.
    y[kIxDot] = 0.0;
    ProjectOntoStepContact(model_, ph, state_.mode.pivot, y.data());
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

Sample RigidRun::MakeSample(double t, const StateVector& y) const {
  const Mode& m = state_.mode;
  StateVector yr = y;
  ChangePivot(model_, m.pivot, Pivot::kRear, yr.data());
  const double a = DriveAccel(t);
  const Dynamics d =
      SolvePhaseDynamics(model_, m.phase, m.pivot, a, y.data(), StepContactOptionsFor(model_),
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
  s.traction_n = d.traction;
  s.friction_required = std::min(d.friction_required, kFrictionCap);
  s.front_clearance_m = model_.step.HasStep() ? model_.step.Clearance(wh.front.x, wh.front.z) : kInf;
  s.rear_clearance_m = model_.step.HasStep() ? model_.step.Clearance(wh.rear.x, wh.rear.z) : kInf;
  s.energy_j = MechanicalEnergy(model_, m.pivot, y.data());
  s.drive_work_j = y[kIdriveWork];
  s.dissipated_j = y[kIdissipated] + state_.impact_loss;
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
  result_.peaks = state_.tracker.peaks;
  result_.peaks.friction_required_max = state_.friction_max;
  result_.margins.traction_margin = sc_.robot.tire_friction - state_.friction_max;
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
