// The thesis model's recorder: builds the Result from the instants either
// integrator shows it (peaks and margins through RunTracker, contact changes
// as events, the terminal outcomes of the thesis's program).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include <fmt/format.h>

#include "core/model/phase.hpp"
#include "core/sim/result.hpp"
#include "core/sim/run_tracker.hpp"
#include "core/scenario/scenario.hpp"
#include "core/model/step_geometry.hpp"
#include "core/thesis/thesis_equations.hpp"

namespace stepsynth::thesis {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kDeg = 180.0 / std::numbers::pi;

/// What the recorder needs from either integrator at one instant.
struct View {
  double t = 0, x = 0, v = 0, a = 0;
  double theta = 0, omega = 0, alpha = 0;
  double delta = 0, delta_dot = 0;
  double d1 = 0, d1_dot = 0, d2 = 0, d2_dot = 0;  ///< tire deflections (positive down)
  double rear_force = 0, front_force = 0;          ///< tire loads, N (>= 0)
  bool pop_up = false;
  double pop_theta = 0;
};

/// Axle positions of the program's drawing: lift-off about the rear axle at
/// (x, r); pop-up about the front axle at (x + L cos(pop_theta), r + L sin(pop_theta)).
struct Axles {
  double xr, zr, xf, zf;
};
inline Axles AxlesOf(const Params& p, const View& v) {
  if (!v.pop_up) {
    return {v.x, p.r, v.x + p.L * std::cos(v.theta), p.r + p.L * std::sin(v.theta)};
  }
  const double xf = v.x + p.L * std::cos(v.pop_theta), zf = p.r + p.L * std::sin(v.pop_theta);
  return {xf - p.L * std::cos(v.theta), zf - p.L * std::sin(v.theta), xf, zf};
}

inline Phase PhaseOf(const View& v) {
  Phase ph;
  if (!v.pop_up) {
    ph.rear = v.d1 > 0 ? Surface::kGround : Surface::kNone;
    ph.front = v.d2 > 0 ? Surface::kGround : Surface::kNone;
  } else {
    ph.rear = v.d1 > 0 ? Surface::kGround : Surface::kNone;
    ph.front = (v.d2 > 0 || v.d2_dot >= 0) ? Surface::kTop : Surface::kNone;
  }
  return ph;
}

/// Builds the Result from the instants it is shown; decides the outcome.
class Recorder {
 public:
  Recorder(const Scenario& s, const Params& p)
      : s_(s), p_(p), geo_{s.RiserX(), s.step.height_m, s.robot.wheel_radius_m} {
    result_.margins.traction_margin = std::numeric_limits<double>::quiet_NaN();
  }

  Result& result() { return result_; }
  const Result& result() const { return result_; }
  bool done() const { return done_; }
  bool started() const { return started_; }

  /// Whether the front wheel is over the step top (the step_geometry trigger).
  bool FrontOverStep(const View& v) const { return AxlesOf(p_, v).xf >= geo_.riser_x_m; }

  /// Every step (Euler) or accepted step / event (CVODE). Returns true once terminal.
  bool Observe(const View& v) {
    if (done_) return true;
    tracker_.Pose(v.t, v.theta, v.delta);
    const double b_x = p_.b_x0 - v.delta;
    tracker_.Travel(std::min(b_x - s_.slider.rail_min_m, s_.slider.rail_max_m - b_x));

    const Axles ax = AxlesOf(p_, v);
    if (geo_.HasStep()) {
      if (ax.xf <= geo_.riser_x_m) tracker_.Clearance(1, geo_.Clearance(ax.xf, ax.zf));
      if (ax.xr <= geo_.riser_x_m) tracker_.Clearance(0, geo_.Clearance(ax.xr, ax.zr));
    }

    // Contact changes and the pop-up as events.
    const Phase ph = PhaseOf(v);
    if (!started_) {
      started_ = true, phase_ = ph, pop_up_ = v.pop_up;
    } else if (v.pop_up && !pop_up_) {
      Log(v.t, EventKind::kPopUpStart, Side::kNone, ph);
      pop_up_ = true;
      pop_start_x_front_ = ax.xf;
      pop_start_time_ = v.t;
    } else if (!(ph == phase_)) {
      for (int w = 0; w < 2; ++w) {
        const bool was = w == 0 ? phase_.RearTouches() : phase_.FrontTouches();
        const bool is = w == 0 ? ph.RearTouches() : ph.FrontTouches();
        if (was != is) {
          Log(v.t, is ? EventKind::kTouchdown : EventKind::kLiftoff, w == 0 ? Side::kRear : Side::kFront, ph);
        }
      }
    }
    phase_ = ph;

    // Terminal outcomes.
    const SimulationOptions& o = s_.simulation;
    if (v.theta >= o.tip_limit_rad) {
      Log(v.t, EventKind::kTipLimit, Side::kNone, ph);
      return End(v, Outcome::kFlippedBackward,
                 fmt::format("theta reached the tip limit {:.1f} deg", o.tip_limit_rad * kDeg));
    }
    if (-v.theta >= o.nose_limit_rad) {
      Log(v.t, EventKind::kNoseLimit, Side::kNone, ph);
      return End(v, Outcome::kFlippedForward,
                 fmt::format("-theta reached the nose limit {:.1f} deg", o.nose_limit_rad * kDeg));
    }
    if (p_.step_geometry && geo_.HasStep()) {
      if (!v.pop_up && geo_.GapToStep(ax.xf, ax.zf) < 0) {
        Log(v.t, EventKind::kBlocked, Side::kFront, ph);
        return End(v, Outcome::kFrontBlocked, "the front wheel ran into the step's riser or corner");
      }
      if (v.pop_up && ax.xr < geo_.riser_x_m && geo_.GapToStep(ax.xr, ax.zr) < 0) {
        Log(v.t, EventKind::kBlocked, Side::kRear, ph);
        return End(v, Outcome::kRearBlocked, "the rear wheel ran into the step's riser or corner");
      }
    }
    if (v.pop_up && v.theta <= 0.0) {
      Phase top;
      top.rear = top.front = Surface::kTop;
      Log(v.t, EventKind::kPopUpComplete, Side::kNone, top);
      if (!geo_.HasStep()) {
        // Flat ground: nothing to climb. As the rigid model and MuJoCo say
        // there, the run ends neither climbed nor failed.
        return End(v, Outcome::kTimeout,
                   "flat ground (step.height = 0): nothing to climb; the pop-up completed (theta back to 0 about "
                   "the front axle), where the thesis model's run ends");
      }
      if (p_.step_geometry && ax.xr < geo_.riser_x_m) {
        return End(v, Outcome::kFellBack,
                   "the rear axle came level with the front before it reached the step");
      }
      return End(v, Outcome::kClimbed,
                 "pop-up complete: theta came back to 0 about the front axle (the thesis "
                 "model has no rear contact on the step top, so the run ends here)");
    }
    last_ = v;
    return false;
  }

