// The thesis's equations of motion, one function per equation, written term by
// term as the Appendix B program evaluates them (its variable names in the
// comments). Used by both integrators of the `thesis` family
// (core/thesis/thesis_model.cpp) and unit-tested one by one against hand-evaluated
// states (tests/core/thesis/thesis_equations_test.cpp). Conventions: theta > 0 front
// up; delta > 0 slider moved back (spring compressed); b_x = b_x0 - delta from
// the rear axle, d_x = d_x0 + delta from the front axle (the slider is behind
// the front axle when d_x > 0); `sign` is the program's sign_mv in {-1, 0, 1}.
#pragma once

#include <vector>

#include "core/scenario/profile.hpp"
#include "core/scenario/scenario.hpp"

namespace stepsynth::thesis {

inline constexpr double kG = 9.80665;                   ///< the program's #define g
inline constexpr double kPi = 3.14159265358979323;      ///< the program's #define M_PI

/// Appendix B's calc_I_M1_by7 / calc_I_M2_by7: the final robot's component
/// sums in lb in^2, times 0.00029264 (lb in^2 -> kg m^2). Their last term uses
/// the globals c_x, c_y in metres; `c_x_m`, `c_y_m` are those values (the
/// program's static initialisation order makes them 0, see
/// docs/thesis-reproduction.md).
double CalcIM1By7(double c_x_m, double c_y_m);
double CalcIM2By7(double c_x_m, double c_y_m);

/// Every constant the equations use, in SI, from a Scenario (its robot,
/// slider, step and [thesis] table).
struct Params {
  double M = 0, m = 0, I_m = 0;             ///< base mass, slider mass, slider inertia
  double K = 0, B = 0;                      ///< slider spring, damper
  double K_tire = 0, B_tire = 0;
  double mu = 0;                            ///< rail friction
  double L = 0, h = 0, r = 0;               ///< wheelbase, axle to top of cart (rail), tire radius
  double b_x0 = 0, b_y0 = 0, d_x0 = 0, d_y0 = 0;
  double a_x = 0, a_y = 0, c_x = 0, c_y = 0;
  double L_a = 0, L_c = 0;                  ///< axle to base COG, rear and front
  double I_M1 = 0, I_M2 = 0;                ///< base inertia about the rear / front axle (by7, given)
  ThesisInertia inertia = ThesisInertia::kBy7;
  double pop_theta_track = 0;               ///< track_pop_theta
  double pop_tolerance = 0.01, pop_rate = 0.001, sign_deadband = 0.001;
  bool slider_in_inertia = true, extra_inertia_term = true, coriolis = false;
  bool tire_compliance = true, step_geometry = false;

