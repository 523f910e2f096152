// The thesis's equations as Appendix B's program evaluates them. Term order
// follows the listing so that a transliteration of the program and these
// functions agree to the last bit. See thesis_equations.hpp.
#include "core/thesis/thesis_equations.hpp"

#include <cmath>

namespace stepsynth::thesis {

double CalcIM1By7(double c_x, double c_y) {
  return ((0.05 / 2 * std::pow(7.0, 2.0) +                                   // 7.0 - spring bracket to axle
           0.718 * (std::pow(19.5, 2.0) / 12.0 + std::pow(9.0, 2.0)) +        // 9.0 - slider bar to axle
           0.03 / 2 * std::pow(5.0, 2.0) +                                    // 5.0 - rear slider-crossbar
           0.03 / 2 * std::pow(12.0, 2.0) +                                   // 12.0 - front slider-crossbar
           2 * 0.16 / 2 * (std::pow(5.5, 2.0) / 12.0 + std::pow(5.5, 2.0)) +  // 5.5 - platform supports
           2 * 0.02 * (std::pow(3.25, 2.0) / 12.0 + std::pow(4.0, 2.0)) +     // 4.0 - rear bot-vertical frame
           2 * 0.02 * (std::pow(3.25, 2.0) / 12.0 + std::pow(7.5, 2.0)) +     // 7.5 - front bot-vertical frame
           2.384 * (std::pow(9.0, 2.0) + std::pow(3.0, 2.0)) / 12.0           // 3.0x9.0 - base
           + 2.384 * (std::pow(c_x, 2.0) + std::pow(c_y, 2.0))) *
          0.00029264);  // lb in^2 -> kg m^2
}

double CalcIM2By7(double c_x, double c_y) {
  return ((0.05 / 2 * std::pow(12.0, 2.0) +                                    // 12.0 - spring bracket
           0.718 * (std::pow(19.5, 2.0) / 12.0 + std::pow(5.25, 2.0)) +         // 5.25 - slider bar
           0.03 / 2 * std::pow(9.5, 2.0) +                                      // 9.5 - rear slider-crossbar
           0.03 / 2 * std::pow(6.5, 2.0) +                                      // 6.5 - front slider-crossbar
           2 * 0.16 / 2 * (std::pow(7.25, 2.0) / 12.0 + std::pow(7.25, 2.0)) +  // 7.25 - platform supports
           2 * 0.02 * (std::pow(11.75, 2.0) / 12.0 + std::pow(9.0, 2.0)) +      // rear bot-vertical frame
           2 * 0.02 * (std::pow(11.75, 2.0) / 12.0 + std::pow(3.5, 2.0)) +      // front bot-vertical frame
           2.384 * (std::pow(9.0, 2.0) + std::pow(3.0, 2.0)) / 12.0             // 3.0x9.0 - base
           + 2.384 * (std::pow(c_x, 2.0) + std::pow(c_y, 2.0))) *
          0.00029264);
}

Params Params::From(const Scenario& s) {
  Params p;
  p.M = s.robot.mass_kg;
  p.m = s.slider.mass_kg;
  p.I_m = s.slider.inertia_kgm2;
  p.K = s.slider.stiffness_npm;
  p.B = s.slider.damping_nspm;
  p.K_tire = s.thesis.tire_stiffness_npm;
  p.B_tire = s.thesis.tire_damping_nspm;
  p.mu = s.slider.rail_friction;
  p.L = s.robot.wheelbase_m;
  p.h = s.robot.body_height_m;
  p.r = s.robot.wheel_radius_m;
  p.b_x0 = s.slider.rest_m;
  p.d_x0 = p.L - p.b_x0;
  p.b_y0 = s.slider.height_m;
  p.d_y0 = p.b_y0;
  p.a_x = s.robot.cog_x_m;
  p.c_x = p.L - p.a_x;
  p.a_y = s.robot.cog_y_m;
  p.c_y = p.a_y;
  p.L_a = std::sqrt(p.a_x * p.a_x + p.a_y * p.a_y);
  p.L_c = std::sqrt(p.c_x * p.c_x + p.c_y * p.c_y);
  p.inertia = s.thesis.inertia;
  switch (p.inertia) {
    case ThesisInertia::kBy7:
      // Static initialisation order: I_M1 = calc_I_M1_by7() runs before the
      // dynamically initialised globals c_x = L - a_x, c_y = a_y, which are
      // still zero then.
      p.I_M1 = CalcIM1By7(0.0, 0.0);
      p.I_M2 = CalcIM2By7(0.0, 0.0);
      break;
    case ThesisInertia::kGiven:
      p.I_M1 = s.thesis.inertia_rear_kgm2.value_or(0.0);
      p.I_M2 = s.thesis.inertia_front_kgm2.value_or(0.0);
      break;
    case ThesisInertia::kBox:
      p.I_M1 = p.I_M2 = -1.0;  // the program's sentinel for the other branch
      break;
  }
  p.pop_theta_track = s.thesis.pop_theta_rad.value_or(std::asin(s.step.height_m / p.L));
  p.pop_tolerance = s.thesis.pop_tolerance_rad;
  p.pop_rate = s.thesis.pop_rate_radps;
  p.sign_deadband = s.thesis.sign_deadband_mps;
  p.slider_in_inertia = s.thesis.slider_in_inertia;
  p.extra_inertia_term = s.thesis.extra_inertia_term;
  p.coriolis = s.thesis.coriolis;
  p.tire_compliance = s.thesis.tire_compliance;
  p.step_geometry = s.thesis.step_geometry;
  return p;
}

double Params::J1(double b_x) const {
  const double L_b2 = slider_in_inertia ? b_x * b_x + b_y0 * b_y0 : 0.0;
  if (inertia == ThesisInertia::kBox) return (M * L_a * L_a + m * L_b2) * 1 + M * (L * L + h * h) / 12;
  return I_M1 + I_m + m * L_b2;
}

double Params::J2(double d_x) const {
  const double L_d2 = slider_in_inertia ? d_x * d_x + d_y0 * d_y0 : 0.0;
  if (inertia == ThesisInertia::kBox) return (M * L_c * L_c + m * L_d2) * 1 + M * (L * L + h * h) / 12;
  return I_M2 + I_m + m * L_d2;
}

double ProgramAcceleration(const std::vector<AccelerationProfile::Knot>& knots, double t,
                           bool* found) {
  const int n = static_cast<int>(knots.size());
  if (found != nullptr) *found = false;
  for (int i = n - 1; i >= 0; i--) {
    if (t >= knots[i].time_s) {
      if (found != nullptr) *found = true;
      if (i == n - 1) return knots[i].accel_mps2;
      return (knots[i + 1].accel_mps2 - knots[i].accel_mps2) * (t - knots[i].time_s) /
                 (knots[i + 1].time_s - knots[i].time_s) +
             knots[i].accel_mps2;
    }
  }
  return 0.0;
}

int SignOf(double delta_dot, double deadband) {
  int sign = (delta_dot > 0 ? 1 : -1);
  if (std::fabs(delta_dot) < deadband) sign = 0;
  return sign;
}

double NormalForceLiftoff(const Params& p, double theta, double omega, double alpha, double a,
                          double b_x, double b_y, double delta_dot) {
  double n = p.m * kG * std::cos(theta) + p.m * alpha * b_x - p.m * std::pow(omega, 2.0) * b_y -
             p.m * a * std::sin(theta);
  if (p.coriolis) n += -2.0 * p.m * omega * delta_dot;
  return n;
}

double NormalForcePopup(const Params& p, double theta, double omega, double alpha, double a,
                        double d_x, double d_y, double delta_dot) {
  double n = p.m * kG * std::cos(theta) - p.m * alpha * d_x - p.m * std::pow(omega, 2.0) * d_y -
             p.m * a * std::sin(theta);
  if (p.coriolis) n += -2.0 * p.m * omega * delta_dot;
  return n;
}

double Eq25SliderLiftoff(const Params& p, double theta, double omega, double alpha, double a,
                         double delta, double delta_dot, double b_x, double b_y, int sign) {
  const double m = p.m, mu = p.mu;
  double acc = (1 / m) * (m * kG * std::sin(theta) + m * a * std::cos(theta) - p.K * delta -
                          p.B * delta_dot -
                          mu * sign * (m * kG * std::cos(theta) - m * a * std::sin(theta)) -
                          m * alpha * (b_y + b_x * mu * sign) +
                          m * std::pow(omega, 2.0) * (b_y * mu * sign - b_x));
  // The missing Coriolis part of the friction: -mu sign (-2 m omega delta_dot) / m.
  if (p.coriolis) acc += 2.0 * mu * sign * omega * delta_dot;
  return acc;
}

double Eq29SliderPopup(const Params& p, double theta, double omega, double alpha, double a,
                       double delta, double delta_dot, double d_x, double d_y, int sign) {
  const double m = p.m, mu = p.mu;
  double acc = (1 / m) * (m * kG * std::sin(theta) + m * a * std::cos(theta) - p.K * delta -
                          p.B * delta_dot -
                          mu * sign * (m * kG * std::cos(theta) - m * a * std::sin(theta)) -
                          m * alpha * (d_y - d_x * mu * sign) +
                          m * std::pow(omega, 2.0) * (d_y * mu * sign + d_x));
  if (p.coriolis) acc += 2.0 * mu * sign * omega * delta_dot;
  return acc;
}

double Eq27TorqueLiftoff(const Params& p, double theta, double a, double delta, double delta_dot,
                         double b_x, double b_y, double normal_force, int sign, double R2,
                         double front_damper_torque, double alpha_prev) {
  const double wheel_torque = p.r * (p.M * a + p.m * a);
  return (p.K * delta + p.B * delta_dot) * b_y - alpha_prev * p.ExtraLiftoff() +
         p.M * a * (p.a_x * std::sin(theta) + p.a_y * std::cos(theta)) -
         p.M * kG * (-p.a_y * std::sin(theta) + p.a_x * std::cos(theta)) +
         (p.mu * p.h * sign - b_x) * (normal_force) + R2 * p.L + front_damper_torque +
         wheel_torque;
}

double Eq211TorquePopup(const Params& p, double theta, double a, double delta, double delta_dot,
                        double d_x, double d_y, double normal_force, int sign, double R1,
                        double rear_damper_torque, double alpha_prev) {
  const double wheel_torque = p.r * (p.M * a + p.m * a);
  return (p.K * delta + p.B * delta_dot) * d_y - alpha_prev * p.ExtraPopup() -
         p.M * a * (p.c_x * std::sin(theta) - p.c_y * std::cos(theta)) +
         p.M * kG * (p.c_x * std::cos(theta) + p.c_y * std::sin(theta)) +
         (p.mu * p.h * sign + d_x) * (normal_force) - R1 * p.L - rear_damper_torque +
         wheel_torque;
}

double Eq212RearEquilibrium(const Params& p, double theta, double omega, double alpha,
                            double delta, double delta_dot, double normal_force, int sign,
                            double R2) {
  return p.K * delta * std::sin(theta) + p.B * delta_dot * std::sin(theta) +
         p.M * alpha * (p.a_x * std::cos(theta) - p.a_y * std::sin(theta)) -
         p.M * std::pow(omega, 2.0) * (p.a_x * std::sin(theta) + p.a_y * std::cos(theta)) +
         p.M * kG + normal_force * std::cos(theta) +
         p.mu * normal_force * sign * std::sin(theta) - R2;
}

double FrontEquilibriumPopup(const Params& p, double theta, double omega, double alpha,
                             double delta, double delta_dot, double normal_force, int sign,
                             double R1) {
  return p.K * delta * std::sin(theta) + p.B * delta_dot * std::sin(theta) -
         p.M * alpha * (p.c_x * std::cos(theta) - p.c_y * std::sin(theta)) +
         p.M * std::pow(omega, 2.0) * (p.c_x * std::sin(theta) - p.c_y * std::cos(theta)) +
         p.M * kG + normal_force * std::cos(theta) +
         p.mu * normal_force * sign * std::sin(theta) - R1;
}

double Eq213TireAcceleration(const Params& p, double R_eq, double d_T, double d_T_dot) {
  return (1 / (p.m + p.M)) * (R_eq - d_T * p.K_tire - d_T_dot * p.B_tire);
}

Data InitialData(const Params& p, const Scenario& s) {
  Data d;
  d.a = ProgramAcceleration(s.profile.knots(), 0.0);
  if (s.profile.knots().empty()) d.a = 0.0;
  d.theta = s.initial.theta_rad;
  d.thetadot = s.initial.theta_dot_radps;
  d.v = s.start_speed_mps;
  d.x = 0;
  d.deflect = s.initial.delta_m;
  d.mass_vel = s.initial.delta_dot_mps;
  d.b_x = p.b_x0 - d.deflect;
  d.d_x = p.d_x0 + d.deflect;
  d.b_y = p.b_y0;
  d.d_y = p.d_y0;
  d.L_b = std::sqrt(d.b_x * d.b_x + d.b_y * d.b_y);
  d.L_d = std::sqrt(d.d_x * d.d_x + d.d_y * d.d_y);
  d.J1 = p.J1(d.b_x);
  d.J2 = p.J2(d.d_x);
  const double normal_force = p.m * kG * std::cos(d.theta);
  d.R2 = (1 / p.L) * (p.M * kG * std::cos(d.theta) * p.a_x + (d.b_x) * (normal_force));
  d.R1 = (p.m + p.M) * kG - d.R2;
  if (d.R1 < 0) d.R1 = 0;
  if (d.R2 < 0) d.R2 = 0;
  d.d_T1 = d.R1 / p.K_tire;
  d.d_T2 = d.R2 / p.K_tire;
  d.theta += std::asin((d.d_T1 - d.d_T2) / p.L);
  d.thetadotdot = 0;
  return d;
}

Data Tick(const Params& p, const std::vector<AccelerationProfile::Knot>& knots, double dt,
          const Data& last_in, RunState& rs, bool front_over_step) {
  Data last = last_in;  // the program overwrites lastdata's tire fields in its rigid-tire lines
  Data now;             // data_list[t] has never been written: all zero
  now.time = last.time + dt;

  const int sign_mv = SignOf(last.mass_vel, p.sign_deadband);
  if (!rs.pop_up) {
    now.mass_acc = Eq25SliderLiftoff(p, last.theta, last.thetadot, last.thetadotdot, last.a,
                                     last.deflect, last.mass_vel, last.b_x, last.b_y, sign_mv);
  } else {
    now.mass_acc = Eq29SliderPopup(p, last.theta, last.thetadot, last.thetadotdot, last.a,
                                   last.deflect, last.mass_vel, last.d_x, last.d_y, sign_mv);
  }
  now.mass_vel = last.mass_vel + now.mass_acc * dt;
  now.deflect = last.deflect + (now.mass_vel) * dt;

  now.b_x = p.b_x0 - now.deflect;
  now.d_x = p.d_x0 + now.deflect;
  now.b_y = p.b_y0;
  now.d_y = p.d_y0;

  bool found = false;
  now.a = ProgramAcceleration(knots, now.time, &found);
  if (found && !rs.pop_up && std::fabs(last.theta - p.pop_theta_track) < p.pop_tolerance &&
      last.thetadot <= p.pop_rate && (!p.step_geometry || front_over_step)) {
    rs.pop_up = true;
    rs.pop_theta = last.theta;
  }

  now.L_b = std::sqrt(now.b_x * now.b_x + now.b_y * now.b_y);
  now.L_d = std::sqrt(now.d_x * now.d_x + now.d_y * now.d_y);
  now.J1 = p.J1(now.b_x);
  now.J2 = p.J2(now.d_x);

  now.v = last.v + last.a * dt;
  now.x = last.x + last.v * dt;

  if (!rs.pop_up) {
    now.thetadot = last.thetadot + last.thetadotdot * dt;
    now.theta = last.theta + now.thetadot * dt;
    const double normal_force = NormalForceLiftoff(p, now.theta, now.thetadot, last.thetadotdot,
                                                   now.a, now.b_x, now.b_y, now.mass_vel);
    if (now.theta < std::asin(last.d_T1 / p.L)) now.d_T2 = -p.L * std::sin(now.theta) + last.d_T1;
    now.R2 = now.d_T2 * p.K_tire;
    now.R1 = Eq212RearEquilibrium(p, now.theta, now.thetadot, last.thetadotdot, now.deflect,
                                  now.mass_vel, normal_force, sign_mv, now.R2);
    if (now.R1 < 0) now.R1 = 0;
    now.d_T1_dotdot = Eq213TireAcceleration(p, now.R1, last.d_T1, last.d_T1_dot);
    now.d_T1_dot = last.d_T1_dot + dt * now.d_T1_dotdot;
    now.d_T1 = last.d_T1 + dt * now.d_T1_dot;
    if (!p.tire_compliance) {  // "Use the next 6 lines to eliminate tire deflection"
      last.d_T1 = 0;
      last.d_T2 = 0;
      now.d_T1 = 0;
      now.d_T2 = 0;
      if (now.theta < 0) {
        now.theta = 0;
        now.thetadot = 0;
      }
    }
    now.theta += std::asin(now.d_T1 / p.L) - std::asin(last.d_T1 / p.L);
    now.thetadotdot =
        (1 / now.J1) * Eq27TorqueLiftoff(p, now.theta, now.a, now.deflect, now.mass_vel, now.b_x,
                                         now.b_y, normal_force, sign_mv, now.R2,
                                         (now.d_T2 - last.d_T2) * p.B_tire * p.L / dt, last.thetadotdot);
    if (now.theta > kPi / 2) {
      now.theta = kPi / 2;
      now.thetadot = 0;
      now.thetadotdot = 0;
    }
  } else {
    now.thetadot = last.thetadot + last.thetadotdot * dt;
    now.theta = last.theta + now.thetadot * dt;
    const double normal_force = NormalForcePopup(p, now.theta, now.thetadot, last.thetadotdot,
                                                 now.a, now.d_x, now.d_y, now.mass_vel);
    if (now.theta > rs.pop_theta - std::asin(last.d_T2 / p.L)) {
      now.d_T1 = p.L * std::sin(now.theta - rs.pop_theta) + last.d_T2;
    }
    now.R1 = now.d_T1 * p.K_tire;
    now.R2 = FrontEquilibriumPopup(p, now.theta, now.thetadot, last.thetadotdot, now.deflect,
                                   now.mass_vel, normal_force, sign_mv, now.R1);
    if (now.R2 < 0) now.R2 = 0;
    now.d_T2_dotdot = Eq213TireAcceleration(p, now.R2, last.d_T2, last.d_T2_dot);
    now.d_T2_dot = last.d_T2_dot + dt * now.d_T2_dotdot;
    now.d_T2 = last.d_T2 + dt * now.d_T2_dot;
    if (now.d_T2 < 0) now.d_T2 = 0;
    if (!p.tire_compliance) {
      last.d_T1 = 0;
      last.d_T2 = 0;
      now.d_T1 = 0;
      now.d_T2 = 0;
      if (now.theta > rs.pop_theta) {
        now.theta = rs.pop_theta;
        now.thetadot = 0;
      }
    }
    now.theta += -std::asin(now.d_T2 / p.L) + std::asin(last.d_T2 / p.L);
    now.thetadotdot =
        (1 / now.J2) * Eq211TorquePopup(p, now.theta, now.a, now.deflect, now.mass_vel, now.d_x,
                                        now.d_y, normal_force, sign_mv, now.R1,
                                        (now.d_T1 - last.d_T1) * p.B_tire * p.L / dt, last.thetadotdot);
    if (now.theta < -kPi / 2) {
      now.theta = -kPi / 2;
      now.thetadot = 0;
      now.thetadotdot = 0;
    }
  }
  return now;
}

}  // namespace stepsynth::thesis
