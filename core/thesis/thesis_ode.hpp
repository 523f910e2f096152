// The thesis model's equations as an ODE with guards (the continuous-time
// limit of the Appendix B program) and its mode logic at guard roots.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "core/scenario/scenario.hpp"
#include "core/model/step_geometry.hpp"
#include "core/sim/integrator.hpp"
#include "core/thesis/thesis_equations.hpp"
#include "core/thesis/thesis_recorder.hpp"

namespace stepsynth::thesis {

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

/// The thesis run's discrete state: which phase (lift-off or pop-up), the
/// friction sign and the held contacts. The run owns it (ThesisRun); the
/// functions below read it, and the resets (SelectMode, SwitchToPopUp) write it.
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

/// alpha from J alpha = torque(alpha), the torque affine in alpha (the
/// continuous-time limit of the program's lagged alpha, above).
template <class Torque>
inline double SolveAlpha(const Torque& torque, double J) {
  const double t0 = torque(0.0), t1 = torque(1.0);
  return t0 / (J - (t1 - t0));
}

/// The thesis model's equations, guards and resets as functions of (the
/// model, the mode, t, y): immutable, the mode is the caller's.
class ThesisOde {
 public:
  ThesisOde(const Scenario& s, const Params& p) : s_(s), p_(p), geo_{s.RiserX(), s.step.height_m, s.robot.wheel_radius_m} {}

  /// The tyre contact guard: in lift-off the front tyre's deflection
  /// d_T1 - L sin(theta), in the pop-up the rear's L sin(theta - pop) + d_T2.
  double ContactGap(const Mode& mode, const double* y) const {
    return !mode.pop_up ? y[kD1] - p_.L * std::sin(y[kTheta]) : p_.L * std::sin(y[kTheta] - mode.pop_theta) + y[kD2];
  }
  /// The pop-up window's three guards (kPopUpper, kPopLower, kPopRate): the
  /// program starts the pop-up where all three are positive (the rate's >= 0).
  std::array<double, 3> PopWindow(const double* y) const {
    const double th = y[kTheta];
    return {p_.pop_theta_track + p_.pop_tolerance - th, th - (p_.pop_theta_track - p_.pop_tolerance),
            p_.pop_rate - y[kOmega]};
  }

  Eval Evaluate(const Mode& mode, double t, const double* y) const {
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
      e.alpha_free = SolveAlpha(torque, J);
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
      e.alpha_free = SolveAlpha(torque, J);
      e.alpha = e.alpha_free;  // held theta: the program still feeds alpha to the slider
      const double n = thesis::NormalForcePopup(p_, th, om, e.alpha, e.a, d_x, d_y, dd);
      e.delta_acc = thesis::Eq29SliderPopup(p_, th, om, e.alpha, e.a, de, dd, d_x, d_y, sg);
      e.R2 = std::max(0.0, thesis::FrontEquilibriumPopup(p_, th, om, e.alpha, de, dd, n, sg, e.R1));
      e.d2_acc = p_.tire_compliance ? thesis::Eq213TireAcceleration(p_, e.R2, d2, d2_dot) : 0.0;
    }
    return e;
  }