  static Params From(const Scenario& s);
  /// J1 about the rear axle with the slider at b_x (the program's two branches).
  double J1(double b_x) const;
  /// J2 about the front axle with the slider at d_x.
  double J2(double d_x) const;
  /// Coefficient of the extra "- (.) alpha" torque term: the code's m L_a^2
  /// (lift-off) and M L_c^2 (pop-up); 0 with extra_inertia_term = false.
  double ExtraLiftoff() const { return extra_inertia_term ? m * L_a * L_a : 0.0; }
  double ExtraPopup() const { return extra_inertia_term ? M * L_c * L_c : 0.0; }
};

/// Appendix B's profile search: piecewise linear in the knots with its own
/// formula, the last knot's value after it, and 0 before the first knot (the
/// zero-initialised data_list entry). `*found` tells whether some knot time
/// was passed (the pop-up check runs only then).
double ProgramAcceleration(const std::vector<AccelerationProfile::Knot>& knots, double t,
                           bool* found = nullptr);

/// sign_mv: +1 / -1 by the sign of delta_dot, 0 when |delta_dot| < deadband.
int SignOf(double delta_dot, double deadband);

/// The slider's normal force on the rail (the code's normal_force, the first
/// bracket of eq. 2.7): m g cos(theta) + m alpha b_x - m omega^2 b_y - m a sin(theta),
/// plus the Coriolis term -2 m omega delta_dot when p.coriolis.
double NormalForceLiftoff(const Params& p, double theta, double omega, double alpha, double a,
                          double b_x, double b_y, double delta_dot);
/// Pop-up (eq. 2.11's bracket): m g cos - m alpha d_x - m omega^2 d_y - m a sin (+ Coriolis).
double NormalForcePopup(const Params& p, double theta, double omega, double alpha, double a,
                        double d_x, double d_y, double delta_dot);

/// Eq. 2.5: delta_ddot during lift-off (mass_acc).
double Eq25SliderLiftoff(const Params& p, double theta, double omega, double alpha, double a,
                         double delta, double delta_dot, double b_x, double b_y, int sign);
/// Eq. 2.9: delta_ddot during pop-up.
double Eq29SliderPopup(const Params& p, double theta, double omega, double alpha, double a,
                       double delta, double delta_dot, double d_x, double d_y, int sign);

/// Eq. 2.7, the right-hand side of J1 alpha_1 = ... as the code writes it:
/// (K delta + B delta_dot) b_y - m alpha_prev L_a^2 + M a (a_x sin + a_y cos)
/// - M g (-a_y sin + a_x cos) + (mu h sign - b_x) N + R2 L + D2 + T_w, with
/// D2 = B_tire L d(d_T2)/dt the front tire damper's torque and
/// T_w = r (M a + m a) the wheel torque. `alpha_prev` is the extra term's alpha.
double Eq27TorqueLiftoff(const Params& p, double theta, double a, double delta, double delta_dot,
                         double b_x, double b_y, double normal_force, int sign, double R2,
                         double front_damper_torque, double alpha_prev);
/// Eq. 2.11, J2 alpha_2 = (K delta + B delta_dot) d_y - M alpha_prev L_c^2
/// - M a (c_x sin - c_y cos) + M g (c_x cos + c_y sin) + (mu h sign + d_x) N
/// - R1 L - D1 + T_w, with D1 = B_tire L d(d_T1)/dt.
double Eq211TorquePopup(const Params& p, double theta, double a, double delta, double delta_dot,
                        double d_x, double d_y, double normal_force, int sign, double R1,
                        double rear_damper_torque, double alpha_prev);

/// Eq. 2.12 (as coded, with M where the printed equation has m): the rear
/// tire's equilibrium force during lift-off, R1 = (K delta + B delta_dot) sin
/// + M alpha (a_x cos - a_y sin) - M omega^2 (a_x sin + a_y cos) + M g
/// + N cos + mu N sign sin - R2; not clamped here (the caller clamps at 0).
double Eq212RearEquilibrium(const Params& p, double theta, double omega, double alpha,
                            double delta, double delta_dot, double normal_force, int sign,
                            double R2);
/// The pop-up analogue for the front tire (Section 2.8: "very similar, so it is
/// not shown"; as coded): R2 = (K delta + B delta_dot) sin - M alpha (c_x cos -
/// c_y sin) + M omega^2 (c_x sin - c_y cos) + M g + N cos + mu N sign sin - R1.
double FrontEquilibriumPopup(const Params& p, double theta, double omega, double alpha,
                             double delta, double delta_dot, double normal_force, int sign,
                             double R1);

/// Eq. 2.13: (m + M) d_T_ddot = R_eq - K_tire d_T - B_tire d_T_dot.
double Eq213TireAcceleration(const Params& p, double R_eq, double d_T, double d_T_dot);

/// The program's `data` record (the fields its dynamics reads and writes).
struct Data {
  double a = 0, v = 0, x = 0, time = 0;
  double theta = 0, thetadot = 0, thetadotdot = 0;
  double b_x = 0, d_x = 0, deflect = 0, mass_vel = 0, mass_acc = 0, b_y = 0, d_y = 0;
  double L_b = 0, L_d = 0, J1 = 0, R2 = 0, J2 = 0, R1 = 0;
  double d_T2 = 0, d_T1 = 0, d_T1_dot = 0, d_T1_dotdot = 0, d_T2_dot = 0, d_T2_dotdot = 0;
};

/// The program's global run state: pop_up, pop_theta.
struct RunState {
  bool pop_up = false;
  double pop_theta = 0.0;
};

/// data_list[0] from main(): static tire loads, theta += asin((d_T1 - d_T2) / L).
Data InitialData(const Params& p, const Scenario& s);

/// One call of tick(): `now` from `last` (`now` starts zeroed, like the
/// program's never-written data_list[t]). `front_over_step` is consulted only
/// with p.step_geometry (the pop-up then also needs the front wheel over the top).
Data Tick(const Params& p, const std::vector<AccelerationProfile::Knot>& knots, double dt,
          const Data& last, RunState& rs, bool front_over_step = true);

}  // namespace stepsynth::thesis
