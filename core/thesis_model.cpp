// The `thesis` model family (thesis_model.hpp): the Appendix B program step for
// step (Euler), or the continuous-time limit of the same equations (CVODE),
// with the same Result as the rigid model where its fields mean something.
#include "core/thesis_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/cvode_integrator.hpp"
#include "core/phase.hpp"
#include "core/step_geometry.hpp"
#include "core/thesis_equations.hpp"

namespace stepsynth {
namespace {

using thesis::Params;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = 180.0 / std::numbers::pi;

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
Axles AxlesOf(const Params& p, const View& v) {
  if (!v.pop_up) {
    return {v.x, p.r, v.x + p.L * std::cos(v.theta), p.r + p.L * std::sin(v.theta)};
  }
  const double xf = v.x + p.L * std::cos(v.pop_theta), zf = p.r + p.L * std::sin(v.pop_theta);
  return {xf - p.L * std::cos(v.theta), zf - p.L * std::sin(v.theta), xf, zf};
}

Phase PhaseOf(const View& v) {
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
    result_.margins.front_clearance_m = kInf;
    result_.margins.rear_clearance_m = kInf;
    result_.margins.travel_margin_m = kInf;
    result_.margins.traction_margin = std::numeric_limits<double>::quiet_NaN();
    result_.peaks.theta_max_rad = -kInf;
    result_.peaks.theta_min_rad = kInf;
    result_.peaks.delta_max_m = -kInf;
    result_.peaks.delta_min_m = kInf;
  }

  Result& result() { return result_; }
  bool done() const { return done_; }

  /// Whether the front wheel is over the step top (the step_geometry trigger).
  bool FrontOverStep(const View& v) const { return AxlesOf(p_, v).xf >= geo_.riser_x_m; }