  int Rhs(const Mode& mode, double t, const double* y, double* ydot) const {
    const Eval e = Evaluate(mode, t, y);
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

  /// Every guard's value (GuardSpec::value where its `applies` holds, else
  /// the inactive constant 1.0), from the table.
  int Guards(const Mode& mode, double t, const double* y, double* g) const;

  // ---- the guards' mode conditions and values (the table: ThesisGuardTable) --
  bool Always(const Mode&) const { return true; }
  bool Compliant(const Mode&) const { return p_.tire_compliance; }
  bool CompliantPopUp(const Mode& m) const { return p_.tire_compliance && m.pop_up; }
  bool CompliantLiftOff(const Mode& m) const { return p_.tire_compliance && !m.pop_up; }
  bool LiftOff(const Mode& m) const { return !m.pop_up; }
  bool PopUp(const Mode& m) const { return m.pop_up; }
  bool RigidTires(const Mode&) const { return !p_.tire_compliance; }
  bool StepLiftOff(const Mode& m) const { return p_.step_geometry && geo_.HasStep() && !m.pop_up; }
  bool StepPopUp(const Mode& m) const { return p_.step_geometry && geo_.HasStep() && m.pop_up; }

  double SignHi(const Mode&, double, const double* y) const { return y[kDeltaDot] - p_.sign_deadband; }
  double SignLo(const Mode&, double, const double* y) const { return y[kDeltaDot] + p_.sign_deadband; }
  double Contact(const Mode& m, double, const double* y) const { return ContactGap(m, y); }
  double Clamp(const Mode& m, double, const double* y) const { return m.clamped ? y[kD2Dot] : y[kD2]; }
  double PopUpper(const Mode&, double, const double* y) const { return PopWindow(y)[0]; }
  double PopLower(const Mode&, double, const double* y) const { return PopWindow(y)[1]; }
  double PopRate(const Mode&, double, const double* y) const { return PopWindow(y)[2]; }
  double Level(const Mode&, double, const double* y) const { return y[kTheta]; }
  double Tip(const Mode&, double, const double* y) const { return s_.simulation.tip_limit_rad - y[kTheta]; }
  double Nose(const Mode&, double, const double* y) const { return s_.simulation.nose_limit_rad + y[kTheta]; }
  double OmegaZero(const Mode&, double, const double* y) const { return y[kOmega]; }
  double RearTire(const Mode&, double, const double* y) const { return y[kD1]; }
  /// Held: the free alpha, signed to rise where it points away from the
  /// contact; free: the contact angle's constraint.
  double Ground(const Mode& m, double t, const double* y) const {
    if (m.grounded) return Evaluate(m, t, y).alpha_free * (m.pop_up ? -1.0 : 1.0);
    return m.pop_up ? m.pop_theta - y[kTheta] : y[kTheta];
  }
  double FrontGap(const Mode& m, double, const double* y) const {
    const Axles ax = AxlesAt(m, y);
    return geo_.GapToStep(ax.xf, ax.zf);
  }
  double OverStep(const Mode& m, double, const double* y) const { return AxlesAt(m, y).xf - geo_.riser_x_m; }
  double RearGap(const Mode& m, double, const double* y) const {
    const Axles ax = AxlesAt(m, y);
    return ax.xr < geo_.riser_x_m ? geo_.GapToStep(ax.xr, ax.zr) : 1.0;
  }

  View ViewAt(const Mode& mode, double t, const double* y) const {
    const Eval e = Evaluate(mode, t, y);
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

  /// Sets the locked parts of the mode from the state: the table's resets in
  /// priority order (each once); `dir[i]` (+1 / -1 / 0) breaks ties at a
  /// guard's zero.
  void SelectMode(Mode& mode, double t, double* y, const std::vector<int>& dir) const;

  // ---- resets: each re-selects one part of the mode -------------------------
  /// Friction sign: sign_mv = +1 above the deadband, -1 below -deadband, 0 between.
  void SelectSign(Mode& mode, double, double* y, const std::vector<int>& dir) const {
    const double dd = y[kDeltaDot];
    const bool hi = Positive(dir, kSignHi, dd - p_.sign_deadband);
    const bool lo = Positive(dir, kSignLo, dd + p_.sign_deadband);
    mode.sign = hi ? 1 : (lo ? 0 : -1);
  }
  /// Compliant tyres: whether the other axle's tyre touches.
  void SelectContact(Mode& mode, double, double* y, const std::vector<int>& dir) const {
    if (p_.tire_compliance) mode.contact = Positive(dir, kContact, ContactGap(mode, y));
  }
  /// Compliant tyres in the pop-up: d_T2 held at 0 while d_T2_dot < 0.
  void SelectClamp(Mode& mode, double, double* y, const std::vector<int>& dir) const {
    if (!p_.tire_compliance || !mode.pop_up) return;
    if (mode.clamped) {
      if (dir[kClamp] > 0 || y[kD2Dot] > 0) mode.clamped = false;
    } else if (dir[kClamp] < 0 || (y[kD2] <= 0 && y[kD2Dot] < 0)) {
      mode.clamped = true;
      y[kD2] = 0.0;
    }
  }
  /// Rigid tyres: theta held at its contact angle, released as soon as the
  /// free alpha points away from the contact.
  void SelectGround(Mode& mode, double t, double* y, const std::vector<int>& dir) const {
    if (p_.tire_compliance) return;
    if (mode.grounded) {
      if (dir[kGround] > 0) mode.grounded = false;
    } else if (dir[kGround] < 0) {
      mode.grounded = true;
      y[kOmega] = 0.0;
      y[kTheta] = mode.pop_up ? mode.pop_theta : 0.0;
    }
    if (mode.grounded) {
      const double af = Evaluate(mode, t, y).alpha_free;
      if ((mode.pop_up ? -af : af) > 0 && dir[kGround] == 0) mode.grounded = false;
    }
  }

  /// The pop-up switch at (t, y): pop_theta = theta, the front tire's
  /// deflection becomes a state (at its geometric value, at rest: the
  /// program's d_T2_dot was never written during lift-off), the rear tire's
  /// becomes geometric. The jump of d_T1 across the switch makes the program's
  /// (d_T1 - last d_T1) B_tire L / dt an impulse; its converged effect is
  /// applied here (docs/thesis-reproduction.md).
  void SwitchToPopUp(Mode& mode, double t, double* y) const {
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
  }

  /// The pop-up condition of the program, closed at the guards' zeros.
  bool PopUpDue(const Mode& mode, const double* y, const std::vector<int>& dir, bool front_over) const {
    if (mode.pop_up) return false;
    const std::array<double, 3> w = PopWindow(y);
    const bool upper = dir[kPopUpper] > 0 || w[0] > 0;
    const bool lower = dir[kPopLower] > 0 || w[1] > 0;
    const bool rate = dir[kPopRate] > 0 || w[2] >= 0;
    return upper && lower && rate && (!p_.step_geometry || front_over);
  }

 private:
  static bool Positive(const std::vector<int>& dir, int i, double value) {
    return dir[i] != 0 ? dir[i] > 0 : value > 0;
  }
  Axles AxlesAt(const Mode& m, const double* y) const {
    View v;
    v.x = y[kX], v.theta = y[kTheta], v.pop_up = m.pop_up, v.pop_theta = m.pop_theta;
    return AxlesOf(p_, v);
  }

  const Scenario& s_;
  const Params& p_;
  StepGeometry geo_;
};

/// One guard of the thesis model: its witness (value) where its mode
/// condition holds, the crossings that count, the reset its root runs (a part
/// of the mode re-selected; none for the guards the recorder reads, or the
/// pop-up window, which the run's pop-up switch reads after the resets) and
/// the resets' order.
struct GuardSpec {
  G id;
  const char* name;
  GuardDirection direction;
  int priority;  ///< the order of the resets at a root (lower first); unique
  void (ThesisOde::*reset)(Mode& mode, double t, double* y, const std::vector<int>& dir) const;
  bool (ThesisOde::*applies)(const Mode& mode) const;
  double (ThesisOde::*value)(const Mode& mode, double t, const double* y) const;
};

/// The table, indexed by G.
inline const std::array<GuardSpec, kGuards>& ThesisGuardTable() {
  using O = ThesisOde;
  constexpr GuardDirection kBoth = GuardDirection::kBoth;
  static const std::array<GuardSpec, kGuards> table = {{
      {kSignHi, "sign_hi", kBoth, 0, &O::SelectSign, &O::Always, &O::SignHi},
      {kSignLo, "sign_lo", kBoth, 1, &O::SelectSign, &O::Always, &O::SignLo},
      {kContact, "contact", kBoth, 2, &O::SelectContact, &O::Compliant, &O::Contact},
      {kClamp, "clamp", kBoth, 3, &O::SelectClamp, &O::CompliantPopUp, &O::Clamp},
      {kPopUpper, "pop_upper", kBoth, 5, nullptr, &O::LiftOff, &O::PopUpper},
      {kPopLower, "pop_lower", kBoth, 6, nullptr, &O::LiftOff, &O::PopLower},
      {kPopRate, "pop_rate", kBoth, 7, nullptr, &O::LiftOff, &O::PopRate},
      {kLevel, "level", kBoth, 8, nullptr, &O::PopUp, &O::Level},
      {kTip, "tip", kBoth, 9, nullptr, &O::Always, &O::Tip},
      {kNose, "nose", kBoth, 10, nullptr, &O::Always, &O::Nose},
      {kOmegaZero, "omega_zero", kBoth, 11, nullptr, &O::Always, &O::OmegaZero},
      {kRearTire, "rear_tire", kBoth, 12, nullptr, &O::CompliantLiftOff, &O::RearTire},
      {kGround, "ground", kBoth, 4, &O::SelectGround, &O::RigidTires, &O::Ground},
      {kFrontGap, "front_gap", kBoth, 13, nullptr, &O::StepLiftOff, &O::FrontGap},
      {kRearGap, "rear_gap", kBoth, 14, nullptr, &O::StepPopUp, &O::RearGap},
      {kOverStep, "over_step", kBoth, 15, nullptr, &O::StepLiftOff, &O::OverStep},
  }};
  return table;
}

inline int ThesisOde::Guards(const Mode& mode, double t, const double* y, double* g) const {
  for (const GuardSpec& spec : ThesisGuardTable())
    g[spec.id] = (this->*spec.applies)(mode) ? (this->*spec.value)(mode, t, y) : 1.0;
  return 0;
}

inline void ThesisOde::SelectMode(Mode& mode, double t, double* y, const std::vector<int>& dir) const {
  // The resets in priority order, each once (the sign's two guards share one).
  static const std::vector<decltype(GuardSpec::reset)> order = [] {
    std::vector<const GuardSpec*> by_priority;
    for (const GuardSpec& spec : ThesisGuardTable()) by_priority.push_back(&spec);
    std::sort(by_priority.begin(), by_priority.end(), [](auto* a, auto* b) { return a->priority < b->priority; });
    std::vector<decltype(GuardSpec::reset)> o;
    for (const GuardSpec* spec : by_priority)
      if (spec->reset && std::find(o.begin(), o.end(), spec->reset) == o.end()) o.push_back(spec->reset);
    return o;
  }();
  for (const auto reset : order) (this->*reset)(mode, t, y, dir);
}

}  // namespace stepsynth::thesis