  void Sample(const View& v) {
    if (s_.simulation.sample_rate_hz <= 0) return;
    stepsynth::Sample smp;
    const Axles ax = AxlesOf(p_, v);
    smp.t_s = v.t;
    smp.x_m = ax.xr;
    smp.z_m = ax.zr;
    smp.theta_rad = v.theta;
    smp.theta_dot_radps = v.omega;
    smp.delta_m = v.delta;
    smp.delta_dot_mps = v.delta_dot;
    smp.speed_mps = v.v;
    smp.drive_accel_mps2 = v.a;
    smp.phase = PhaseOf(v);
    smp.rear_load_n = v.rear_force;
    smp.front_load_n = v.front_force;
    smp.traction_n = (p_.M + p_.m) * v.a;  // the thesis's assumption behind T_w = r (M + m) a
    if (geo_.HasStep()) {
      smp.front_clearance_m = ax.xf <= geo_.riser_x_m ? geo_.Clearance(ax.xf, ax.zf) : geo_.GapToStep(ax.xf, ax.zf);
      smp.rear_clearance_m = ax.xr <= geo_.riser_x_m ? geo_.Clearance(ax.xr, ax.zr) : geo_.GapToStep(ax.xr, ax.zr);
    }
    result_.trajectory.push_back(smp);
  }

  /// At the end of the run (also after a terminal outcome).
  Result Finish(double t_end, const SolverStats& stats) {
    const bool failed = !result_.margins_known;  // Result::Fail was called
    if (failed) result_.end_time_s = t_end;
    if (!done_ && !failed) {
      result_.outcome = Outcome::kTimeout;
      result_.message = pop_up_ ? "the pop-up started but theta did not come back to 0 within the run"
                                : "the pop-up never started (theta never came back to the step angle)";
      result_.end_time_s = t_end;
    }
    if (pop_up_ && !failed) {
      result_.message += fmt::format(
          "; pop-up started at t = {:.3f} s with the front axle at x = {:.3f} m, the riser at "
          "x = {:.3f} m ({})",
          pop_start_time_, pop_start_x_front_, geo_.riser_x_m,
          pop_start_x_front_ >= geo_.riser_x_m ? "over the step" : "not over the step: the thesis "
                                                                  "model lands it on the step anyway");
    }
    Margins& mg = result_.margins;
    result_.peaks = tracker_.peaks;
    tracker_.WriteMargins(s_.simulation, mg);
    if (!geo_.HasStep()) {
      mg.front_clearance_m = mg.rear_clearance_m = std::numeric_limits<double>::quiet_NaN();
      mg.climb_margin_m = std::min(mg.front_clearance_m, mg.rear_clearance_m);
    }
    result_.solver = stats;
    return result_;
  }

 private:
  void Log(double t, EventKind kind, Side side, const Phase& to) {
    Event e;
    e.t_s = t;
    e.kind = kind;
    e.side = side;
    e.from = phase_;
    e.to = to;
    result_.events.push_back(std::move(e));
    phase_ = to;
  }
  bool End(const View& v, Outcome o, std::string message) {
    done_ = true;
    result_.outcome = o;
    result_.message = std::move(message);
    result_.end_time_s = v.t;
    return true;
  }

  const Scenario& s_;
  const Params& p_;
  StepGeometry geo_;
  Result result_;
  bool done_ = false, started_ = false, pop_up_ = false;
  Phase phase_;
  View last_;
  RunTracker tracker_;
  double pop_start_x_front_ = 0, pop_start_time_ = 0;
};

}  // namespace stepsynth::thesis