  /// Every step (Euler) or accepted step / event (CVODE). Returns true once terminal.
  bool Observe(const View& v) {
    if (done_) return true;
    Peaks& pk = result_.peaks;
    if (v.theta > pk.theta_max_rad) pk.theta_max_rad = v.theta, pk.theta_max_time_s = v.t;
    if (v.theta < pk.theta_min_rad) pk.theta_min_rad = v.theta, pk.theta_min_time_s = v.t;
    pk.delta_max_m = std::max(pk.delta_max_m, v.delta);
    pk.delta_min_m = std::min(pk.delta_min_m, v.delta);
    const double b_x = p_.b_x0 - v.delta;
    result_.margins.travel_margin_m =
        std::min(result_.margins.travel_margin_m,
                 std::min(b_x - s_.slider.rail_min_m, s_.slider.rail_max_m - b_x));

    const Axles ax = AxlesOf(p_, v);
    if (geo_.HasStep()) {
      if (ax.xf <= geo_.riser_x_m) front_clear_ = std::min(front_clear_, geo_.Clearance(ax.xf, ax.zf));
      if (ax.xr <= geo_.riser_x_m) rear_clear_ = std::min(rear_clear_, geo_.Clearance(ax.xr, ax.zr));
    }

    // Contact changes and the pop-up as events.
    const Phase ph = PhaseOf(v);
    if (!started_) {
      started_ = true, phase_ = ph, pop_up_ = v.pop_up;
    } else if (v.pop_up && !pop_up_) {
      Log(v.t, "pop_up_start", ph);
      pop_up_ = true;
      pop_start_x_front_ = ax.xf;
      pop_start_time_ = v.t;
    } else if (!(ph == phase_)) {
      for (int w = 0; w < 2; ++w) {
        const bool was = w == 0 ? phase_.RearTouches() : phase_.FrontTouches();
        const bool is = w == 0 ? ph.RearTouches() : ph.FrontTouches();
        if (was != is) {
          Log(v.t, fmt::format("{}_{}", w == 0 ? "rear" : "front", is ? "touchdown" : "liftoff"), ph);
        }
      }
    }
    phase_ = ph;

    // Terminal outcomes.
    const SimulationOptions& o = s_.simulation;
    if (v.theta >= o.tip_limit_rad) {
      Log(v.t, "tip_limit", ph);
      return End(v, Outcome::kFlippedBackward,
                 fmt::format("theta reached the tip limit {:.1f} deg", o.tip_limit_rad * kDeg));
    }
    if (-v.theta >= o.nose_limit_rad) {
      Log(v.t, "nose_limit", ph);
      return End(v, Outcome::kFlippedForward,
                 fmt::format("-theta reached the nose limit {:.1f} deg", o.nose_limit_rad * kDeg));
    }
    if (p_.step_geometry && geo_.HasStep()) {
      if (!v.pop_up && geo_.GapToStep(ax.xf, ax.zf) < 0) {
        Log(v.t, "front_blocked", ph);
        return End(v, Outcome::kFrontBlocked, "the front wheel ran into the step's riser or corner");
      }
      if (v.pop_up && ax.xr < geo_.riser_x_m && geo_.GapToStep(ax.xr, ax.zr) < 0) {
        Log(v.t, "rear_blocked", ph);
        return End(v, Outcome::kRearBlocked, "the rear wheel ran into the step's riser or corner");
      }
    }
    if (v.pop_up && v.theta <= 0.0) {
      Phase top;
      top.rear = top.front = Surface::kTop;
      Log(v.t, "pop_up_complete", top);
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
    smp.phase = PhaseOf(v).Name();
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
    if (!done_) {
      result_.outcome = Outcome::kTimeout;
      result_.message = pop_up_ ? "the pop-up started but theta did not come back to 0 within the run"
                                : "the pop-up never started (theta never came back to the step angle)";
      result_.end_time_s = t_end;
    }
    if (pop_up_) {
      result_.message += fmt::format(
          "; pop-up started at t = {:.3f} s with the front axle at x = {:.3f} m, the riser at "
          "x = {:.3f} m ({})",
          pop_start_time_, pop_start_x_front_, geo_.riser_x_m,
          pop_start_x_front_ >= geo_.riser_x_m ? "over the step" : "not over the step: the thesis "
                                                                  "model lands it on the step anyway");
    }
    Margins& mg = result_.margins;
    mg.front_clearance_m = front_clear_;
    mg.rear_clearance_m = rear_clear_;
    if (!geo_.HasStep()) mg.front_clearance_m = mg.rear_clearance_m = std::numeric_limits<double>::quiet_NaN();
    mg.climb_margin_m = std::min(mg.front_clearance_m, mg.rear_clearance_m);
    mg.tip_margin_rad = s_.simulation.tip_limit_rad - result_.peaks.theta_max_rad;
    mg.nose_margin_rad = s_.simulation.nose_limit_rad + result_.peaks.theta_min_rad;
    result_.solver = stats;
    return result_;
  }

 private:
  void Log(double t, std::string kind, const Phase& to) {
    Event e;
    e.t_s = t;
    e.kind = std::move(kind);
    e.from = phase_.Name();
    e.to = to.Name();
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
  double front_clear_ = kInf, rear_clear_ = kInf;
  double pop_start_x_front_ = 0, pop_start_time_ = 0;
};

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
  const long steps = std::lround(s.simulation.duration_s / dt);
  SolverStats stats;
  for (long n = 1; n <= steps && !rec.done(); ++n) {
    const bool over = rec.FrontOverStep(ViewOf(p, last, rs));
    const thesis::Data now = thesis::Tick(p, knots, dt, last, rs, over);
    ++stats.steps;
    ++stats.rhs_evals;
    const View v = ViewOf(p, now, rs);
    if (!std::isfinite(now.theta) || !std::isfinite(now.deflect)) {
      Result r = rec.Finish(now.time, stats);
      r.outcome = Outcome::kSolverFailure;
      r.message = fmt::format("the Euler solution is no longer finite at t = {:.4f} s", now.time);
      return r;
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

// ---------------------------------------------------------------------------
// CVODE: the continuous-time limit of the same equations.
//
// The program lags alpha by one step wherever it appears on a right-hand side
// (eq. 2.5/2.9, the normal force, eq. 2.12 and the extra inertia term); in the
// limit dt -> 0 every alpha is the current one, so alpha solves a linear
// equation (the torque is affine in alpha). The program's theta update
// "theta += asin(d_T1/L) - asin(last d_T1/L)" becomes the rate
// theta' = theta_dot + d(asin(d_T1/L))/dt. Its (d_T - last d_T) / dt tire
// damper terms become B_tire L d(d_T)/dt. Discontinuities (the friction sign,
// contacts, the d_T2 >= 0 clamp, the pop-up switch) are events.

enum Y { kX, kV, kTheta, kOmega, kDelta, kDeltaDot, kD1, kD1Dot, kD2, kD2Dot, kN };

enum G {
  kSignHi,       // delta_dot - deadband
  kSignLo,       // delta_dot + deadband
  kContact,      // lift-off: front tire d_T1 - L sin(theta); pop-up: rear tire L sin(theta - pop) + d_T2
  kClamp,        // pop-up: d_T2 (free) or d_T2_dot (clamped at 0)
  kPopUpper,     // pop_theta_track + tol - theta
  kPopLower,     // theta - (pop_theta_track - tol)
  kPopRate,      // pop_rate - theta_dot
  kLevel,        // pop-up: theta (pop-up complete at 0)
  kTip,          // tip_limit - theta
  kNose,         // nose_limit + theta
  kOmegaZero,    // theta_dot: exact theta peaks
  kRearTire,     // lift-off: d_T1 (rear tire leaves / touches)
  kGround,       // rigid tires: the theta >= 0 (lift-off) / theta <= pop (pop-up) constraint
  kFrontGap,     // step_geometry: front wheel to the step block
  kRearGap,      // step_geometry: rear wheel to the step block
  kOverStep,     // step_geometry: front axle x - riser x
  kGuards
};

struct Mode {
  bool pop_up = false;
  double pop_theta = 0;
  int sign = 0;
  bool contact = false;   // the other axle's tire touches (front in lift-off, rear in pop-up)
  bool clamped = false;   // pop-up: d_T2 held at 0 while d_T2_dot < 0
  bool grounded = false;  // rigid tires: theta held at its contact angle
};

/// Everything the right-hand side derives from (t, y) in a mode.
struct Eval {
  double a = 0, alpha = 0, theta_rate = 0, delta_acc = 0, d1_acc = 0, d2_acc = 0, d2_rate = 0;
  double R1 = 0, R2 = 0, d1 = 0, d2 = 0, d1_rate = 0;
  double alpha_free = 0;  // alpha were theta not held (rigid tires; = alpha otherwise)
};

class ThesisOde final : public OdeSystem {
 public:
  ThesisOde(const Scenario& s, const Params& p) : s_(s), p_(p), geo_{s.RiserX(), s.step.height_m, s.robot.wheel_radius_m} {}
  Mode mode;

  Eval Evaluate(double t, const double* y) const {
    Eval e;
    e.a = s_.profile.Acceleration(t);
    const double th = y[kTheta], om = y[kOmega], de = y[kDelta], dd = y[kDeltaDot];
    const int sg = mode.sign;
    const double L = p_.L;
    if (!mode.pop_up) {
      const double b_x = p_.b_x0 - de, b_y = p_.b_y0;
      const double J = p_.J1(b_x);
      const double d1 = p_.tire_compliance ? y[kD1] : 0.0, d1_dot = p_.tire_compliance ? y[kD1Dot] : 0.0;
      e.theta_rate = om + (p_.tire_compliance ? d1_dot / std::sqrt(L * L - d1 * d1) : 0.0);
      if (mode.grounded) e.theta_rate = 0.0;
      e.d1 = d1;
      e.d2 = (mode.contact && p_.tire_compliance) ? d1 - L * std::sin(th) : 0.0;
      e.d2_rate = (mode.contact && p_.tire_compliance) ? d1_dot - L * std::cos(th) * e.theta_rate : 0.0;
      e.R2 = e.d2 * p_.K_tire;
      auto torque = [&](double al) {
        const double n = thesis::NormalForceLiftoff(p_, th, om, al, e.a, b_x, b_y, dd);
        return thesis::Eq27TorqueLiftoff(p_, th, e.a, de, dd, b_x, b_y, n, sg, e.R2,
                                         p_.B_tire * L * e.d2_rate, al);
      };
      const double t0 = torque(0.0), t1 = torque(1.0);
      e.alpha_free = t0 / (J - (t1 - t0));
      e.alpha = e.alpha_free;  // held theta: the program still feeds alpha to the slider
      const double n = thesis::NormalForceLiftoff(p_, th, om, e.alpha, e.a, b_x, b_y, dd);
      e.delta_acc = thesis::Eq25SliderLiftoff(p_, th, om, e.alpha, e.a, de, dd, b_x, b_y, sg);
      e.R1 = std::max(0.0, thesis::Eq212RearEquilibrium(p_, th, om, e.alpha, de, dd, n, sg, e.R2));
      e.d1_acc = p_.tire_compliance ? thesis::Eq213TireAcceleration(p_, e.R1, d1, d1_dot) : 0.0;
      e.d1_rate = d1_dot;
    } else {
      const double d_x = p_.d_x0 + de, d_y = p_.d_y0;
      const double J = p_.J2(d_x);
      const double d2 = p_.tire_compliance ? y[kD2] : 0.0, d2_dot = p_.tire_compliance ? y[kD2Dot] : 0.0;
      e.d2_rate = (p_.tire_compliance && !mode.clamped) ? d2_dot : 0.0;
      e.theta_rate = om - e.d2_rate / std::sqrt(L * L - d2 * d2);
      if (mode.grounded) e.theta_rate = 0.0;
      e.d2 = d2;
      e.d1 = (mode.contact && p_.tire_compliance) ? L * std::sin(th - mode.pop_theta) + d2 : 0.0;
      e.d1_rate = (mode.contact && p_.tire_compliance)
                      ? L * std::cos(th - mode.pop_theta) * e.theta_rate + e.d2_rate : 0.0;
      e.R1 = e.d1 * p_.K_tire;
      auto torque = [&](double al) {
        const double n = thesis::NormalForcePopup(p_, th, om, al, e.a, d_x, d_y, dd);
        return thesis::Eq211TorquePopup(p_, th, e.a, de, dd, d_x, d_y, n, sg, e.R1,
                                        p_.B_tire * L * e.d1_rate, al);
      };
      const double t0 = torque(0.0), t1 = torque(1.0);
      e.alpha_free = t0 / (J - (t1 - t0));
      e.alpha = e.alpha_free;  // held theta: the program still feeds alpha to the slider
      const double n = thesis::NormalForcePopup(p_, th, om, e.alpha, e.a, d_x, d_y, dd);
      e.delta_acc = thesis::Eq29SliderPopup(p_, th, om, e.alpha, e.a, de, dd, d_x, d_y, sg);
      e.R2 = std::max(0.0, thesis::FrontEquilibriumPopup(p_, th, om, e.alpha, de, dd, n, sg, e.R1));
      e.d2_acc = p_.tire_compliance ? thesis::Eq213TireAcceleration(p_, e.R2, d2, d2_dot) : 0.0;
    }
    return e;
  }

  int Rhs(double t, const double* y, double* ydot) override {
    const Eval e = Evaluate(t, y);
    ydot[kX] = y[kV];
    ydot[kV] = e.a;
    ydot[kTheta] = e.theta_rate;
    ydot[kOmega] = mode.grounded ? 0.0 : e.alpha;
    ydot[kDelta] = y[kDeltaDot];
    ydot[kDeltaDot] = e.delta_acc;
    ydot[kD1] = (!mode.pop_up && p_.tire_compliance) ? y[kD1Dot] : 0.0;
    ydot[kD1Dot] = (!mode.pop_up) ? e.d1_acc : 0.0;
    ydot[kD2] = mode.pop_up ? e.d2_rate : 0.0;
    ydot[kD2Dot] = mode.pop_up ? e.d2_acc : 0.0;
    return std::isfinite(e.alpha) && std::isfinite(e.delta_acc) ? 0 : 1;
  }

  int Guards(double t, const double* y, double* g) override {
    const double th = y[kTheta];
    for (int i = 0; i < kGuards; ++i) g[i] = 1.0;
    g[kSignHi] = y[kDeltaDot] - p_.sign_deadband;
    g[kSignLo] = y[kDeltaDot] + p_.sign_deadband;
    if (p_.tire_compliance) {
      g[kContact] = !mode.pop_up ? y[kD1] - p_.L * std::sin(th)
                                 : p_.L * std::sin(th - mode.pop_theta) + y[kD2];
      if (mode.pop_up) g[kClamp] = mode.clamped ? y[kD2Dot] : y[kD2];
      if (!mode.pop_up) g[kRearTire] = y[kD1];
    }
    if (!mode.pop_up) {
      g[kPopUpper] = p_.pop_theta_track + p_.pop_tolerance - th;
      g[kPopLower] = th - (p_.pop_theta_track - p_.pop_tolerance);
      g[kPopRate] = p_.pop_rate - y[kOmega];
    } else {
      g[kLevel] = th;
    }
    g[kTip] = s_.simulation.tip_limit_rad - th;
    g[kNose] = s_.simulation.nose_limit_rad + th;
    g[kOmegaZero] = y[kOmega];
    if (!p_.tire_compliance) {
      if (mode.grounded) {
        g[kGround] = Evaluate(t, y).alpha_free * (mode.pop_up ? -1.0 : 1.0);
      } else {
        g[kGround] = mode.pop_up ? mode.pop_theta - th : th;
      }
    }
    if (p_.step_geometry && geo_.HasStep()) {
      View v;
      v.x = y[kX], v.theta = th, v.pop_up = mode.pop_up, v.pop_theta = mode.pop_theta;
      const Axles ax = AxlesOf(p_, v);
      if (!mode.pop_up) {
        g[kFrontGap] = geo_.GapToStep(ax.xf, ax.zf);
        g[kOverStep] = ax.xf - geo_.riser_x_m;
      } else if (ax.xr < geo_.riser_x_m) {
        g[kRearGap] = geo_.GapToStep(ax.xr, ax.zr);
      }
    }
    return 0;
  }

  View ViewAt(double t, const double* y) const {
    const Eval e = Evaluate(t, y);
    View v;
    v.t = t, v.x = y[kX], v.v = y[kV], v.a = e.a;
    v.theta = y[kTheta], v.omega = y[kOmega], v.alpha = e.alpha;
    v.delta = y[kDelta], v.delta_dot = y[kDeltaDot];
    v.d1 = e.d1, v.d1_dot = e.d1_rate, v.d2 = e.d2, v.d2_dot = mode.pop_up ? y[kD2Dot] : e.d2_rate;
    if (mode.pop_up && mode.clamped) v.d2_dot = std::min(v.d2_dot, -1e-300);
    if (mode.pop_up && !mode.clamped && v.d2 <= 0) v.d2_dot = std::max(v.d2_dot, 0.0);
    v.rear_force = std::max(0.0, e.d1 * p_.K_tire);
    v.front_force = std::max(0.0, e.d2 * p_.K_tire);
    if (!p_.tire_compliance) {  // rigid tires: the held contact carries the load
      v.rear_force = mode.pop_up ? (mode.grounded ? 1.0 : 0.0) : e.R1;
      v.front_force = mode.pop_up ? e.R2 : (mode.grounded ? 1.0 : 0.0);
    }
    v.pop_up = mode.pop_up, v.pop_theta = mode.pop_theta;
    return v;
  }

  /// Sets the locked parts of the mode from the state; `dir[i]` (+1 / -1 / 0)
  /// breaks ties at a guard's zero.
  void SelectMode(double t, double* y, const std::vector<int>& dir) {
    auto positive = [&](int i, double value) { return dir[i] != 0 ? dir[i] > 0 : value > 0; };
    // Friction sign: sign_mv = +1 above the deadband, -1 below -deadband, 0 between.
    const double dd = y[kDeltaDot];
    const bool hi = positive(kSignHi, dd - p_.sign_deadband);
    const bool lo = positive(kSignLo, dd + p_.sign_deadband);
    mode.sign = hi ? 1 : (lo ? 0 : -1);
    if (p_.tire_compliance) {
      const double c = !mode.pop_up ? y[kD1] - p_.L * std::sin(y[kTheta])
                                    : p_.L * std::sin(y[kTheta] - mode.pop_theta) + y[kD2];
      mode.contact = positive(kContact, c);
      if (mode.pop_up) {
        if (mode.clamped) {
          if (dir[kClamp] > 0 || y[kD2Dot] > 0) mode.clamped = false;
        } else if (dir[kClamp] < 0 || (y[kD2] <= 0 && y[kD2Dot] < 0)) {
          mode.clamped = true;
          y[kD2] = 0.0;
        }
      }
    } else {
      if (mode.grounded) {
        if (dir[kGround] > 0) mode.grounded = false;
      } else if (dir[kGround] < 0) {
        mode.grounded = true;
        y[kOmega] = 0.0;
        y[kTheta] = mode.pop_up ? mode.pop_theta : 0.0;
      }
      if (mode.grounded) {
        // Released as soon as the free alpha points away from the contact.
        const double af = Evaluate(t, y).alpha_free;
        if ((mode.pop_up ? -af : af) > 0 && dir[kGround] == 0) mode.grounded = false;
      }
    }
  }

  /// The pop-up switch at (t, y): pop_theta = theta, the front tire's
  /// deflection becomes a state (at its geometric value, at rest: the
  /// program's d_T2_dot was never written during lift-off), the rear tire's
  /// becomes geometric. The jump of d_T1 across the switch makes the program's
  /// (d_T1 - last d_T1) B_tire L / dt an impulse; its converged effect is
  /// applied here (docs/thesis-reproduction.md).
  void SwitchToPopUp(double t, double* y) {
    const double d1_before = p_.tire_compliance ? y[kD1] : 0.0;
    const double d2_geo = (mode.contact && p_.tire_compliance) ? y[kD1] - p_.L * std::sin(y[kTheta]) : 0.0;
    mode.pop_up = true;
    mode.pop_theta = y[kTheta];
    mode.clamped = false;
    mode.grounded = false;
    y[kD2] = std::max(0.0, d2_geo);
    y[kD2Dot] = 0.0;
    const double d1_after = p_.tire_compliance ? std::max(0.0, y[kD2]) : 0.0;
    mode.contact = p_.tire_compliance && d1_after > 0;
    const double jump = d1_after - d1_before;
    if (jump == 0.0) return;
    // alpha's coefficient in the pop-up torque balance (J2 minus the affine part).
    const double th = y[kTheta], om = y[kOmega], de = y[kDelta], dd = y[kDeltaDot];
    const double d_x = p_.d_x0 + de, d_y = p_.d_y0;
    const double a = s_.profile.Acceleration(t);
    auto torque = [&](double al) {
      const double n = thesis::NormalForcePopup(p_, th, om, al, a, d_x, d_y, dd);
      return thesis::Eq211TorquePopup(p_, th, a, de, dd, d_x, d_y, n, mode.sign, 0.0, 0.0, al);
    };
    const double T1 = torque(1.0) - torque(0.0);  // d(torque)/d(alpha_prev)
    const double J = p_.J2(d_x);
    const double D = J - T1;
    const double d_omega = -p_.B_tire * p_.L * jump / D;
    const double slider_coef =
        thesis::Eq29SliderPopup(p_, th, om, 1.0, a, de, dd, d_x, d_y, mode.sign) -
        thesis::Eq29SliderPopup(p_, th, om, 0.0, a, de, dd, d_x, d_y, mode.sign);
    auto front_eq = [&](double al) {
      const double n = thesis::NormalForcePopup(p_, th, om, al, a, d_x, d_y, dd);
      return thesis::FrontEquilibriumPopup(p_, th, om, al, de, dd, n, mode.sign, 0.0);
    };
    const double front_coef = front_eq(1.0) - front_eq(0.0);
    y[kOmega] += d_omega;
    y[kDeltaDot] += slider_coef * d_omega;
    // The program spreads the impulse over the steps after the switch as
    // alpha_k = alpha_0 r^k (r = T1 / J: every alpha on its right-hand sides is
    // last step's), and R2 = max(0, ...) passes only the terms that push: at
    // any dt the passed part is sum_k max(0, front_coef dw (1 - r) r^k).
    if (p_.tire_compliance) {
      const double r = T1 / J;
      double passed = 0.0, term = front_coef * d_omega * (1.0 - r);
      for (int k = 0; k < 400 && std::fabs(term) > 1e-300; ++k, term *= r) passed += std::max(0.0, term);
      if (!(std::fabs(r) < 1.0)) passed = std::max(0.0, front_coef * d_omega);  // no geometric spread
      y[kD2Dot] += passed / (p_.m + p_.M);
    }
    impulse_ = d_omega;
  }

  /// The pop-up condition of the program, closed at the guards' zeros.
  bool PopUpDue(const double* y, const std::vector<int>& dir, bool front_over) const {
    if (mode.pop_up) return false;
    const double th = y[kTheta];
    const bool upper = dir[kPopUpper] > 0 || p_.pop_theta_track + p_.pop_tolerance - th > 0;
    const bool lower = dir[kPopLower] > 0 || th - (p_.pop_theta_track - p_.pop_tolerance) > 0;
    const bool rate = dir[kPopRate] > 0 || p_.pop_rate - y[kOmega] >= 0;
    return upper && lower && rate && (!p_.step_geometry || front_over);
  }

  double impulse_ = 0;

 private:
  const Scenario& s_;
  const Params& p_;
  StepGeometry geo_;
};

Result RunCvode(const Scenario& s, const Params& p) {
  Recorder rec(s, p);
  ThesisOde ode(s, p);
  const SimulationOptions& o = s.simulation;
  CvodeOptions co;
  co.method = o.method;
  co.rtol = o.rtol;
  co.atol = o.atol;
  co.max_step = o.max_step_s;
  CvodeIntegrator cv(kN, kGuards, &ode, co);

  // The program's initial condition (main()).
  const thesis::Data d0 = thesis::InitialData(p, s);
  std::vector<double> y(kN, 0.0);
  y[kX] = d0.x, y[kV] = d0.v, y[kTheta] = d0.theta, y[kOmega] = d0.thetadot;
  y[kDelta] = d0.deflect, y[kDeltaDot] = d0.mass_vel, y[kD1] = d0.d_T1, y[kD1Dot] = d0.d_T1_dot;
  if (!p.tire_compliance) y[kD1] = 0.0, y[kTheta] = s.initial.theta_rad;
  std::vector<int> none(kGuards, 0);
  ode.SelectMode(0.0, y.data(), none);
  if (!p.tire_compliance) {
    // Rigid tires: the robot starts standing on both wheels unless it lifts at once.
    ode.mode.grounded = y[kTheta] <= 0.0 && ode.Evaluate(0.0, y.data()).alpha_free <= 0.0;
  }
  double t = 0.0;
  rec.Observe(ode.ViewAt(t, y.data()));
  Sampler sm{o.sample_rate_hz > 0 ? 1.0 / o.sample_rate_hz : 0.0};
  if (sm.Due(0.0, 0.0)) rec.Sample(ode.ViewAt(0.0, y.data())), ++sm.next;

  // Knots are stop times (the profile's kinks).
  std::vector<double> stops;
  for (const auto& k : s.profile.knots()) {
    if (k.time_s > 0 && k.time_s < o.duration_s) stops.push_back(k.time_s);
  }
  stops.push_back(o.duration_s);

  auto restart = [&]() {
    cv.Restart(t, y.data());
    std::vector<int> dirs(kGuards, 0);
    cv.SetGuardDirections(dirs);
    double next_stop = o.duration_s;
    for (double st : stops) {
      if (st > t + 1e-12) { next_stop = st; break; }
    }
    cv.SetStopTime(next_stop);
  };
  restart();
  std::vector<double> yi(kN);
  int events = 0;
  while (!rec.done() && t < o.duration_s) {
    const double t_prev = t;
    const auto status = cv.Step(&t, y.data());
    if (status == CvodeIntegrator::StepStatus::kFailed) {
      Result r = rec.Finish(t, cv.Stats());
      r.outcome = Outcome::kSolverFailure;
      r.message = cv.error();
      return r;
    }
    // Samples inside (t_prev, t] (dense output of the last step).
    while (sm.period > 0 && sm.next * sm.period <= t) {
      const double ts = std::max(sm.next * sm.period, t_prev);
      cv.Interpolate(ts, yi.data());
      rec.Sample(ode.ViewAt(ts, yi.data()));
      ++sm.next;
    }
    if (status == CvodeIntegrator::StepStatus::kStepped) {
      if (rec.Observe(ode.ViewAt(t, y.data()))) break;
      continue;
    }
    // A root or a stop time: re-select the mode, maybe switch to the pop-up, restart.
    std::vector<int> dir = status == CvodeIntegrator::StepStatus::kRoot ? cv.FiredGuards()
                                                                        : std::vector<int>(kGuards, 0);
    if (++events > o.max_events) {
      Result r = rec.Finish(t, cv.Stats());
      r.outcome = Outcome::kSolverFailure;
      r.message = fmt::format("more than simulation.max_events = {} events", o.max_events);
      return r;
    }
    View v = ode.ViewAt(t, y.data());
    const bool over = rec.FrontOverStep(v);
    ode.SelectMode(t, y.data(), dir);
    if (ode.PopUpDue(y.data(), dir, over)) {
      rec.Observe(ode.ViewAt(t, y.data()));  // the last lift-off instant
      ode.SwitchToPopUp(t, y.data());
      std::vector<int> none2(kGuards, 0);
      ode.SelectMode(t, y.data(), none2);
    }
    if (rec.Observe(ode.ViewAt(t, y.data()))) break;
    restart();
  }
  if (rec.done()) {
    // The terminal instant is a sample too (the CSV ends where the run ends).
    const Result& r = rec.result();
    if (o.sample_rate_hz > 0 && (r.trajectory.empty() || r.trajectory.back().t_s < t)) {
      rec.Sample(ode.ViewAt(t, y.data()));
    }
  }
  return rec.Finish(t, cv.Stats());
}

}  // namespace

Result SimulateThesis(const Scenario& scenario) {
  Validate(scenario);
  const Params p = Params::From(scenario);
  try {
    if (scenario.simulation.integrator == IntegratorKind::kEuler) return RunEuler(scenario, p);
    return RunCvode(scenario, p);
  } catch (const std::exception& e) {
    Result r;
    r.outcome = Outcome::kSolverFailure;
    r.message = e.what();
    return r;
  }
}

}  // namespace stepsynth
