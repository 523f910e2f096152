// The `thesis` model family (thesis_model.hpp): the Appendix B program step for
// step (Euler: a replay of the program's own update order, not an ODE method),
// or the continuous-time limit of the same equations (CVODE, through the one
// event loop of event_loop.hpp), with the same Result as the rigid model where
// its fields mean something.
#include "core/thesis/thesis_model.hpp"

#include <algorithm>
#include <cmath>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/sim/integrator_factory.hpp"
#include "core/sim/event_loop.hpp"
#include "core/thesis/thesis_ode.hpp"
#include "core/thesis/thesis_recorder.hpp"

namespace stepsynth {
namespace {

using namespace thesis;

View ViewOf(const Params& p, const thesis::Data& d, const thesis::RunState& rs) {
  View v;
  v.t = d.time, v.x = d.x, v.v = d.v, v.a = d.a;
  v.theta = d.theta, v.omega = d.thetadot, v.alpha = d.thetadotdot;
  v.delta = d.deflect, v.delta_dot = d.mass_vel;
  v.d1 = d.d_T1, v.d1_dot = d.d_T1_dot, v.d2 = d.d_T2, v.d2_dot = d.d_T2_dot;
  v.rear_force = std::max(0.0, d.d_T1 * p.K_tire);
  v.front_force = std::max(0.0, d.d_T2 * p.K_tire);
  v.pop_up = rs.pop_up, v.pop_theta = rs.pop_theta;
  return v;
}

/// Sample times: every 1 / rate from 0; a step lands on one when it is within
/// half a step of it.
struct Sampler {
  double period = 0;
  long next = 0;
  bool Due(double t, double half_window) const {
    return period > 0 && t >= next * period - half_window;
  }
};

/// The thesis's own "Euler" run: a replay of the Appendix B program's tick
/// (thesis::Tick), not an ODE method, so it does not go through
/// RunEventLoop and EulerIntegrator. Within one tick the program updates in
/// a fixed order that mixes old and new values (mass_vel first and deflect
/// with the new mass_vel; x with the old v; theta with the new thetadot), it
/// clamps state inside the tick (rigid tires: theta < 0 -> 0) and decides the
/// pop-up between the slider and the body updates. None of that is
/// y_{n+1} = y_n + h f(t_n, y_n) over one right-hand side: putting it behind
/// the Integrator interface would change the trajectory and with it the
/// numbers in docs/validation.md. What can be shared is: the Recorder (peaks,
/// margins, outcome), RunTracker and RunBudget (the step budget).
Result RunEuler(const Scenario& s, const Params& p) {
  Recorder rec(s, p);
  const double dt = s.simulation.dt_s;
  const auto& knots = s.profile.knots();
  thesis::RunState rs;
  thesis::Data last = thesis::InitialData(p, s);
  Sampler sm{s.simulation.sample_rate_hz > 0 ? 1.0 / s.simulation.sample_rate_hz : 0.0};
  View v0 = ViewOf(p, last, rs);
  rec.Observe(v0);
  if (sm.Due(0.0, 0.5 * dt)) rec.Sample(v0), ++sm.next;
  // The program's step count; a budget bounds it (dt = 1e-300 would never end).
  const double steps = std::round(s.simulation.duration_s / dt);
  const SimulationOptions& o = s.simulation;
  RunBudget budget(LoopLimits{o.max_events, o.max_steps, o.max_wall_time_s, 0.0, false});
  SolverStats stats;
  for (double n = 1; n <= steps && !rec.done(); ++n) {
    if (const std::string why = budget.Spend(last.time); !why.empty()) {
      rec.result().AddWarning(WarningKind::kBudgetExhausted, last.time, why);
      rec.result().Fail(why);
      return rec.Finish(last.time, stats);
    }
    const bool over = rec.FrontOverStep(ViewOf(p, last, rs));
    const thesis::Data now = thesis::Tick(p, knots, dt, last, rs, over);
    ++stats.steps;
    ++stats.rhs_evals;
    const View v = ViewOf(p, now, rs);
    if (!std::isfinite(now.theta) || !std::isfinite(now.deflect)) {
      rec.result().Fail(fmt::format("the Euler solution is no longer finite at t = {:.4f} s", now.time));
      return rec.Finish(now.time, stats);
    }
    const bool end = rec.Observe(v);
    if (sm.Due(now.time, 0.5 * dt) || end) {
      rec.Sample(v);
      while (sm.Due(now.time, 0.5 * dt)) ++sm.next;
    }
    last = now;
  }
  return rec.Finish(last.time, stats);
}

/// The thesis ODE and its recorder as a HybridSystem: the guards of the table
/// (ThesisGuardTable); every root and stop re-selects the mode and restarts.
class ThesisRun final : public HybridSystem {
 public:
  ThesisRun(const Scenario& s, const Params& p) : s_(s), rec_(s, p), ode_(s, p) {
    for (const auto& k : s.profile.knots())
      if (k.time_s > 0 && k.time_s < s.simulation.duration_s) stops_.push_back(k.time_s);
    stops_.push_back(s.simulation.duration_s);
  }

