// Exact Coulomb friction of the slider on its rail (simulation.rail_friction_model
// = "coulomb", docs/model.md "Exact Coulomb rail friction"): the resets of the guard table's
// rail_reversal and rail_breakaway, and the rail state every mode change
// settles. With the default smoothed friction all of this is inactive.
//
// Why: the smoothed friction mu |N| tanh(delta' / 1e-4 m/s) turns over within
// a fraction of a millisecond at every reversal of the slider, which an
// explicit integrator can only cross in many short, often rejected steps
// (docs/performance.md). The exact law replaces each turn-over by one event.
#include <cmath>

#include "core/model/corner_phase.hpp"
#include "core/sim/rigid_run.hpp"

namespace stepsynth {
namespace {

/// A slider speed this small at a mode change is a slider at rest on the rail
/// (the speed at a located root of delta' is round-off), m/s.
constexpr double kRailAtRest_mps = 1e-12;

RailSlide SlideOf(double delta_dot) { return delta_dot > 0.0 ? RailSlide::kForward : RailSlide::kBackward; }

}  // namespace

Phase RigidRun::RailAtRest(const Phase& p, Pivot pivot, const StateVector& y, bool allow_stick, double t) const {
  const double a = DriveAccel(t);
  const StepContactOptions options = SolveOptionsFor(p, t);
  Phase stuck = p;
  stuck.slider = SliderState::kStuck;
  stuck.rail = RailSlide::kSmoothed;
  if (allow_stick) {
    const Dynamics d = SolvePhaseDynamics(model_, stuck, pivot, a, y.data(), options);
    if (d.ok && std::abs(d.stop_force) <= model_.rail_friction * std::abs(d.rail_normal)) return stuck;
  }
  // Sliding forward, the friction pulls back: consistent if the slider still
  // accelerates forward; likewise backward. With the holding force above
  // mu |N| exactly one of the two is.
  for (RailSlide slide : {RailSlide::kForward, RailSlide::kBackward}) {
    Phase q = p;
    q.slider = SliderState::kFree;
    q.rail = slide;
    const Dynamics d = SolvePhaseDynamics(model_, q, pivot, a, y.data(), options);
    const double delta_accel = d.qdd(3);
    if (d.ok && (slide == RailSlide::kForward ? delta_accel > 0.0 : delta_accel < 0.0)) return q;
  }
  return stuck;  // the holding force is at mu |N| to round-off: neither slide is consistent
}

void RigidRun::SettleRail(double t, StateVector& y) {
  if (!CoulombRail(model_)) return;
  Phase& ph = state_.mode.phase;
  if (ph.slider != SliderState::kFree && ph.slider != SliderState::kStuck) {
    ph.rail = RailSlide::kSmoothed;
    return;
  }
  const double v = y[kIdeltaDot];
  if (std::abs(v) > kRailAtRest_mps) {  // moving on the rail (an impact may have reversed or unstuck it)
    ph.slider = SliderState::kFree;
    ph.rail = SlideOf(v);
    return;
  }
  y[kIdeltaDot] = 0.0;
  // At rest: a direction already chosen (a breakaway) stays; a stuck slider
  // stays stuck only while the friction can hold it (the reset or the restart
  // may have changed the forces at once: a drive level switched on by a
  // trigger is a jump, which the breakaway guard, continuous in time, cannot
  // see); a free slider with no direction is decided.
  if (ph.slider == SliderState::kStuck || ph.rail == RailSlide::kSmoothed)
    ph = RailAtRest(ph, state_.mode.pivot, y, true, t);
}

ResetResult RigidRun::ReverseRail(double, StateVector& y, int) {
  y[kIdeltaDot] = 0.0;
  Phase p = state_.mode.phase;
  p.rail = RailSlide::kSmoothed;  // undecided: SetMode's SettleRail chooses
  SetMode(y, Mode{p, state_.mode.pivot});
  return ResetResult::kHandledRestart;
}

ResetResult RigidRun::BreakAwayRail(double, StateVector& y, int) {
  y[kIdeltaDot] = 0.0;
  SetMode(y, Mode{RailAtRest(state_.mode.phase, state_.mode.pivot, y, false, state_.t), state_.mode.pivot});
  return ResetResult::kHandledRestart;
}

}  // namespace stepsynth