  int Rhs(double t, const double* y, double* ydot) override { return ode_.Rhs(state_.mode, t, y, ydot); }
  int Guards(double t, const double* y, double* g) override { return ode_.Guards(state_.mode, t, y, g); }
  GuardDirections Directions() const override {
    GuardDirections dir(kGuards, GuardDirection::kNone);
    for (const thesis::GuardSpec& spec : ThesisGuardTable()) dir[spec.id] = spec.direction;
    return dir;
  }
  double NextStop(double t) const override {
    for (double st : stops_)
      if (st > t + 1e-12) return st;
    return s_.simulation.duration_s;
  }
  void BeforeRestart(double, double*) override {}
  void AfterStep(double t, const double* y, StepStatus status) override {
    if (status == StepStatus::kStepped) rec_.Observe(ode_.ViewAt(state_.mode, t, y));
  }
  bool HandleRoots(double t, double* y, const std::vector<int>& fired) override {
    Reselect(t, y, fired);
    return true;
  }
  bool HandleStop(double t, double* y) override {
    Reselect(t, y, std::vector<int>(kGuards, 0));
    if (t >= s_.simulation.duration_s) state_.stopped = true;
    return true;
  }
  void AfterReset(double, const double*) override {}
  void Sample(double t, const double* y) override { rec_.Sample(ode_.ViewAt(state_.mode, t, y)); }
  bool Done() const override { return rec_.done() || state_.stopped || !rec_.result().margins_known; }
  Result& result() override { return rec_.result(); }

  /// The program's initial condition (main()) and the run.
  Result Execute(Integrator& integrator, const LoopLimits& limits, const Params& p) {
    const thesis::Data d0 = thesis::InitialData(p, s_);
    std::vector<double> y(kN, 0.0);
    y[kX] = d0.x, y[kV] = d0.v, y[kTheta] = d0.theta, y[kOmega] = d0.thetadot;
    y[kDelta] = d0.deflect, y[kDeltaDot] = d0.mass_vel, y[kD1] = d0.d_T1, y[kD1Dot] = d0.d_T1_dot;
    if (!p.tire_compliance) y[kD1] = 0.0, y[kTheta] = s_.initial.theta_rad;
    ode_.SelectMode(state_.mode, 0.0, y.data(), std::vector<int>(kGuards, 0));
    if (!p.tire_compliance) {
      // Rigid tires: the robot starts standing on both wheels unless it lifts at once.
      state_.mode.grounded = y[kTheta] <= 0.0 && ode_.Evaluate(state_.mode, 0.0, y.data()).alpha_free <= 0.0;
    }
    double t = 0.0;
    rec_.Observe(ode_.ViewAt(state_.mode, t, y.data()));
    RunEventLoop(*this, integrator, limits, t, y);
    // The terminal instant is a sample too (the CSV ends where the run ends).
    const Result& r = rec_.result();
    if (rec_.done() && limits.sample_rate_hz > 0 && (r.trajectory.empty() || r.trajectory.back().t_s < t))
      rec_.Sample(ode_.ViewAt(state_.mode, t, y.data()));
    return rec_.Finish(t, integrator.Stats());
  }

 private:
  /// At a root or stop: re-select the mode, maybe switch to the pop-up.
  void Reselect(double t, double* y, const std::vector<int>& dir) {
    thesis::Mode& mode = state_.mode;
    const bool over = rec_.FrontOverStep(ode_.ViewAt(mode, t, y));
    ode_.SelectMode(mode, t, y, dir);
    if (ode_.PopUpDue(mode, y, dir, over)) {
      rec_.Observe(ode_.ViewAt(mode, t, y));  // the last lift-off instant
      ode_.SwitchToPopUp(mode, t, y);
      ode_.SelectMode(mode, t, y, std::vector<int>(kGuards, 0));
    }
    rec_.Observe(ode_.ViewAt(mode, t, y));
  }

  /// The run's mutable state beside the integrator's (t, y) and the recorder's.
  struct RunState {
    thesis::Mode mode;     ///< lift-off or pop-up, friction sign, held contacts
    bool stopped = false;  ///< the run reached simulation.duration
  };

  const Scenario& s_;
  Recorder rec_;
  const ThesisOde ode_;  ///< the equations, guards and resets (thesis_ode.hpp)
  std::vector<double> stops_;
  RunState state_;
};

/// The thesis model through the event loop with CVODE or a Runge-Kutta pair.
Result RunOnEventLoop(const Scenario& s, const Params& p) {
  const SimulationOptions& o = s.simulation;
  ThesisRun run(s, p);
  const LoopLimits limits{o.max_events, o.max_steps, o.max_wall_time_s, o.sample_rate_hz, true};
  const std::unique_ptr<Integrator> integrator = MakeIntegrator(o, kN, kGuards, &run);
  return run.Execute(*integrator, limits, p);
}

}  // namespace

Result SimulateThesis(const Scenario& scenario) {
  Validate(scenario);
  CheckSampleBudget(scenario.simulation);
  const Params p = Params::From(scenario);
  return ResultOrFailure([&] {
    return scenario.simulation.integrator == IntegratorKind::kEuler ? RunEuler(scenario, p) : RunOnEventLoop(scenario, p);
  });
}

}  // namespace stepsynth
